"""Basket-Ball: specs and random episodes for every pairing, a scripted catch, the base as a limb."""
import itertools

import numpy as np
import pytest
import torch
from tensordict.nn import TensorDictModule
from torchrl.envs.utils import check_env_specs

from unn_rl import keys
from unn_rl.envs.robot_config import available_robots, load_robot_config
from unn_rl.envs.tasks.base import TaskInterfaceError
from unn_rl.envs.tasks.basket_ball import BasketBall
from unn_rl.envs.unn_env import INFO, UNNEnv
from unn_rl.modes import UNNTransferMode, make_mode_policy, task_module_contract
from unn_rl.modules.networks import GaussianMLP
from unn_rl.modules.task_module import make_task_network
from unn_rl.pipeline import make_limb_modules, make_unn_pipeline
from unn_rl.store import save_module

# Every hand that rides on the base: the arms and the mounted HCL effector, in every pairing.
HANDS = [name for name in available_robots() if load_robot_config(name).kind == "arm"] + ["hcl_mounted"]
PAIRINGS = list(itertools.product(HANDS, repeat=2))


def _env(left, right, batch_size=4, **kwargs):
    task = BasketBall({"left": load_robot_config(left), "right": load_robot_config(right)}, **kwargs)
    return UNNEnv(task, batch_size=batch_size, seed=0)


@pytest.mark.parametrize("left, right", PAIRINGS, ids=[f"{a}-{b}" for a, b in PAIRINGS])
def test_specs_and_random_episode(left, right):
    torch.manual_seed(0)  # the random actions
    env = _env(left, right, time_limit=100)
    check_env_specs(env)
    assert [limb.name for limb in env.limbs] == ["left", "right", "base"]
    rollout = env.rollout(100, break_when_any_done=False)
    assert all(torch.isfinite(v).all() for v in rollout.values(True, True) if v.dtype.is_floating_point)
    assert rollout["next", INFO, "diverged"].sum() == 0
    env.close()


def _scripted_catch(env, steps):
    """Drives the base so the ball comes down between the palms; the hands hold still.

    Returns:
        Steps each simulation kept the ball up in its first episode, and the grasp's flags.
    """
    task, (left, right, base) = env.task, env.limbs
    palm_centre = torch.tensor((task.ready["left"] + task.ready["right"]) / 2, dtype=torch.float64)
    palm_top = palm_centre[2] + 0.04 + task.ball_radius
    gravity = -float(env.model.opt.gravity[2])
    td = env.reset()
    kept, alive = np.zeros(env.batch_size[0]), np.ones(env.batch_size[0], dtype=bool)
    for _ in range(steps):
        ball, velocity = task.ball_state(env.physics)
        # Where the ball comes down to the palms' height: the base goes where that is between them.
        disc = (velocity[:, 2] ** 2 + 2 * gravity * (ball[:, 2] - palm_top)).clamp_min(0)
        fall_time = ((velocity[:, 2] + disc.sqrt()) / gravity).clamp_min(0)
        landing = ball[:, :2] + velocity[:, :2] * fall_time[:, None]
        chassis = torch.from_numpy(env.physics.qpos[:, base.qpos_indices])
        base_velocity = 10.0 * (landing - palm_centre[:2] - chassis) + velocity[:, :2] * (fall_time[:, None] < 0.1)
        td[keys.action(base.name)] = (base_velocity / base.action_scale[0]).clamp(-1, 1).float()
        for hand in (left, right):
            td[keys.action(hand.name)] = torch.zeros(env.batch_size[0], hand.action_dim)
        out = env.step(td)
        td = out["next"]
        kept += out["next", INFO, "kept"][:, 0].numpy() * alive
        alive &= ~out["next", keys.DONE][:, 0].numpy()
    return kept, task.grasp.held.copy()


@pytest.mark.parametrize("hand, rule", [("kuka", "each"), ("generic3", "each"), ("hcl_mounted", "each"),
                                        ("kuka", "all"), ("hcl_mounted", "all")])
def test_scripted_catch_keeps_the_ball_up(hand, rule):
    env = _env(hand, hand, batch_size=8, time_limit=150, catch_rule=rule)
    kept, held = _scripted_catch(env, 150)
    np.testing.assert_array_equal(kept, 150)
    assert held.all() if rule == "all" else held.any(axis=1).all()
    env.close()


def test_the_ball_drops_without_a_catch():
    env = _env("kuka", "kuka", batch_size=8, time_limit=150, catch_point=(1.5, 0.0, 1.1))  # out of the palms' way
    still = {key: torch.zeros(spec.shape) for key, spec in env.action_spec.items(True, True)}
    rollout = env.rollout(150, policy=lambda td: td.update(still), break_when_any_done=False)
    terminated = rollout["next", keys.TERMINATED][..., 0]
    assert terminated.any(dim=1).all()  # every simulation's ball fell
    for sim, end in enumerate(terminated.int().argmax(dim=1).tolist()):
        # The step the ball falls below drop_height earns nothing and is not counted as kept.
        assert rollout["next", "reward"][sim, end] == 0 and rollout["next", INFO, "kept"][sim, end] == 0
        assert (rollout["next", INFO, "kept"][sim, :end] == 1).all()
    env.close()


def test_hands_report_in_the_chassis_frame():
    """An arm's palm and a virtual hand at the same ready point report the same effector position."""
    arm, virtual = _env("kuka", "kuka"), _env("hcl_mounted", "hcl_mounted")
    for env in (arm, virtual):
        td = env.reset()
        for limb in env.limbs[:2]:
            state = make_limb_modules(limb).input(td.clone())[keys.effector_state(limb.name)]
            np.testing.assert_allclose(state[:, :3].numpy(), np.tile(env.task.ready[limb.name], (4, 1)), atol=0.01)
        env.close()


def test_the_base_is_a_limb_with_a_fixed_analytic_module(tmp_path):
    env = _env("kuka", "kuka")
    limbs = [make_limb_modules(limb) for limb in env.limbs]
    assert isinstance(limbs[2].output, TensorDictModule) and not isinstance(limbs[2].output, GaussianMLP)
    # Fine-tuning trains the arms' output modules; the base's runs as it is.
    actor = make_unn_pipeline(limbs, make_task_network(3, env.task.task_obs_dim), trained=keys.OUTPUT_STAGE)
    out = actor(env.reset())
    assert out[keys.sample(keys.OUTPUT_STAGE)].shape == (4, 10)
    assert out[keys.action("base")].shape == (4, 2)
    # Both arms are the same robot: the run stores one module per limb, not one over the other.
    task_file = save_module(tmp_path / "basket_ball_task", make_task_network(3, env.task.task_obs_dim),
                            task_module_contract(env), owner_kind="task")
    mode = UNNTransferMode(task_module=str(task_file), finetune_fraction=0.3, original_frames=16384)
    stored = make_mode_policy(mode, env, frames_per_batch=4096).stored
    assert sorted(s.filename for s in stored) == ["kuka_left_output.unnmod", "kuka_right_output.unnmod"]
    env.close()


def test_bad_basket_ball_settings_are_refused():
    with pytest.raises(TaskInterfaceError, match="floats free and cannot ride on the base.*hcl_mounted"):
        BasketBall({"left": load_robot_config("hcl"), "right": load_robot_config("hcl")})
    with pytest.raises(TaskInterfaceError, match="limb 'left' takes arm or virtual"):
        BasketBall({"left": load_robot_config("leg_type1"), "right": load_robot_config("kuka")})
    with pytest.raises(ValueError, match="flight_time needs 0 < low <= high"):
        BasketBall({"left": load_robot_config("kuka"), "right": load_robot_config("kuka")}, flight_time=(1.0, 0.5))
    with pytest.raises(ValueError, match=r"ready point of limb 'left' \(robot 'kuka'\).*out of reach"):
        _env("kuka", "kuka", ready={"left": (2.0, 0.1, 0.9), "right": (0.3, -0.12, 0.95)})
