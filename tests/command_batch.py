"""One step's collected batch for the command-penalty tests: joint positions now and next, commands."""
from __future__ import annotations

from collections.abc import Mapping

import torch
from tensordict import TensorDict

from unn_rl import keys
from unn_rl.envs.unn_env import UNNEnv


def one_step_batch(env: UNNEnv, left_command: torch.Tensor,
                   moved: Mapping[str, torch.Tensor | float] | None = None) -> TensorDict:
    """A batch of one step from the env's reset state: the left effector commanded ``left_command``,
    every other limb nothing; each limb's joints move by ``moved[limb]`` (or not at all); reward 1.

    Args:
        env: a two-simulation env.
        left_command: the left limb's command, (2, 6).
        moved: per limb, the joint displacement over the step.
    """
    reset = env.reset()
    data = TensorDict({}, batch_size=[2])
    for limb in env.limbs:
        pos = reset[keys.joint_pos(limb.name)]
        data[keys.joint_pos(limb.name)] = pos
        data["next", *keys.joint_pos(limb.name)] = pos + (0 if moved is None else moved[limb.name])
        data[keys.command(limb.name)] = left_command if limb.name == "left" else torch.zeros(2, 6)
    data["next", "reward"] = torch.ones(2, 1)
    return data
