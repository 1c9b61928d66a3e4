"""The unrealised-command penalty: every component of a command the effectors do not carry out costs."""
import torch
from command_batch import one_step_batch

from unn_rl import keys
from unn_rl.envs.robot_config import load_robot_config
from unn_rl.envs.tasks.cooperative_plank import CooperativeMovePlank
from unn_rl.envs.unn_env import INFO, UNNEnv
from unn_rl.unrealised import UNREALISED, make_unrealised_penalty

WEIGHT = 0.5
ANGULAR_WEIGHT = 0.25


def _env() -> UNNEnv:
    config = load_robot_config("hcl")  # a free effector: its first three joint coordinates are its position
    return UNNEnv(CooperativeMovePlank({"left": config, "right": config}), batch_size=2)


def test_a_command_not_carried_out_costs_its_speed_averaged_over_the_effectors():
    env = _env()
    linear, angular = 0.1, 0.2  # shares of the command encoding's range
    command = torch.tensor([[linear, 0.0, 0.0, 0.0, 0.0, angular]] * 2)
    out = make_unrealised_penalty(env, WEIGHT, ANGULAR_WEIGHT)(one_step_batch(env, command))
    rate = (linear * keys.COMMAND_LINEAR_SCALE + ANGULAR_WEIGHT * angular * keys.COMMAND_ANGULAR_SCALE) / 2
    torch.testing.assert_close(out["next", INFO, UNREALISED], torch.full((2, 1), rate))
    torch.testing.assert_close(out["next", "reward"], torch.full((2, 1), 1 - WEIGHT * rate))
    env.close()


def test_a_command_the_effector_carries_out_costs_nothing():
    env = _env()
    command = torch.tensor([[0.2, -0.1, 0.05, 0.0, 0.0, 0.0]] * 2)
    step = (command[:, :3] * keys.COMMAND_LINEAR_SCALE / env.control_rate).double()
    nq = env.limbs[0].nq
    moved = torch.cat([step, torch.zeros(2, nq - 3, dtype=step.dtype)], dim=-1)
    batch = one_step_batch(env, command, {"left": moved, "right": 0})
    out = make_unrealised_penalty(env, WEIGHT, ANGULAR_WEIGHT)(batch)
    assert out["next", INFO, UNREALISED].abs().max() < 1e-4
    torch.testing.assert_close(out["next", "reward"], torch.ones(2, 1), atol=1e-4, rtol=0)
    env.close()
