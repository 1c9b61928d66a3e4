"""Biped Walk: specs and random episodes for each leg pairing, the task observation against
MuJoCo's own centre of mass, the distance metric, and the UNN on the shipped leg modules."""
import dataclasses
from pathlib import Path

import mujoco
import numpy as np
import pytest
import torch
from omegaconf import OmegaConf
from torchrl.envs.utils import ExplorationType, check_env_specs, set_exploration_type

from unn_rl import keys
from unn_rl.conf import CONF_DIR
from unn_rl.config import ConfigError, PPOConfig, load_section
from unn_rl.envs.robot_config import available_robots, load_robot_config
from unn_rl.envs.tasks.base import TaskInterfaceError
from unn_rl.envs.tasks.biped_walk import ORIENTATION_HOMES, PELVIS, BipedWalk
from unn_rl.envs.unn_env import INFO, UNNEnv
from unn_rl.modes import PrimitiveMode, UNNMode, UNNTransferMode, make_mode_policy, task_module_contract
from unn_rl.modules.analytic_output import POSTURE_GAIN, AnalyticOutputModule
from unn_rl.modules.networks import PRIOR_SHRINK
from unn_rl.modules.task_module import make_task_network
from unn_rl.pipeline import make_limb_modules
from unn_rl.store import save_module

LEGS = [name for name in available_robots() if load_robot_config(name).kind == "leg"]
PAIRINGS = [(left, right) for left in LEGS for right in LEGS]  # Table 2 uses Leg 1/1 and Leg 1/2


def _env(left, right, batch_size=4, **kwargs):
    robots = {"left": load_robot_config(left), "right": load_robot_config(right)}
    return UNNEnv(BipedWalk(robots, **kwargs), batch_size=batch_size, nthread=1)


def _shipped_postures():
    """The stance postures of ``conf/task/biped_walk.yaml``, robot name to joint positions."""
    return OmegaConf.to_container(OmegaConf.load(Path(CONF_DIR) / "task" / "biped_walk.yaml").posture)


def _random_step(env, td, generator):
    """One step of uniform random actions in [-1, 1] on every limb; returns the step's "next"."""
    for limb in env.limbs:
        td[limb.name, keys.ACTION] = torch.rand(*env.batch_size, limb.action_dim, generator=generator) * 2 - 1
    return env.step(td)["next"]


def _pelvis_velocity(env, sim=0):
    """MuJoCo's pelvis velocity of simulation ``sim``, world frame: angular (3), then linear (3)."""
    velocity = np.zeros(6)
    mujoco.mj_objectVelocity(env.model, env.physics.data_for(sim), mujoco.mjtObj.mjOBJ_BODY,
                             env.model.body(PELVIS).id, velocity, 0)
    return velocity


@pytest.mark.parametrize("left, right, planar", [(*p, False) for p in PAIRINGS] + [("leg_type1", "leg_type2", True)],
                         ids=["-".join(p) for p in PAIRINGS] + ["leg_type1-leg_type2-planar"])
def test_specs_and_random_episode(left, right, planar):
    env = _env(left, right, planar=planar)
    check_env_specs(env)
    assert env.observation_spec[keys.TASK_OBS].shape[-1] == 11  # paper 3.6
    rollout = env.rollout(100, break_when_any_done=False)
    assert all(torch.isfinite(v).all() for v in rollout.values(True, True) if v.dtype.is_floating_point)
    assert rollout["next", INFO, "diverged"].sum() == 0
    assert rollout["next", keys.TERMINATED].any()  # random legs fall, and a fall ends the episode
    env.close()


@pytest.mark.parametrize("planar", [False, True])
def test_observation_matches_mujoco_and_distance_is_displacement(planar):
    env = _env("leg_type1", "leg_type2", batch_size=2, planar=planar)
    td = env.reset()
    generator = torch.Generator().manual_seed(0)
    distance = torch.zeros(2)
    for _ in range(15):
        td = _random_step(env, td, generator)
        distance += td[INFO, "distance"].reshape(-1)
    data = env.physics.data_for(0)
    pelvis = env.model.body(PELVIS).id
    obs = td[keys.TASK_OBS][0].double().numpy()
    np.testing.assert_allclose(obs[:3], data.xpos[pelvis] - data.subtree_com[pelvis], atol=1e-5)
    velocity = _pelvis_velocity(env)
    np.testing.assert_allclose(obs[3:6], velocity[3:], atol=1e-4)
    np.testing.assert_allclose(obs[6:9], velocity[:3], atol=1e-4)
    np.testing.assert_allclose(obs[9:], data.xpos[pelvis][[2, 1]], atol=1e-5)
    assert distance[0].item() == pytest.approx(data.xpos[pelvis][0], abs=1e-5)  # every episode starts at x = 0
    if planar:  # held in the sagittal plane, pitching only
        assert data.xpos[pelvis][1] == 0 and abs(velocity[1]) > 1e-3 and velocity[0] == velocity[2] == 0
    env.close()


@pytest.mark.parametrize("planar", [False, True])
def test_observe_tilt_appends_the_vertical_in_the_pelvis_frame(planar):
    plain, tilted = (_env("leg_type1", "leg_type2", batch_size=2, planar=planar, observe_tilt=t) for t in (False, True))
    assert tilted.observation_spec[keys.TASK_OBS].shape[-1] == 14
    generator = torch.Generator().manual_seed(0)
    td_plain, td_tilted = plain.reset(), tilted.reset()
    for _ in range(15):
        for limb in plain.limbs:
            action = torch.rand(2, limb.action_dim, generator=generator) * 2 - 1
            td_plain[limb.name, keys.ACTION], td_tilted[limb.name, keys.ACTION] = action, action.clone()
        td_plain, td_tilted = plain.step(td_plain)["next"], tilted.step(td_tilted)["next"]
    obs = td_tilted[keys.TASK_OBS][0].double().numpy()
    torch.testing.assert_close(td_tilted[keys.TASK_OBS][..., :11], td_plain[keys.TASK_OBS])  # the same episode
    data = tilted.physics.data_for(0)
    pelvis_rot = data.xmat[tilted.model.body(PELVIS).id].reshape(3, 3)
    np.testing.assert_allclose(obs[11:], pelvis_rot.T @ [0.0, 0.0, 1.0], atol=1e-5)
    assert abs(obs[11]) > 1e-3  # the random actions tipped the pelvis: the test sees a tilt
    check_env_specs(tilted)  # after the episode: it draws from the env's generators
    plain.close()
    tilted.close()


@pytest.mark.parametrize("unit", [1.0, 0.1])
def test_reward_terms_are_eqs_11_to_13_in_the_length_unit(unit):
    env = _env("leg_type1", "leg_type1", batch_size=1, length_unit=unit)
    td = env.reset()
    start_height = env.physics.data_for(0).xpos[env.model.body(PELVIS).id][2]
    generator = torch.Generator().manual_seed(1)
    for _ in range(10):
        td = _random_step(env, td, generator)
    velocity = _pelvis_velocity(env)
    x, y, z = env.physics.data_for(0).xpos[env.model.body(PELVIS).id]
    assert abs(z - start_height) > 1e-3 and abs(y) > 1e-4  # the terms below are not at their maxima
    assert td[INFO, "forward"].item() == pytest.approx(max(velocity[3], 0.0) / unit, abs=1e-3)
    assert td[INFO, "lateral"].item() == pytest.approx(np.exp(-abs(y) / unit), abs=1e-4)
    assert td[INFO, "height"].item() == pytest.approx(np.exp(-abs(z - start_height) / unit), abs=1e-4)
    assert td[INFO, "backward"].item() == pytest.approx(min(velocity[3], 0.0) / unit, abs=1e-3)
    paper_terms = td[INFO, "forward"] + td[INFO, "lateral"] + td[INFO, "height"]
    assert td["reward"].flatten().item() == pytest.approx(paper_terms.item(), abs=1e-5)  # backward's weight: 0
    env.close()


def _forward_speeds_and_rewards(steps=20, **kwargs):
    """``steps`` random-action steps of a planar Leg Type 1/1 biped built with ``kwargs``.

    Returns:
        The pelvis's forward speed (m/s, from MuJoCo) and the reward after each step.
    """
    env = _env("leg_type1", "leg_type1", batch_size=1, planar=True, **kwargs)
    td = env.reset()
    generator = torch.Generator().manual_seed(2)
    speeds, rewards = [], []
    for _ in range(steps):
        td = _random_step(env, td, generator)
        speeds.append(_pelvis_velocity(env)[3])
        rewards.append(td["reward"].flatten().item())
    env.close()
    return np.array(speeds), np.array(rewards)


def test_forward_and_backward_at_equal_weights_pay_the_signed_forward_speed():
    speeds, rewards = _forward_speeds_and_rewards(reward_weights={"forward": 1.0, "backward": 1.0})
    np.testing.assert_allclose(rewards, speeds, atol=1e-3)
    assert speeds.min() < -1e-3 < 1e-3 < speeds.max()  # both signs were paid


def test_a_forward_cap_pays_no_forward_speed_above_it():
    cap = 0.3
    speeds, rewards = _forward_speeds_and_rewards(forward_cap=cap, reward_weights={"forward": 1.0})
    np.testing.assert_allclose(rewards, np.clip(speeds, 0.0, cap), atol=1e-3)
    assert speeds.min() < 0 < cap + 1e-2 < speeds.max()  # the floor at 0 and the cap both bit
    assert ((speeds > 1e-2) & (speeds < cap - 1e-2)).any()  # and speeds between were paid as they are


def test_speed_pays_the_forward_speed_near_its_target_as_a_gaussian():
    target, std = 0.05, 0.02
    env = _env("leg_type1", "leg_type1", batch_size=1, planar=True, target_speed=target, speed_std=std,
               reward_weights={"speed": 1.0})
    td = env.reset()
    generator = torch.Generator().manual_seed(2)
    paid = []
    for _ in range(20):
        td = _random_step(env, td, generator)
        expected = np.exp(-(((_pelvis_velocity(env)[3] - target) / std) ** 2))
        assert td[INFO, "speed"].item() == pytest.approx(expected, abs=1e-3)
        assert td["reward"].flatten().item() == pytest.approx(expected, abs=1e-3)
        paid.append(expected)
    assert min(paid) < 0.5 < max(paid)  # speeds both near and far from the target were seen
    env.close()


def test_a_speed_window_pays_the_pelvis_displacement_over_its_steps():
    window, target, std = 5, 0.05, 0.02
    env = _env("leg_type1", "leg_type1", batch_size=1, planar=True, target_speed=target, speed_std=std,
               speed_window=window, reward_weights={"speed": 1.0})
    td = env.reset()
    generator = torch.Generator().manual_seed(2)
    xs = [env.physics.qpos[0, env.task._qpos.start]]
    for step in range(1, 16):
        td = _random_step(env, td, generator)
        xs.append(env.physics.qpos[0, env.task._qpos.start])
        steps = min(step, window)  # early in the episode: the displacement since its start
        speed = (xs[-1] - xs[-1 - steps]) / (steps / env.control_rate)
        assert td[INFO, "speed"].item() == pytest.approx(np.exp(-(((speed - target) / std) ** 2)), abs=1e-6)
    env.close()


@pytest.mark.parametrize("sole_size", [(0.07, 0.035, 0.008), None], ids=["soles", "round_feet"])
def test_foot_contact_sensors_see_mujocos_foot_floor_contacts(sole_size):
    env = _env("leg_type1", "leg_type2", planar=True, sole_size=sole_size)
    td = env.reset()
    generator = torch.Generator().manual_seed(3)
    floor = env.model.geom("floor").id
    seen = set()
    for _ in range(40):
        td = _random_step(env, td, generator)
        for sim in range(4):
            data = env.physics.data_for(sim)
            for limb, address in zip(env.limbs, env.task._touch):
                foot = env.model.geom_bodyid[env.model.geom(f"{limb.name}/foot").id]
                touching = any({c.geom1, c.geom2} & {floor} and foot in env.model.geom_bodyid[[c.geom1, c.geom2]]
                               for c in data.contact[:data.ncon])
                assert (data.sensordata[address] > 0) == touching
                seen.add(touching)
    assert seen == {False, True}
    env.close()


def test_air_time_pays_each_touchdown_its_time_in_the_air_minus_the_target():
    env = _env("leg_type1", "leg_type1", batch_size=1, planar=True, air_time_target=0.1,
               reward_weights={"air_time": 1.0})
    env.reset()
    task, step_time = env.task, 1 / env.control_rate
    substeps = env.physics.substeps

    def contacts(*on_floor, substep=-1):  # one step's sensor readings: the feet on the floor at one substep
        sensordata = np.zeros((1, substeps, env.model.nsensordata))
        sensordata[0, substep, task._touch] = on_floor
        task.after_step(env.physics, sensordata)
        return task.reward_terms(env.physics, sensordata)["air_time"].item()

    # The left foot starts in the air and lands: no step. Then it lifts for 8 steps and lands.
    assert [contacts(0, 1), contacts(1, 1)] == [0.0, 0.0]
    assert [contacts(0, 1) for _ in range(8)] == [0.0] * 8
    assert contacts(1, 1) == pytest.approx(8 * step_time - 0.1)
    # Both lift, the right lands after 2 steps (charged), the left after 3; a contact at any substep counts.
    contacts(0, 0), contacts(0, 0)
    assert contacts(0, 1) == pytest.approx(2 * step_time - 0.1)
    assert contacts(1, 1, substep=0) == pytest.approx(3 * step_time - 0.1)
    env.close()


@pytest.mark.parametrize("observe_tilt", [False, True])
def test_gait_clock_is_observed_and_the_gait_term_is_the_share_of_feet_in_time_with_it(observe_tilt):
    period, swing_fraction = 0.5, 0.4
    env = _env("leg_type1", "leg_type2", planar=True, observe_tilt=observe_tilt, gait_period=period,
               gait_swing_fraction=swing_fraction, reward_weights={"gait": 1.0})
    check_env_specs(env)
    assert env.observation_spec[keys.TASK_OBS].shape[-1] == 11 + 3 * observe_tilt + 2
    td = env.reset()
    np.testing.assert_allclose(td[keys.TASK_OBS][:, -2:].numpy(), [[0.0, 1.0]] * 4, atol=1e-6)  # phase 0
    generator = torch.Generator().manual_seed(4)
    agreements = set()
    for step in range(1, 31):
        td = _random_step(env, td, generator)
        phase = (step / env.control_rate / period) % 1.0
        angle = 2 * np.pi * phase
        np.testing.assert_allclose(td[keys.TASK_OBS][:, -2:].numpy(), [[np.sin(angle), np.cos(angle)]] * 4, atol=1e-5)
        swing = {"left": phase < swing_fraction, "right": (phase + 0.5) % 1.0 < swing_fraction}
        on_floor = env.physics.sensordata[:, :, env.task._touch] > 0
        for sim in range(4):
            agree = [on_floor[sim, :, i].any() != swing[limb.name] for i, limb in enumerate(env.limbs)]
            assert td[INFO, "gait"][sim].item() == pytest.approx(np.mean(agree))
            agreements.add(np.mean(agree))
    assert agreements == {0.0, 0.5, 1.0}
    phase_zero = env.reset()[keys.TASK_OBS][:, -2:].numpy()  # a new episode starts the clock again
    np.testing.assert_allclose(phase_zero, [[0.0, 1.0]] * 4, atol=1e-6)
    env.close()


@pytest.mark.parametrize("planar", [False, True])
def test_a_tilted_pelvis_ends_the_episode_only_past_fall_tilt(planar):
    env = _env("leg_type1", "leg_type1", batch_size=3, fall_tilt=0.3, planar=planar)
    env.reset()
    qpos = env.physics.qpos.copy()
    for i, angle in enumerate((0.0, 0.25, 0.35)):  # pitch about y, the pelvis kept at its height
        if planar:
            qpos[i, env.model.joint(f"{PELVIS}_pitch").qposadr[0]] = angle
        else:
            quat = env.model.joint(PELVIS).qposadr[0] + 3
            qpos[i, quat:quat + 4] = [np.cos(angle / 2), 0.0, np.sin(angle / 2), 0.0]
    env.physics.reset(np.arange(3), qpos=qpos)
    assert env.task.terminated(env.physics).tolist() == [False, False, True]
    env.task.fall_tilt = None
    assert not env.task.terminated(env.physics).any()
    env.close()


def test_integrated_velocity_legs_start_their_servo_targets_at_the_stance():
    def servoed(name):
        config = load_robot_config(name)
        actuation = dataclasses.replace(config.actuation, type="intvelocity", kp=200.0, kv=5.0)
        return dataclasses.replace(config, actuation=actuation)

    env = UNNEnv(BipedWalk({"left": servoed("leg_type1"), "right": servoed("leg_type2")}, planar=True),
                 batch_size=3, nthread=1)
    td = env.reset()
    joints_qpos = env.model.jnt_qposadr[env.model.actuator_trnid[:, 0]]
    targets = [env.physics.data_for(i).act.copy() for i in range(3)]
    for i, target in enumerate(targets):
        np.testing.assert_allclose(target, env.physics.qpos[i, joints_qpos])  # not the model's home
    for _ in range(20):  # zero commands: the targets stay, the biped stands
        for limb in env.limbs:
            td[limb.name, keys.ACTION] = torch.zeros(3, limb.action_dim)
        td = env.step(td)["next"]
    assert not td[keys.DONE].any()
    for i, target in enumerate(targets):
        np.testing.assert_allclose(env.physics.data_for(i).act, target)
    check_env_specs(env)
    rollout = env.rollout(100, break_when_any_done=False)  # random actions
    assert all(torch.isfinite(v).all() for v in rollout.values(True, True) if v.dtype.is_floating_point)
    assert rollout["next", INFO, "diverged"].sum() == 0
    env.close()


@pytest.mark.parametrize("sole_size", [(0.07, 0.035, 0.008), None], ids=["soles", "round_feet"])
def test_stance_puts_the_lower_foot_on_the_floor(sole_size):
    env = _env("leg_type1", "leg_type2", batch_size=1, reset_noise=0.0, sole_size=sole_size)
    env.reset()
    soles = {name for name in ("left/sole", "right/sole") if mujoco.mj_name2id(
        env.model, mujoco.mjtObj.mjOBJ_GEOM, name) >= 0}
    assert soles == (set() if sole_size is None else {"left/sole", "right/sole"})
    data = env.physics.data_for(0)
    bottoms = [data.geom_xpos[env.model.geom(f"{limb}/foot").id][2] - env.model.geom_size[
        env.model.geom(f"{limb}/foot").id][0] for limb in ("left", "right")]
    assert min(bottoms) == pytest.approx(0.005, abs=1e-6)
    env.close()


def test_a_split_stance_puts_the_left_foot_ahead_of_its_hip_and_the_right_behind():
    split, reach = 0.2, load_robot_config("leg_type2").reach
    posture = _shipped_postures()
    env = _env("leg_type1", "leg_type2", batch_size=1, reset_noise=0.0, planar=True, sole_size=None,
               stance_split=split, posture=posture)
    env.reset()
    data = env.physics.data_for(0)
    for limb, ahead in (("left", split * reach), ("right", -split * reach)):
        foot = data.geom_xpos[env.model.geom(f"{limb}/foot").id]
        hip = data.site_xpos[env.model.site(f"{limb}_hip").id]
        assert foot[0] - hip[0] == pytest.approx(ahead, abs=1e-3)
    env.close()


@pytest.mark.parametrize("home", ORIENTATION_HOMES)
def test_level_soles_report_the_same_orientation_from_the_stance(home):
    """Both leg types stand on level soles; only from the stance does their encoding say so alike."""
    posture = _shipped_postures()
    env = _env("leg_type1", "leg_type2", batch_size=2, reset_noise=0.0, posture=posture, orientation_home=home)
    td = env.reset()
    pitch = {limb.name: make_limb_modules(limb).input(td.clone())[keys.effector_state(limb.name)][..., 6:]
             for limb in env.limbs}
    if home == "stance":
        assert pitch["left"].abs().max() < 1e-6 and pitch["right"].abs().max() < 1e-6
    else:  # the foot bodies' pitch in the stance, about y
        assert pitch["left"][:, 1] == pytest.approx(-0.65, abs=0.01)
        assert pitch["right"][:, 1] == pytest.approx(-0.07, abs=0.01)
    env.close()


def test_bad_robots_and_postures_are_refused():
    with pytest.raises(TaskInterfaceError, match="'kuka' is a arm, but limb 'left' takes leg"):
        BipedWalk({"left": load_robot_config("kuka"), "right": load_robot_config("leg_type1")})
    with pytest.raises(ValueError, match="posture for robot 'leg_type2' needs 4 values"):
        BipedWalk({"left": load_robot_config("leg_type1"), "right": load_robot_config("leg_type2")},
                  posture={"leg_type2": [0.0, 0.0, -1.0]})
    with pytest.raises(ValueError, match="fall_tilt must be an angle"):
        BipedWalk({"left": load_robot_config("leg_type1"), "right": load_robot_config("leg_type1")}, fall_tilt=-1)
    with pytest.raises(ValueError, match="length_unit must be a positive length"):
        BipedWalk({"left": load_robot_config("leg_type1"), "right": load_robot_config("leg_type1")}, length_unit=0)
    with pytest.raises(ValueError, match=r"orientation_home must be one of \('stance', 'straight'\), got 'level'"):
        BipedWalk({"left": load_robot_config("leg_type1"), "right": load_robot_config("leg_type1")},
                  orientation_home="level")
    with pytest.raises(ValueError, match="air_time_target must be a duration >= 0 in seconds, got -0.1"):
        BipedWalk({"left": load_robot_config("leg_type1"), "right": load_robot_config("leg_type1")},
                  air_time_target=-0.1)
    with pytest.raises(ValueError, match=r"sole_size must be 3 positive half-sizes .* or null for round feet"):
        BipedWalk({"left": load_robot_config("leg_type1"), "right": load_robot_config("leg_type1")},
                  sole_size=[0.07, 0.035])
    with pytest.raises(ValueError, match="stance_split .* must put the feet within reach with stance_depth 0.8, got 0.7"):
        BipedWalk({"left": load_robot_config("leg_type1"), "right": load_robot_config("leg_type1")},
                  stance_split=0.7)
    with pytest.raises(ValueError, match="speed_std must be a positive speed, got 0"):
        BipedWalk({"left": load_robot_config("leg_type1"), "right": load_robot_config("leg_type1")}, speed_std=0)
    with pytest.raises(ValueError, match="target_speed must be a finite speed, got nan"):
        BipedWalk({"left": load_robot_config("leg_type1"), "right": load_robot_config("leg_type1")},
                  target_speed=float("nan"))
    with pytest.raises(ValueError, match="speed_window must be a whole number of policy steps >= 1 or null, got 0"):
        BipedWalk({"left": load_robot_config("leg_type1"), "right": load_robot_config("leg_type1")}, speed_window=0)
    with pytest.raises(ValueError, match="forward_cap must be a positive finite speed or null, got 0"):
        BipedWalk({"left": load_robot_config("leg_type1"), "right": load_robot_config("leg_type1")}, forward_cap=0)
    with pytest.raises(ValueError, match="gait_period must be a positive duration in seconds or null, got 0"):
        BipedWalk({"left": load_robot_config("leg_type1"), "right": load_robot_config("leg_type1")}, gait_period=0)
    with pytest.raises(ValueError, match=r"gait_swing_fraction must be in \(0, 1\)"):
        BipedWalk({"left": load_robot_config("leg_type1"), "right": load_robot_config("leg_type1")},
                  gait_period=1.0, gait_swing_fraction=1.0)


def test_unn_drives_both_legs_with_the_shipped_modules():
    """One task module, the shipped Leg Type 1 and 2 output modules: the Fig. 5 pipeline runs."""
    env = _env("leg_type1", "leg_type2", batch_size=2)
    policy = make_mode_policy(UNNMode(), env, frames_per_batch=2)
    rollout = env.rollout(5, policy.actor, break_when_any_done=False)
    assert rollout[keys.TASK_STAGE, "sample"].shape[-1] == 2 * keys.COMMAND_DIM
    for limb in env.limbs:
        assert torch.isfinite(rollout[limb.name, keys.ACTION]).all()
    env.close()


def test_position_only_modules_lean_towards_the_task_posture_and_need_linear_commands(tmp_path):
    """mode.output_modules=analytic_position: each leg's DLS module solves position alone and pulls
    towards the task's posture for its robot; 6-D commands, whose turn it would drop, are refused."""
    postures = _shipped_postures()
    env = _env("leg_type1", "leg_type2", batch_size=2, posture=postures, sole_size=None, stance_split=0.2)
    policy = make_mode_policy(UNNMode(output_modules="analytic_position", command_space="linear"), env, 2)
    modules = [m for m in policy.actor.modules() if isinstance(m, AnalyticOutputModule)]
    assert [m.chain.nv for m in modules] == [3, 4]
    for module, robot in zip(modules, ("leg_type1", "leg_type2")):
        assert module.rows == 3 and module.posture_gain == POSTURE_GAIN
        np.testing.assert_allclose(module.posture.numpy(), postures[robot])
    rollout = env.rollout(5, policy.actor, break_when_any_done=False)
    for limb in env.limbs:
        assert torch.isfinite(rollout[limb.name, keys.ACTION]).all()
    with pytest.raises(ValueError, match="command_space: must be 'linear' with output_modules 'analytic_position'"):
        UNNMode(output_modules="analytic_position")
    twist = tmp_path / "twist_task.unnmod"
    save_module(twist, make_task_network(2, env.task.task_obs_dim), task_module_contract(env), owner_kind="task")
    with pytest.raises(ValueError, match="commands 6-D twists, and output_modules 'analytic_position'"):
        make_mode_policy(UNNTransferMode(task_module=str(twist), output_modules="analytic_position"), env, 2)
    env.close()


@pytest.mark.parametrize("source, command_space, prior", [("analytic_position", "linear", "dls_position"),
                                                          ("analytic", "twist", "dls")])
def test_analytic_modules_fine_tune_through_a_correction_that_starts_at_zero(tmp_path, source, command_space, prior):
    """A transfer fine-tuning an analytic source trains a learned correction of each leg's
    analytic module: it starts as that module (times PRIOR_SHRINK), only its parameters train,
    and stored, it loads back from a folder with the same prior and the same actions."""
    env = _env("leg_type1", "leg_type2", batch_size=3, posture=_shipped_postures(), sole_size=None, stance_split=0.2)
    task_file = tmp_path / "task.unnmod"
    save_module(task_file, make_task_network(2, env.task.task_obs_dim, command_space=command_space),
                task_module_contract(env), owner_kind="task")
    analytic = make_mode_policy(UNNTransferMode(task_module=str(task_file), output_modules=source), env, 2)
    fine = make_mode_policy(UNNTransferMode(task_module=str(task_file), output_modules=source,
                                            finetune_fraction=0.3, original_frames=10), env, 2)
    corrections = [stage.network for stage in fine.stored]
    assert [stage.filename for stage in fine.stored] == ["leg_type1_output.unnmod", "leg_type2_output.unnmod"]
    assert [net.prior_kind for net in corrections] == [prior] * 2
    assert {id(p) for p in fine.trainable} == {id(p) for net in corrections for p in net.parameters()}
    assert fine.train_frames == 2 * 2  # 0.3 of 10 frames, in whole batches of 2
    td = env.reset()
    expected = analytic.actor(td.clone())
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        got = fine.actor(td.clone())
    for limb in env.limbs:
        torch.testing.assert_close(got[limb.name, keys.ACTION], PRIOR_SHRINK * expected[limb.name, keys.ACTION])
    folder = tmp_path / "modules"
    for stage in fine.stored:
        with torch.no_grad():
            stage.network.mlp[-1].bias.add_(0.1)  # a correction that is not zero, as after training
        save_module(folder / stage.filename, stage.network, stage.contract, owner_kind=stage.owner_kind)
    reloaded = make_mode_policy(UNNTransferMode(task_module=str(task_file), output_modules=str(folder)), env, 2)
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        trained = fine.actor(td.clone())
    again = reloaded.actor(td.clone())
    for limb in env.limbs:
        torch.testing.assert_close(again[limb.name, keys.ACTION], trained[limb.name, keys.ACTION])
        assert not torch.allclose(trained[limb.name, keys.ACTION], got[limb.name, keys.ACTION])
    env.close()


def test_a_fresh_output_module_takes_no_position_only_prior():
    """dls_position needs a task's posture: only a transfer's correction of analytic_position has it."""
    with pytest.raises(ValueError, match=r"output_prior: must be one of \[None, 'dls'\], got 'dls_position'"):
        PrimitiveMode(output_prior="dls_position")


def test_init_log_std_out_of_the_networks_range_is_refused():
    with pytest.raises(ConfigError, match=r"ppo.init_log_std: must be in \[-5, 1\] or null, got 2.0"):
        load_section("ppo", {"init_log_std": 2.0}, PPOConfig)
