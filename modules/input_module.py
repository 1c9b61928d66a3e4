"""The robot input module m_i^r: forward kinematics from a limb's joint state to its effector state."""
from __future__ import annotations

import torch
from tensordict.nn import TensorDictModule

from unn_rl import keys
from unn_rl.contract import StageContract
from unn_rl.modules.kinematics import KinematicChain


class ForwardKinematics(torch.nn.Module):
    """Maps (joint_pos, joint_vel) to the 9-D effector state of a :class:`KinematicChain`."""

    def __init__(self, chain: KinematicChain):
        super().__init__()
        self.chain = chain

    def forward(self, joint_pos: torch.Tensor, joint_vel: torch.Tensor) -> torch.Tensor:
        return self.chain.effector_state(joint_pos, joint_vel).to(joint_pos.dtype)


def input_contract(limb: str, owner: str, nq: int, nv: int, control_rate: float) -> StageContract:
    """The contract of a limb's input module."""
    return StageContract(
        stage=keys.INPUT_STAGE, owner=owner,
        in_keys=((keys.joint_pos(limb), (nq,)), (keys.joint_vel(limb), (nv,))),
        out_keys=((keys.effector_state(limb), (keys.EFFECTOR_STATE_DIM,)),),
        control_rate=control_rate,
    )


def make_input_module(limb: str, chain: KinematicChain) -> TensorDictModule:
    """The FK input module of one limb.

    Args:
        limb: the limb's name (its key prefix).
        chain: the limb's kinematic chain, from the world to its effector.

    Returns:
        A module reading the limb's joint_pos / joint_vel and writing its effector_state.
    """
    return TensorDictModule(
        ForwardKinematics(chain),
        in_keys=[keys.joint_pos(limb), keys.joint_vel(limb)],
        out_keys=[keys.effector_state(limb)],
    )
