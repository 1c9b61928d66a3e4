"""The unrealised-command penalty: the rate at which a robot falls short of its task module's commands.

A task module that commands what its robot cannot carry out, saturated joints or two held
effectors turning one plank two ways, learns how that robot answers such commands, and another
robot answers them otherwise (``results/cooperative_plank/README.md``: the squeeze penalty took
the stretch away, and the module went on relying on the angular commands, then on the linear
ones). Eq. 15's tracking makes them cost as ``exp(-alpha d)``, nearly flat at such errors; this
penalty is linear in ``d / dt``, Eq. 15's pose distance over one control period (m/s, rotation
counted at ``angular_weight`` m/rad), averaged over the effectors, so every unrealised component
of every command costs, however large. Commands the robot carries out cost nothing.
"""
from __future__ import annotations

from collections.abc import Callable

import torch
from tensordict import TensorDictBase

from unn_rl.envs.unn_env import INFO, UNNEnv
from unn_rl.recovery import mean_command_error

UNREALISED = "unrealised"  # the info key of the unrealised command rate (m/s), unweighted


def make_unrealised_penalty(env: UNNEnv, weight: float, angular_weight: float
                            ) -> Callable[[TensorDictBase], TensorDictBase]:
    """A batch transform subtracting ``weight`` times the effectors' mean unrealised command rate from the reward.

    Args:
        env: the env (for its effectors' kinematic chains and its control period).
        weight: reward per m/s of unrealised command.
        angular_weight: metres per radian of the orientation error (Eq. 15's).

    Returns:
        A function of a collected batch (which must hold each limb's ``command``: build the
        pipeline with ``keep_intermediate=True``) returning it with the penalty applied and the
        unrealised rate under ``("next", "info", "unrealised")``.
    """
    dt = 1.0 / env.control_rate
    effectors = env.effectors  # a mobile base carries out its command itself

    def penalise(data: TensorDictBase) -> TensorDictBase:
        unrealised = (mean_command_error(effectors, data, angular_weight, dt) / dt).unsqueeze(-1)
        reward = data["next", "reward"]
        data["next", "reward"] = (reward - weight * unrealised).to(reward.dtype)
        data["next", INFO, UNREALISED] = unrealised.to(torch.float32)  # logged beside the task's terms
        return data

    return penalise
