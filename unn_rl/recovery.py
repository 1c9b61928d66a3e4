"""The residual reward of module recovery (paper Eq. 15), also the Reacher primitive's tracking term.

``R = exp(-alpha * d(P^T(t), P^R(t+1)))``: the pose the task module asked for at step t (the
effector pose at t moved by the commanded twist over one control period) against the pose the
robot reached at t+1. ``d`` is the position distance plus ``angular_weight`` (m/rad) times the
rotation angle between the two orientations. The reward depends only on how well the robot
modules follow the task module, not on the task's own reward. Residual recovery uses it alone;
the Reacher primitive adds it, weighted, to Eq. 6 so that an output module learns from every step
how well it realised the command it was given, and a task module (``mode=unn`` or ``mode=hcl``
with a ``tracking_weight``) from how much of its commands its robot carried out.
"""
from __future__ import annotations

from collections.abc import Callable

import torch
from tensordict import TensorDictBase

from unn_rl import keys
from unn_rl.envs.unn_env import INFO, UNNEnv
from unn_rl.modules.rotations import matrix_to_rotvec, rotvec_to_matrix

TRACKING = "tracking"  # the info key of Eq. 15's value, unweighted


def effector_poses(limb, data: TensorDictBase) -> tuple[tuple[torch.Tensor, torch.Tensor], ...]:
    """A limb's effector pose now and at the next step, by forward kinematics.

    Args:
        limb: the env's limb (its kinematic chain gives the effector pose).
        data: a batch holding the limb's joint positions now and next.

    Returns:
        ``((position, rotation), (next position, next rotation))``, (..., 3) and (..., 3, 3).
    """
    with torch.no_grad():
        return limb.chain(data[keys.joint_pos(limb.name)]), limb.chain(data["next", *keys.joint_pos(limb.name)])


def command_error(limb, data: TensorDictBase, angular_weight: float, dt: float) -> torch.Tensor:
    """Eq. 15's distance ``d``: how far a limb's effector ended from the pose its command asked for.

    Args:
        limb: the env's limb (its kinematic chain gives the effector pose).
        data: a batch holding the limb's ``command`` and its joint positions now and next.
        angular_weight: metres per radian of the orientation error.
        dt: the control period (s) over which the command moves the effector.

    Returns:
        The position error plus ``angular_weight`` times the rotation angle between the commanded and
        the reached orientation, (...), in metres.
    """
    (pos, rot), (reached_pos, reached_rot) = effector_poses(limb, data)
    command = data[keys.command(limb.name)]
    target_pos = pos + command[..., :3] * keys.COMMAND_LINEAR_SCALE * dt
    target_rot = rotvec_to_matrix(command[..., 3:] * keys.COMMAND_ANGULAR_SCALE * dt) @ rot
    angle = matrix_to_rotvec(target_rot @ reached_rot.transpose(-1, -2)).norm(dim=-1)
    return (target_pos - reached_pos).norm(dim=-1) + angular_weight * angle


def mean_command_error(effectors, data: TensorDictBase, angular_weight: float, dt: float) -> torch.Tensor:
    """:func:`command_error` averaged over ``effectors`` (the env's limbs with an effector), (...), in metres."""
    return torch.stack([command_error(limb, data, angular_weight, dt) for limb in effectors], -1).mean(-1)


def make_residual_reward(
    env: UNNEnv, alpha: float, angular_weight: float, weight: float = 1.0, env_reward_weight: float = 0.0
) -> Callable[[TensorDictBase], TensorDictBase]:
    """A batch transform writing ``env_reward_weight * env reward + weight * Eq. 15`` as the reward.

    Args:
        env: the env (for its limbs' kinematic chains and its control period).
        alpha: 1/m.
        angular_weight: m/rad.
        weight: weight of Eq. 15.
        env_reward_weight: weight of the env's own reward (0: Eq. 15 alone).

    Returns:
        A function of a collected batch (which must hold each limb's ``command``: build the
        pipeline with ``keep_intermediate=True``) returning it with the residual reward.
    """
    dt = 1.0 / env.control_rate
    # A mobile base has no effector to track.
    effectors = env.effectors

    def residual(data: TensorDictBase) -> TensorDictBase:
        residual_reward = torch.exp(-alpha * mean_command_error(effectors, data, angular_weight, dt)).unsqueeze(-1)
        reward = env_reward_weight * data["next", "reward"] + weight * residual_reward
        data["next", "reward"] = reward.to(data["next", "reward"].dtype)
        data["next", INFO, TRACKING] = residual_reward.to(torch.float32)  # logged beside the task's terms
        return data

    return residual
