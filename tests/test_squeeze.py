"""The squeeze penalty: it charges the stretch two effectors are commanded and do not carry out."""
import pytest
import torch
from command_batch import one_step_batch
from tensordict import TensorDict

from unn_rl import keys
from unn_rl.envs.robot_config import load_robot_config
from unn_rl.envs.tasks.cooperative_plank import CooperativeMovePlank
from unn_rl.envs.tasks.raise_plank import RaisePlank
from unn_rl.envs.unn_env import INFO, UNNEnv
from unn_rl.squeeze import SQUEEZE, make_squeeze_penalty, stretch

WEIGHT = 0.5


def test_stretch_is_the_relative_speed_along_the_line_between_the_points():
    first, second = torch.tensor([1.0, 0.0, 0.0]), torch.zeros(3)
    assert stretch(first, second, torch.tensor([2.0, 5.0, 0.0]), torch.tensor([0.0, -1.0, 3.0])) == 2.0
    assert stretch(first, second, torch.zeros(3), torch.tensor([0.5, 4.0, 0.0])) == -0.5


def _env(robot: str) -> UNNEnv:
    config = load_robot_config(robot)
    return UNNEnv(CooperativeMovePlank({"left": config, "right": config}), batch_size=2)


def _line(env: UNNEnv, data: TensorDict) -> torch.Tensor:
    left, right = (limb.chain(data[keys.joint_pos(limb.name)])[0] for limb in env.limbs)
    return torch.nn.functional.normalize(left - right, dim=-1).float()


def test_an_unrealised_stretch_is_charged_and_a_sideways_command_is_not():
    env = _env("generic3")
    data = one_step_batch(env, torch.zeros(2, 6))
    line = _line(env, data)
    sideways = torch.nn.functional.normalize(torch.linalg.cross(line, torch.tensor([0.0, 0.0, 1.0]).expand_as(line)),
                                             dim=-1)
    data[keys.command("left")] = torch.cat([0.1 * line + 0.3 * sideways, torch.zeros(2, 3)], dim=-1)
    out = make_squeeze_penalty(env, WEIGHT)(data)
    expected = 0.1 * keys.COMMAND_LINEAR_SCALE  # m/s along the line; the sideways part is no stretch
    torch.testing.assert_close(out["next", INFO, SQUEEZE], torch.full((2, 1), expected))
    torch.testing.assert_close(out["next", "reward"], torch.full((2, 1), 1 - WEIGHT * expected))
    env.close()


def test_a_stretch_the_effectors_carry_out_costs_nothing():
    env = _env("hcl")  # a free effector: its first three joint coordinates are its position
    line = _line(env, one_step_batch(env, torch.zeros(2, 6)))
    command = torch.cat([0.2 * line, torch.zeros(2, 3)], dim=-1)
    step = (command[:, :3] * keys.COMMAND_LINEAR_SCALE / env.control_rate).double()
    nq = env.limbs[0].nq
    moved = {"left": torch.cat([step, torch.zeros(2, nq - 3, dtype=step.dtype)], dim=-1), "right": 0}
    out = make_squeeze_penalty(env, WEIGHT)(one_step_batch(env, command, moved))
    assert out["next", INFO, SQUEEZE].abs().max() < 1e-4
    env.close()


def test_a_task_without_two_effectors_is_refused_with_the_setting_to_change():
    env = UNNEnv(RaisePlank({"arm": load_robot_config("kuka")}), batch_size=2)
    with pytest.raises(ValueError, match="squeeze_weight=0"):
        make_squeeze_penalty(env, WEIGHT)
    env.close()
