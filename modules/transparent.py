"""The transparent task module of the Reacher primitive (paper 3.2: "the UNN is transparent").

It is not learned: it turns the Reacher's task observation into the effector command that heads
straight for the target pose (a proportional twist, saturated at the command range), so the
output module trained under it learns to realise effector commands, the very interface every
other task module speaks.
"""
from __future__ import annotations

import torch
from tensordict.nn import TensorDictModule

from unn_rl import keys
from unn_rl.modules.rotations import matrix_to_rotvec, quat_to_matrix, rotvec_to_matrix


class ProportionalTwist(torch.nn.Module):
    """Command = gain * pose error, scaled to command units and clipped to [-1, 1].

    Args:
        linear_gain: 1/s, desired linear velocity per metre of position error.
        angular_gain: 1/s, desired angular velocity per radian of orientation error.
    """

    def __init__(self, linear_gain: float = 3.0, angular_gain: float = 3.0):
        super().__init__()
        self.linear_gain, self.angular_gain = linear_gain, angular_gain

    def forward(self, effector_state: torch.Tensor, task_obs: torch.Tensor) -> torch.Tensor:
        to_target, target_quat = task_obs[..., :3], task_obs[..., 3:7]
        current = rotvec_to_matrix(effector_state[..., keys.EFFECTOR_TURN])  # relative to home, like the target
        rotation_error = matrix_to_rotvec(quat_to_matrix(target_quat) @ current.transpose(-1, -2))
        linear = self.linear_gain * to_target / keys.COMMAND_LINEAR_SCALE
        angular = self.angular_gain * rotation_error / keys.COMMAND_ANGULAR_SCALE
        return torch.cat([linear, angular], dim=-1).clamp(-1.0, 1.0)


def make_transparent_task_module(limb: str, linear_gain: float = 3.0, angular_gain: float = 3.0) -> TensorDictModule:
    """The Reacher's transparent task module for one limb."""
    return TensorDictModule(
        ProportionalTwist(linear_gain, angular_gain),
        in_keys=[keys.effector_state(limb), keys.TASK_OBS],
        out_keys=[keys.command(limb)],
    )
