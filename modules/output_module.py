"""Robot output modules m_o^r: effector command (+ the limb's joint state) to joint action.

The learned output module is a :class:`~unn_rl.modules.networks.GaussianMLP` (two hidden layers of
128 and 64, tanh, paper section 4) over (command, joint_pos, joint_vel), either alone (the paper's)
or correcting the analytic module (``prior="dls"``, residual policy learning: it starts from a
module that already realises commands, and RL gives it the posture bias of its Reacher reward). The HCL virtual robot's
output module is the identity: its action is the command. The analytic one (damped least
squares) is in :mod:`unn_rl.modules.analytic_output`.
"""
from __future__ import annotations

from collections.abc import Sequence

import torch
from tensordict.nn import TensorDictModule

from unn_rl import keys
from unn_rl.contract import StageContract
from unn_rl.modules.analytic_output import AnalyticOutputModule, position_only_module
from unn_rl.modules.networks import DeterministicHead, GaussianMLP

OUTPUT_HIDDEN = (128, 64)


def output_in_keys(limb: str) -> list:
    """The inputs of a limb's output module, in order."""
    return [keys.command(limb), keys.joint_pos(limb), keys.joint_vel(limb)]


def output_contract(limb: str, owner: str, nq: int, nv: int, action_dim: int, control_rate: float) -> StageContract:
    """The contract of a limb's output module."""
    return StageContract(
        stage=keys.OUTPUT_STAGE, owner=owner,
        in_keys=((keys.command(limb), (keys.COMMAND_DIM,)), (keys.joint_pos(limb), (nq,)), (keys.joint_vel(limb), (nv,))),
        out_keys=((keys.action(limb), (action_dim,)),),
        control_rate=control_rate,
    )


def make_output_network(nq: int, nv: int, action_dim: int, prior: str | None = None) -> GaussianMLP:
    """A fresh learned output network for a limb with the given joint-state and action sizes.

    Args:
        nq: size of the limb's joint positions.
        nv: size of its joint velocities.
        action_dim: size of its action.
        prior: None (the paper's plain MLP), ``"dls"`` (the MLP corrects the analytic module) or
            ``"dls_position"`` (it corrects the position-only one); attach the prior with
            :func:`attach_output_prior`.
    """
    return GaussianMLP((keys.COMMAND_DIM, nq, nv), action_dim, hidden=OUTPUT_HIDDEN, prior=prior)


def make_output_correction(nq: int, nv: int, action_dim: int, prior: str) -> GaussianMLP:
    """A learned output network that starts as its analytic prior, to fine-tune an analytic module.

    Its last layer is zero, so its correction is zero until trained and its action is the prior's
    (times :data:`~unn_rl.modules.networks.PRIOR_SHRINK`).

    Args:
        nq, nv, action_dim: see :func:`make_output_network`.
        prior: ``"dls"`` or ``"dls_position"``.
    """
    network = make_output_network(nq, nv, action_dim, prior=prior)
    with torch.no_grad():
        network.mlp[-1].weight.zero_()
    return network


def attach_output_prior(network: GaussianMLP, chain, config, posture: Sequence[float] | None = None) -> GaussianMLP:
    """Attaches the analytic prior a network was built for, from the limb's chain in this arena.

    Args:
        network: a learned output network.
        chain: the limb's forward kinematics.
        config: the limb's robot config.
        posture: the joint positions a ``"dls_position"`` prior pulls spare joints towards (the
            task's, :meth:`~unn_rl.envs.tasks.base.Task.posture`); None: no pull.
    """
    if network.prior_kind == "dls":
        network.attach_prior(AnalyticOutputModule(chain, config))
    elif network.prior_kind == "dls_position":
        network.attach_prior(position_only_module(chain, config, posture))
    return network


def make_frozen_output_module(limb: str, network: GaussianMLP) -> TensorDictModule:
    """A learned output network run deterministically for one limb."""
    return TensorDictModule(DeterministicHead(network), in_keys=output_in_keys(limb), out_keys=[keys.action(limb)])


def make_identity_output_module(limb: str) -> TensorDictModule:
    """The HCL output module: the virtual effector's action is the command itself."""
    return TensorDictModule(torch.nn.Identity(), in_keys=[keys.command(limb)], out_keys=[keys.action(limb)])


class ConcatenatedHeads(torch.nn.Module):
    """Several limbs' output networks sampled as one stage: locs and scales concatenated.

    Args:
        networks: one network per limb, each taking three inputs (command, joint_pos, joint_vel).
    """

    def __init__(self, networks: list[GaussianMLP]):
        super().__init__()
        self.networks = torch.nn.ModuleList(networks)

    def _split(self, inputs):
        return [inputs[3 * i : 3 * i + 3] for i in range(len(self.networks))]

    def loc(self, *inputs: torch.Tensor) -> torch.Tensor:
        return torch.cat([net.loc(*args) for net, args in zip(self.networks, self._split(inputs))], dim=-1)

    def forward(self, *inputs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        pairs = [net(*args) for net, args in zip(self.networks, self._split(inputs))]
        return torch.cat([p[0] for p in pairs], dim=-1), torch.cat([p[1] for p in pairs], dim=-1)
