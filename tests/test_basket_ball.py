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
from unn_rl.modules.analytic_output import make_analytic_output_module
from unn_rl.modules.basket_catcher import make_basket_catcher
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
    """The hand-written catcher through the analytic output modules (identities on the HCL).

    Returns:
        Steps each simulation kept the ball up in its first episode, and the grasp's flags.
    """
    limbs = [make_limb_modules(limb, None if limb.is_virtual or limb.is_base else
                               make_analytic_output_module(limb.chain, limb.robot.config, limb.name))
             for limb in env.limbs]
    policy = make_unn_pipeline(limbs, make_basket_catcher(env.task), trained=None)
    td = env.reset()
    kept, alive = np.zeros(env.batch_size[0]), np.ones(env.batch_size[0], dtype=bool)
    with torch.no_grad():
        for _ in range(steps):
            out = env.step(policy(td))
            td = out["next"]
            kept += out["next", INFO, "kept"][:, 0].numpy() * alive
            alive &= ~out["next", keys.DONE][:, 0].numpy()
    return kept, env.task.grasp.held.copy()


def test_the_catcher_reads_only_its_inputs_and_writes_the_commands():
    env = _env("kuka", "kuka")
    catcher = make_basket_catcher(env.task)
    limbs = ["left", "right", "base"]
    assert catcher.in_keys == [*[keys.effector_state(limb) for limb in limbs], keys.TASK_OBS]
    assert catcher.out_keys == [keys.command(limb) for limb in limbs]
    td = env.reset()
    for limb in env.limbs:
        module = make_limb_modules(limb).input
        td.update(module(td.select(*module.in_keys)))
    out = catcher(td.select(*catcher.in_keys))
    for key in catcher.out_keys:
        assert out[key].shape == (4, keys.COMMAND_DIM) and out[key].abs().max() <= 1
    env.close()


@pytest.mark.parametrize("hand, rule", [("kuka", "each"), ("generic3", "each"), ("hcl_mounted", "each"),
                                        ("kuka", "all"), ("hcl_mounted", "all")])
def test_scripted_catch_keeps_the_ball_up(hand, rule):
    env = _env(hand, hand, batch_size=8, time_limit=150, catch_rule=rule)
    kept, held = _scripted_catch(env, 150)
    np.testing.assert_array_equal(kept, 150)
    assert held.all() if rule == "all" else held.any(axis=1).all()
    env.close()


def test_landing_is_where_the_ball_comes_down_through_the_seat_height():
    env = _env("kuka", "kuka", batch_size=8, catch_point=(1.5, 0.0, 1.1))  # out of the palms' way
    still = env.action_spec.zero()
    td = env.reset()
    height = env.task.seat(env.physics)[:, 2]
    predictions, crossed = [], torch.zeros(8, 3, dtype=torch.float64)
    for step in range(100):
        if step in (0, 30):  # thrown (the ball starts below the seat, rising), and coming down
            predictions.append(env.task.landing(env.physics))
        before = env.task.ball_state(env.physics)[0].clone()  # a view of the physics state
        td = env.step(td.update(still))["next"]
        after = env.task.ball_state(env.physics)[0]
        now = (before[:, 2] >= height) & (after[:, 2] < height)
        # Between two steps the flight is a straight line to well under a millimetre; the
        # integrator (semi-implicit Euler) strays from the parabola by a few millimetres.
        share = ((before[:, 2] - height) / (before[:, 2] - after[:, 2]))[:, None]
        crossed[now] = (before + share * (after - before))[now]
    assert (crossed != 0).any(dim=1).all()  # every ball came down through the seat's height
    for predicted in predictions:
        torch.testing.assert_close(predicted, crossed, atol=1e-2, rtol=0)
    # Now under the seat's height and falling: the ball is its own landing point.
    ball = env.task.ball_state(env.physics)[0]
    assert (ball[:, 2] < height).all()
    torch.testing.assert_close(env.task.landing(env.physics), ball)
    env.close()


def test_the_ball_relative_to_the_base_and_the_catcher_in_either_frame():
    """In the base frame the task observation is the world one less the chassis's state, and the
    catcher, reading either, drives the same trajectory (to float precision)."""
    envs = {frame: _env("hcl_mounted", "hcl_mounted", batch_size=4, time_limit=60, ball_frame=frame)
            for frame in ("world", "base")}
    balls = {}
    for frame, env in envs.items():
        limbs = [make_limb_modules(limb) for limb in env.limbs]
        policy = make_unn_pipeline(limbs, make_basket_catcher(env.task), trained=None, keep_intermediate=True)
        td, trajectory = env.reset(), []
        with torch.no_grad():
            for _ in range(60):
                td = policy(td)
                if frame == "base":
                    chassis = td[keys.effector_state("base")]
                    world = env.task.ball_state(env.physics)
                    torch.testing.assert_close(td[keys.TASK_OBS][:, :3], (world[0] - chassis[:, :3].double()).float(),
                                               atol=1e-5, rtol=0)
                    torch.testing.assert_close(td[keys.TASK_OBS][:, 3:], (world[1] - chassis[:, 3:6].double()).float(),
                                               atol=1e-5, rtol=0)
                td = env.step(td)["next"]
                trajectory.append(env.task.ball_state(env.physics)[0].clone())
        balls[frame] = torch.stack(trajectory)
        env.close()
    assert (balls["world"][-1] - balls["world"][0]).norm(dim=-1).min() > 0.3  # the ball moved
    torch.testing.assert_close(balls["base"], balls["world"], atol=1e-3, rtol=0)


def test_the_episode_ends_when_the_base_strays_beyond_base_reach():
    env = _env("hcl_mounted", "hcl_mounted", batch_size=2, base_reach=0.5, catch_point=(1.5, 0.0, 1.1))
    drive = env.action_spec.zero()
    drive["base", keys.ACTION][0, 0] = 1.0  # simulation 0 drives forward, 1 stays
    rollout = env.rollout(40, policy=lambda td: td.update(drive), break_when_any_done=False)
    terminated = rollout["next", keys.TERMINATED][..., 0]
    end = int(terminated[0].int().argmax())
    assert terminated[0].any() and rollout["next", "base", keys.JOINT_POS][0, end, 0] > 0.5
    assert rollout["next", "base", keys.JOINT_POS][0, end - 1, 0] <= 0.5
    env.close()


@pytest.mark.parametrize("reach_limit", ["end", "tendon"])
def test_a_virtual_hand_driven_away_ends_the_episode_or_is_held_at_reach(reach_limit):
    env = _env("hcl_mounted", "hcl_mounted", batch_size=2, catch_point=(1.5, 0.0, 1.1), reach_limit=reach_limit,
               time_limit=200)
    drive = env.action_spec.zero()
    drive["left", keys.ACTION][0, 1] = 1.0  # simulation 0's left hand drives out sideways, 1 holds still
    rollout = env.rollout(40, policy=lambda td: td.update(drive), break_when_any_done=False)  # the ball still up
    mount = env.task._mounts[0]
    reached = (rollout["next", "left", keys.JOINT_POS][0, :, :3].double() + torch.from_numpy(
        env.task.ready["left"]) - mount).norm(dim=-1)
    terminated = rollout["next", keys.TERMINATED][..., 0]
    if reach_limit == "end":
        assert terminated[0].any() and reached[int(terminated[0].int().argmax())] > env.task.hand_reach
    else:  # at full stretch the hand stays, as an arm's would, and the episode goes on
        # The constraint is soft: the hand overshoots by a centimetre or so as it arrives, then sits at reach.
        assert reached.max() < env.task.hand_reach + 0.02
        torch.testing.assert_close(reached[-10:], torch.full((10,), env.task.hand_reach, dtype=reached.dtype),
                                   atol=0.005, rtol=0)
        assert not terminated[0].any()
    assert not terminated[1].any()
    env.close()


def test_hands_home_pays_for_palms_at_their_ready_points():
    """1 while both virtual hands hold their ready points; it falls as one is driven off, by the
    length scale's Gaussian of its distance averaged over the two hands."""
    env = _env("hcl_mounted", "hcl_mounted", batch_size=2, catch_point=(1.5, 0.0, 1.1), home_scale=0.2)
    drive = env.action_spec.zero()
    drive["left", keys.ACTION][0, 1] = 0.5  # simulation 0's left hand moves sideways, 1 holds still
    rollout = env.rollout(20, policy=lambda td: td.update(drive), break_when_any_done=False)
    home = rollout["next", INFO, "hands_home"][..., 0]
    torch.testing.assert_close(home[1], torch.ones(20), atol=1e-4, rtol=0)
    assert (home[0].diff() < 0).all() and home[0, -1] < 0.9
    left = make_limb_modules(env.limbs[0]).input(rollout["next"][:, -1].clone())
    off = (left[keys.effector_state("left")][0, :3].double() - torch.from_numpy(env.task.ready["left"])).norm()
    torch.testing.assert_close(home[0, -1].double(), (1 + torch.exp(-((off / 0.2) ** 2))) / 2, atol=1e-3, rtol=0)
    env.close()


def test_the_ball_drops_without_a_catch():
    env = _env("kuka", "kuka", batch_size=8, time_limit=150, catch_point=(1.5, 0.0, 1.1))  # out of the palms' way
    still = env.action_spec.zero()
    rollout = env.rollout(150, policy=lambda td: td.update(still), break_when_any_done=False)
    terminated = rollout["next", keys.TERMINATED][..., 0]
    assert terminated.any(dim=1).all()  # every simulation's ball fell
    for sim, end in enumerate(terminated.int().argmax(dim=1).tolist()):
        # The step the ball falls below drop_height earns nothing and is not counted as kept.
        assert rollout["next", "reward"][sim, end] == 0 and rollout["next", INFO, "kept"][sim, end] == 0
        assert (rollout["next", INFO, "kept"][sim, :end] == 1).all()
    env.close()


@pytest.mark.parametrize("hand", ["kuka", "hcl_mounted"])
def test_held_starts_put_the_ball_on_the_palms_in_training_episodes_only(hand):
    """With held_start 1 a training episode's ball starts where a caught ball sits, sticks to the
    still palms and stays up; a test env's episodes, and a training env's at held_start 0, are
    thrown as before."""
    def first_steps(held_start, training):
        env = _env(hand, hand, batch_size=3, held_start=held_start)
        env.task.training = training
        still = env.action_spec.zero()
        rollout = env.rollout(30, policy=lambda td: td.update(still), break_when_any_done=False)
        seat, held = env.task.seat(env.physics), env.task.grasp.held.any(axis=1)
        env.close()
        return rollout, seat, held

    rollout, seat, held = first_steps(1.0, training=True)
    ball = rollout[keys.TASK_OBS][:, 0, :3].double()  # the world frame, the task's default
    torch.testing.assert_close(ball, seat, atol=0.02, rtol=0)  # the still palms have not moved since
    assert held.all() and (rollout["next", INFO, "kept"] == 1).all() and not rollout["next", keys.DONE].any()
    thrown, _, _ = first_steps(0.0, training=True)
    assert (thrown[keys.TASK_OBS][:, 0, :3].double() - ball).norm(dim=-1).min() > 0.5
    for held_start in (0.0, 1.0):
        torch.testing.assert_close(first_steps(held_start, training=False)[0][keys.TASK_OBS], thrown[keys.TASK_OBS])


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
    assert [limb.name for limb in env.effectors] == ["left", "right"] and env.limbs[2].name == "base"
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
    with pytest.raises(ValueError, match="ball_frame must be one of"):
        BasketBall({"left": load_robot_config("kuka"), "right": load_robot_config("kuka")}, ball_frame="chassis")
    with pytest.raises(ValueError, match="reach_limit must be one of"):
        BasketBall({"left": load_robot_config("kuka"), "right": load_robot_config("kuka")}, reach_limit="wall")
    with pytest.raises(ValueError, match="held_start must be a share in"):
        BasketBall({"left": load_robot_config("kuka"), "right": load_robot_config("kuka")}, held_start=1.5)
    with pytest.raises(ValueError, match="base_reach must be > 0"):
        BasketBall({"left": load_robot_config("kuka"), "right": load_robot_config("kuka")}, base_reach=0.0)
    with pytest.raises(ValueError, match="flight_time needs 0 < low <= high"):
        BasketBall({"left": load_robot_config("kuka"), "right": load_robot_config("kuka")}, flight_time=(1.0, 0.5))
    with pytest.raises(ValueError, match=r"ready point of limb 'left' \(robot 'kuka'\).*out of reach"):
        _env("kuka", "kuka", ready={"left": (2.0, 0.1, 0.9), "right": (0.3, -0.12, 0.95)})
