"""The plank tasks: specs and random episodes for every pairing, scripted grasps, weld grasping."""
import itertools

import numpy as np
import pytest
import torch
from scripted_grasp import ScriptedGrasp
from torchrl.envs.utils import check_env_specs

from unn_rl import keys
from unn_rl.envs.robot_config import available_robots, load_robot_config
from unn_rl.envs.tasks.base import TaskInterfaceError
from unn_rl.envs.tasks.cooperative_plank import CooperativeMovePlank, DualArmRaisePlank
from unn_rl.envs.tasks.raise_plank import RaisePlank
from unn_rl.envs.unn_env import INFO, UNNEnv
from unn_rl.modules.rotations import matrix_to_rotvec, quat_to_matrix
from unn_rl.recovery import TRACKING, make_residual_reward

# Every robot that fits a plank task's limbs (arms and the HCL effector), in every pairing.
FITTING = [name for name in available_robots() if load_robot_config(name).kind in ("arm", "virtual")]
PAIRINGS = [(RaisePlank, {"arm": r}) for r in FITTING]
PAIRINGS += [(task, {"left": a, "right": b}) for task in (CooperativeMovePlank, DualArmRaisePlank)
             for a, b in itertools.product(FITTING, repeat=2)]


def _task(task, robots, **kwargs):
    return task({limb: load_robot_config(name) for limb, name in robots.items()}, **kwargs)


def _name(task, robots):
    return f"{task.name}-{'-'.join(robots.values())}"


@pytest.mark.parametrize("task, robots", PAIRINGS, ids=[_name(t, r) for t, r in PAIRINGS])
def test_specs_and_random_episode(task, robots):
    torch.manual_seed(0)  # the random actions
    env = UNNEnv(_task(task, robots, time_limit=150), batch_size=4)
    check_env_specs(env)
    rollout = env.rollout(150, break_when_any_done=False)
    assert all(torch.isfinite(v).all() for v in rollout.values(True, True) if v.dtype.is_floating_point)
    assert rollout["next", INFO, "diverged"].sum() == 0
    assert rollout["next", keys.TRUNCATED][:, -1].all()  # one whole episode, to its time limit
    env.close()


def _grasp_points(env):
    """Each limb's grasp point, the pad's half height above the plank's surface (pressing 1 cm in)."""
    task = env.task
    rise = torch.tensor([0.0, 0.0, task.pad_size[-1] - 0.01], dtype=torch.float64)
    if isinstance(task, RaisePlank):
        centre, _ = task.plank_pose(env.physics)
        return [centre + rise + torch.tensor([0.0, 0.0, task.plank_size[2]], dtype=torch.float64)]
    return [point + rise for point in task._targets(env.physics)]


GRASPS = [(RaisePlank, {"arm": "kuka"}, "raised"), (RaisePlank, {"arm": "generic2"}, "raised"),
          (RaisePlank, {"arm": "hcl"}, "raised"),
          (CooperativeMovePlank, {"left": "generic3", "right": "generic3"}, "near_goal"),
          (CooperativeMovePlank, {"left": "hcl", "right": "hcl"}, "near_goal"),
          (DualArmRaisePlank, {"left": "kuka", "right": "kuka"}, "near_goal"),
          (DualArmRaisePlank, {"left": "hcl", "right": "hcl"}, "near_goal")]
GRASPS = [(*grasp, "weld") for grasp in GRASPS]
GRASPS += [(CooperativeMovePlank, {"left": "generic3", "right": "generic2"}, "near_goal", "ball"),
           (DualArmRaisePlank, {"left": "kuka", "right": "kuka"}, "near_goal", "ball")]


@pytest.mark.parametrize("task, robots, metric, joint", GRASPS, ids=[f"{_name(t, r)}-{j}" for t, r, _, j in GRASPS])
def test_scripted_trajectory_picks_up_and_lifts_the_plank(task, robots, metric, joint):
    env = UNNEnv(_task(task, robots, grasp_joint=joint), batch_size=4, seed=3)
    start = env.task.plank_start[2]
    goal = env.task.target_height if isinstance(env.task, RaisePlank) else env.task.goal.numpy()
    lift = [0.0, 0.0, 0.3] if isinstance(env.task, RaisePlank) else goal - env.task.plank_start
    policy = ScriptedGrasp(env, _grasp_points, lift, face_down=False)
    rollout = env.rollout(250, policy, break_when_any_done=False)
    centre, _ = env.task.plank_pose(env.physics)
    assert env.task.grasp.held.all(), env.task.grasp.held
    assert (centre[:, 2] > start + 0.2).all(), (centre[:, 2], start, goal)
    assert (rollout["next", INFO, metric].sum(1) > 50).all()
    # Held from the first grasp on, and the observation's flags say so.
    flags = rollout["next", keys.TASK_OBS][..., -len(robots):] if task is not DualArmRaisePlank else \
        rollout["next", keys.TASK_OBS][..., -2 * len(robots):-len(robots)]
    assert (flags[:, -1] == 1).all()
    env.close()


def test_weld_switches_on_where_the_pad_touches_without_moving_the_plank():
    env = UNNEnv(_task(RaisePlank, {"arm": "hcl"}), batch_size=2, seed=0)
    policy = ScriptedGrasp(env, _grasp_points, [0.0, 0.0, 0.3], face_down=False)
    td = env.reset()
    for _ in range(200):
        before, _ = env.task.plank_pose(env.physics)
        before, was_held = before.clone(), env.task.grasp.held.copy()
        td = env.step(policy(td))["next"]
        after, _ = env.task.plank_pose(env.physics)
        onset = env.task.grasp.held[:, 0] & ~was_held[:, 0]
        if onset.any():
            assert (after[onset] - before[onset]).norm(dim=-1).max() < 0.01
    assert env.task.grasp.held.all()
    # The next episode starts released, on the support.
    env.task.initialize_episodes(env.physics, np.array([0]), [np.random.default_rng(0)])
    assert not env.task.grasp.held[0].any() and env.physics.eq_active[0].sum() == 0
    env.close()


def _turn(rot_from: torch.Tensor, rot_to: torch.Tensor) -> torch.Tensor:
    """The angle (rad) of the rotation from one orientation (batch, 3, 3) to another."""
    return matrix_to_rotvec(rot_to @ rot_from.transpose(-1, -2)).norm(dim=-1)


@pytest.mark.parametrize("joint", ["weld", "ball"])
def test_ball_grasps_hold_the_pads_centres_and_let_the_pads_turn_on_the_plank(joint):
    """Two HCL pads holding the cooperative plank yaw in place at 1 rad/s for 0.5 s: welded, they
    turn the plank; on ball joints the plank stays, and each pad's centre stays where it met it."""
    env = UNNEnv(_task(CooperativeMovePlank, {"left": "hcl", "right": "hcl"}, grasp_joint=joint), batch_size=2, seed=0)
    policy = ScriptedGrasp(env, _grasp_points, [0.0, 0.0, 0.2], face_down=False)
    td = env.reset()
    for _ in range(200):
        td = env.step(policy(td))["next"]
    assert env.task.grasp.held.all()

    def poses():
        centre, quat = env.task.plank_pose(env.physics)
        plank_rot = quat_to_matrix(quat)
        pads = env.task.effectors(env.physics)
        grips = [(plank_rot.transpose(-1, -2) @ (pos - centre)[..., None])[..., 0] for pos, _ in pads]
        return [rot.clone() for _, rot in pads], plank_rot, grips

    pad_rots, plank_rot, grips = poses()
    yaw = torch.tensor([[0.0, 0.0, 0.0, 0.0, 0.0, 1.0 / keys.COMMAND_ANGULAR_SCALE]]).expand(2, 6)
    for _ in range(round(env.control_rate / 2)):
        for limb in env.limbs:
            td[keys.action(limb.name)] = yaw.clone()
        td = env.step(td)["next"]
    pad_rots_end, plank_rot_end, grips_end = poses()
    pad_turns = [_turn(a, b) for a, b in zip(pad_rots, pad_rots_end)]
    plank_turn = _turn(plank_rot, plank_rot_end)
    print(f"{joint}: the pads turned {[t.tolist() for t in pad_turns]} rad, the plank {plank_turn.tolist()}, "
          f"the grips moved {[(b - a).norm(dim=-1).tolist() for a, b in zip(grips, grips_end)]} m")
    assert all((turn > 0.2).all() for turn in pad_turns)
    if joint == "weld":
        assert (plank_turn > 0.1).all()
    else:
        assert (plank_turn < 0.05).all()
        assert all(((b - a).norm(dim=-1) < 0.01).all() for a, b in zip(grips, grips_end))
    env.close()


def test_dual_arm_pads_catch_only_together():
    env = UNNEnv(_task(DualArmRaisePlank, {"left": "hcl", "right": "hcl"}), batch_size=1, seed=0)
    policy = ScriptedGrasp(env, _grasp_points, [0.0, 0.0, 0.3], face_down=False)
    td = env.reset()
    for _ in range(150):
        td = env.step(policy(td))["next"]
        touching, held = env.task.grasp.touching[0], env.task.grasp.held[0]
        assert held.all() or not held.any()  # both pads or none
        if held.any() and not touching.all():
            break  # held from an earlier step where both touched
    assert env.task.grasp.held.all()
    env.close()


@pytest.mark.parametrize("robot", ["hcl", "kuka"])
def test_held_plank_sinks_little_under_a_zero_command(robot):
    """Both effectors hold the dual-arm plank still: under a zero command it sinks under 2 cm in 1 s.

    Gravity compensation holds up an effector, not its load; the servos' stiffness must.
    """
    env = UNNEnv(_task(DualArmRaisePlank, {"left": robot, "right": robot}), batch_size=2, seed=3)
    policy = ScriptedGrasp(env, _grasp_points, env.task.goal.numpy() - env.task.plank_start, face_down=False)
    td = env.reset()
    for _ in range(250):
        td = env.step(policy(td))["next"]
    assert env.task.grasp.held.all()
    lifted = env.task.plank_pose(env.physics)[0][:, 2].clone()
    zero = torch.zeros(2, 6, dtype=torch.float64)
    for _ in range(round(env.control_rate)):  # one second
        for limb, output in zip(env.limbs, policy.outputs):
            action = zero if output is None else output(zero, td[limb.name, keys.JOINT_POS].double(),
                                                          td[limb.name, keys.JOINT_VEL].double())
            td[keys.action(limb.name)] = action.float()
        td = env.step(td)["next"]
    sunk = lifted - env.task.plank_pose(env.physics)[0][:, 2]
    print(f"{robot}: the held plank sank {sunk.tolist()} m in 1 s")
    assert env.task.grasp.held.all()
    assert (sunk.abs() < 0.02).all(), sunk
    env.close()


def test_hcl_tracking_makes_pulling_a_held_plank_apart_cost():
    """Eq. 15 on the HCL: held, a lift is carried out (tracking near 1), a pull apart is not.

    Without tracking, a command the welded effectors cannot carry out costs the HCL nothing.
    """
    env = UNNEnv(_task(DualArmRaisePlank, {"left": "hcl", "right": "hcl"}), batch_size=2, seed=3)
    policy = ScriptedGrasp(env, _grasp_points, env.task.goal.numpy() - env.task.plank_start, face_down=False)
    tracking = make_residual_reward(env, alpha=50.0, angular_weight=0.25, weight=1.0, env_reward_weight=0.0)
    td = env.reset()
    for _ in range(250):
        td = env.step(policy(td))["next"]
    assert env.task.grasp.held.all()
    speed = 0.1  # normalised: 0.2 m/s
    commands = {"lift": {"left": [0, 0, speed], "right": [0, 0, speed]},
                "pull apart": {"left": [0, speed, 0], "right": [0, -speed, 0]}}  # left is at +y
    scores = {}
    for name, linear in commands.items():
        steps = []
        for _ in range(10):
            for limb in ("left", "right"):
                td[keys.command(limb)] = torch.tensor([linear[limb] + [0.0] * 3]).expand(2, 6).float()
                td[keys.action(limb)] = td[keys.command(limb)]  # the HCL's action is its command
            td = env.step(td)
            steps.append(tracking(td.clone())["next", INFO, TRACKING])
            td = td["next"]
        scores[name] = torch.cat(steps).mean().item()
    print(f"tracking while held: {scores}")
    assert scores["lift"] > 0.95 and scores["pull apart"] < scores["lift"] - 0.1, scores
    env.close()


def test_one_env_of_a_batch_matches_a_batch_of_one_through_a_grasp():
    """Welds switch per simulation: simulation 0 of 8 grasps exactly as a batch of 1 does."""
    robots = {"left": "generic3", "right": "generic3"}
    big = UNNEnv(_task(CooperativeMovePlank, robots), batch_size=8, seed=5)
    small = UNNEnv(_task(CooperativeMovePlank, robots), batch_size=1, seed=5, nthread=0)
    policy = ScriptedGrasp(big, _grasp_points, [0.0, 0.0, 0.3], face_down=False)
    td_big, td_small = big.reset(), small.reset()
    for _ in range(200):
        td_big = policy(td_big)
        for limb in ("left", "right"):
            td_small[keys.action(limb)] = td_big[keys.action(limb)][:1]
        out_big, td_big = big.step_and_maybe_reset(td_big)
        out_small, td_small = small.step_and_maybe_reset(td_small)
        for key in [("next", "left", "joint_pos"), ("next", "task_obs"), ("next", "reward")]:
            assert torch.equal(out_big[key][:1], out_small[key]), key
    assert small.task.grasp.held.all()
    big.close(), small.close()


def test_bad_plank_settings_are_refused():
    with pytest.raises(TaskInterfaceError, match="limb 'left' takes arm or virtual"):
        _task(CooperativeMovePlank, {"left": "leg_type1", "right": "kuka"})
    with pytest.raises(ValueError, match="ready must give a position for each limb"):
        _task(RaisePlank, {"arm": "kuka"}, ready={"left": (0.3, 0.0, 0.7)})
    with pytest.raises(ValueError, match=r"ready point of limb 'arm' \(robot 'kuka'\).*out of reach"):
        UNNEnv(_task(RaisePlank, {"arm": "kuka"}, ready={"arm": (3.0, 0.0, 0.7)}), batch_size=1)
    with pytest.raises(ValueError, match="plank_size needs 3 values"):
        _task(RaisePlank, {"arm": "kuka"}, plank_size=(0.1, 0.2))
    with pytest.raises(ValueError, match=r"grasp joint 'hinge' is not one of \('weld', 'ball'\)"):
        UNNEnv(_task(RaisePlank, {"arm": "kuka"}, grasp_joint="hinge"), batch_size=1)
