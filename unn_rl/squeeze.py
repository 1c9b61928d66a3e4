"""The squeeze penalty: the part of two effectors' commanded stretch that they do not carry out.

Any rigid motion of an object two effectors hold keeps their distance, so when both hold it, a
command to move them apart or together (a *stretch*, their relative speed along the line between
them) cannot be carried out: it becomes a pull or a squeeze on the object, which each robot's
servos resolve in their own way. The plank tasks' UNNs learned to hold the plank so (on
Cooperative Move Plank 2.9 m/s of commanded stretch, 0.2-0.3 reached,
``results/cooperative_plank/README.md``). Eq. 15's tracking makes unrealised commands cost, but
as ``exp(-alpha d)``, whose slope is nearly flat at such errors; this penalty is linear in the
unrealised stretch (m/s), so it keeps pushing however large the squeeze. A free pair of effectors
carries out the stretch it is commanded and pays nothing.
"""
from __future__ import annotations

from collections.abc import Callable

import torch
from tensordict import TensorDictBase

from unn_rl import keys
from unn_rl.envs.unn_env import INFO, UNNEnv
from unn_rl.recovery import effector_poses

SQUEEZE = "squeeze"  # the info key of the unrealised stretch (m/s), unweighted


def stretch(first: torch.Tensor, second: torch.Tensor, first_velocity: torch.Tensor,
            second_velocity: torch.Tensor) -> torch.Tensor:
    """Two points' signed relative speed along the line between them (positive: apart).

    Args:
        first, second: the points' positions, (..., 3).
        first_velocity, second_velocity: their velocities, (..., 3).

    Returns:
        The relative speed, (...).
    """
    line = torch.nn.functional.normalize(first - second, dim=-1)
    return ((first_velocity - second_velocity) * line).sum(-1)


def effector_motion(limb, data: TensorDictBase, dt: float,
                    poses: tuple[tuple[torch.Tensor, torch.Tensor], ...] | None = None,
                    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """A limb's effector position, commanded linear velocity and reached velocity over one step.

    Args:
        limb: the env's limb (its kinematic chain gives the effector position).
        data: a batch holding the limb's ``command`` and its joint positions now and next.
        dt: the control period (s).
        poses: the limb's :func:`effector_poses` of ``data``, where the caller has them already.

    Returns:
        Position (m), commanded and reached linear velocity (m/s), each (..., 3); reached is the
        effector's displacement by forward kinematics over the step, as Eq. 15 measures it.
    """
    (pos, _), (next_pos, _) = poses or effector_poses(limb, data)
    commanded = data[keys.command(limb.name)][..., :3].to(pos.dtype) * keys.COMMAND_LINEAR_SCALE
    return pos, commanded, (next_pos - pos) / dt


def make_squeeze_penalty(env: UNNEnv, weight: float) -> Callable[[TensorDictBase], TensorDictBase]:
    """A batch transform subtracting ``weight * |commanded stretch - reached stretch|`` from the reward.

    Args:
        env: the env, with exactly two effectors (a mobile base does not count).
        weight: reward per m/s of unrealised stretch.

    Returns:
        A function of a collected batch (which must hold each limb's ``command``: build the
        pipeline with ``keep_intermediate=True``) returning it with the penalty applied and the
        unrealised stretch under ``("next", "info", "squeeze")``.

    Raises:
        ValueError: the env does not have two effectors.
    """
    effectors = env.effectors
    if len(effectors) != 2:
        raise ValueError(f"the squeeze penalty needs two effectors, the task has {[limb.name for limb in effectors]}; "
                         "set mode.squeeze_weight=0")
    dt = 1.0 / env.control_rate

    def penalise(data: TensorDictBase) -> TensorDictBase:
        positions, unrealised = [], []
        for limb in effectors:
            pos, commanded, reached = effector_motion(limb, data, dt)
            positions.append(pos)
            unrealised.append(commanded - reached)
        squeeze = stretch(*positions, *unrealised).abs().unsqueeze(-1)
        reward = data["next", "reward"]
        data["next", "reward"] = (reward - weight * squeeze).to(reward.dtype)
        data["next", INFO, SQUEEZE] = squeeze.to(torch.float32)  # logged beside the task's terms
        return data

    return penalise
