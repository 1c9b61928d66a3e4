"""Every shipped robot config builds, compiles, matches its config, and attaches into arenas."""
import copy
import math

import mujoco
import numpy as np
import pytest
import yaml

from unn_rl.envs.arena import attach_robot, make_arena_spec
from unn_rl.envs.robot_builder import EFFECTOR_SITE, build_robot_spec
from unn_rl.envs.robot_config import (
    RobotConfigError,
    available_robots,
    load_robot_config,
    parse_robot_config,
    robot_config_path,
)

ARMS = [n for n in available_robots() if load_robot_config(n).kind == "arm"]
PAPER_DOF = {"generic3": 6, "generic2": 4, "berkeley_blue": 5, "kuka": 5, "leg_type1": 3, "leg_type2": 4, "hcl": 6}


def test_every_robot_of_the_paper_is_shipped():
    assert set(PAPER_DOF) | {"mobile_base"} <= set(available_robots())


@pytest.mark.parametrize("name", available_robots())
def test_robot_compiles_and_matches_config(name):
    config = load_robot_config(name)
    model = build_robot_spec(config).compile()
    assert model.nv == config.dof == PAPER_DOF.get(name, config.dof)
    assert model.nu == config.dof  # one velocity servo per DoF
    for joint in config.joints:
        mj = model.joint(joint.name)
        assert bool(model.jnt_limited[mj.id]) == (joint.range is not None)
        if joint.range is not None:
            np.testing.assert_allclose(model.jnt_range[mj.id], joint.range)
    for act in range(model.nu):
        joint = next(j for j in config.joints if j.name == model.joint(model.actuator_trnid[act, 0]).name)
        np.testing.assert_allclose(model.actuator_ctrlrange[act], [-joint.max_velocity, joint.max_velocity])
        # The gear picks the DoF: a free joint's last 3 and a ball joint's are rotations.
        dof = int(np.flatnonzero(model.actuator_gear[act])[0])
        rotation = (joint.type == "free" and dof >= 3) or joint.type == "ball"
        kv = config.actuation.angular_kv if rotation else config.actuation.kv
        assert model.actuator_gainprm[act, 0] == pytest.approx(kv)
    assert model.site(EFFECTOR_SITE).id >= 0


@pytest.mark.parametrize("name", ARMS)
def test_arms_share_one_reach(name):
    config = load_robot_config(name)
    chain = sum(math.dist(link.offset, (0, 0, 0)) for link in config.links[1:]) + math.dist(config.effector.offset, (0, 0, 0))
    assert chain == pytest.approx(load_robot_config("kuka").reach, rel=1e-9)


@pytest.mark.parametrize("name", ARMS)
def test_velocity_servo_tracks_command(name):
    arena = make_arena_spec()
    attach_robot(arena, load_robot_config(name), "r/")
    model = arena.compile()
    data = mujoco.MjData(model)
    data.ctrl[:] = 0.3
    for _ in range(100):
        mujoco.mj_step(model, data)
    np.testing.assert_allclose(data.qvel, 0.3, rtol=0.05)


def test_integrated_velocity_servo_moves_its_target_and_holds_it():
    config = parse_robot_config({**_raw("leg_type2"), "actuation": {
        "type": "intvelocity", "kp": 200, "kv": 5, "force_limit": 150, "max_velocity": 6.0}}, "test")
    arena = make_arena_spec(floor=False)
    attach_robot(arena, config, "r/")
    model = arena.compile()
    np.testing.assert_allclose(model.actuator_actrange, model.jnt_range)  # the target stays in range
    data = mujoco.MjData(model)
    data.ctrl[:] = 0.3
    for _ in range(100):
        mujoco.mj_step(model, data)
    expected = np.minimum(0.3 * 100 * model.opt.timestep, model.jnt_range[:, 1])  # the knee's stops at 0
    np.testing.assert_allclose(data.act, expected)
    inside = expected > 0
    np.testing.assert_allclose(data.qpos[inside], expected[inside], atol=0.03)  # the joints follow
    data.ctrl[:] = 0.0
    for _ in range(200):
        mujoco.mj_step(model, data)
    np.testing.assert_allclose(data.qpos, data.act, atol=0.02)  # held against gravity, no drift
    np.testing.assert_allclose(data.qvel, 0.0, atol=0.01)


def test_two_different_robots_in_one_arena():
    arena = make_arena_spec()
    left = attach_robot(arena, load_robot_config("kuka"), "left/", pos=(0, 0.4, 0))
    right = attach_robot(arena, load_robot_config("berkeley_blue"), "right/", pos=(0, -0.4, 0), yaw=math.pi)
    model = arena.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    assert model.nu == 10
    np.testing.assert_allclose(data.body(left.name("base")).xpos, [0, 0.4, 0])
    np.testing.assert_allclose(data.body(right.name("base")).xpos, [0, -0.4, 0], atol=1e-12)
    with pytest.raises(ValueError, match="already used"):
        attach_robot(arena, load_robot_config("kuka"), "left/")


def test_arms_attach_onto_the_mobile_base():
    arena = make_arena_spec()
    attach_robot(arena, load_robot_config("mobile_base"), "base/")
    attach_robot(arena, load_robot_config("kuka"), "left/", mount="base/left_mount")
    attach_robot(arena, load_robot_config("generic3"), "right/", mount="base/right_mount")
    model = arena.compile()
    data = mujoco.MjData(model)
    data.ctrl[model.actuator("base/x_v").id] = 0.5
    for _ in range(200):
        mujoco.mj_step(model, data)
    # The arms ride on the base.
    assert data.body("left/base").xpos[0] > 0.3 and data.body("right/base").xpos[0] > 0.3


def _raw(name):
    with open(robot_config_path(name)) as f:
        return yaml.safe_load(f)


@pytest.mark.parametrize(
    "edit, field",
    [
        (lambda d: d.pop("actuation"), "actuation"),
        (lambda d: d["links"][1]["joints"][0].update(type="helical"), "links[1].joints[0].type"),
        (lambda d: d["links"][2]["joints"][0].update(axis=[0, 1]), "links[2].joints[0].axis"),
        (lambda d: d["links"][2]["joints"][0].update(axis=[0, 0, 0]), "links[2].joints[0].axis"),
        (lambda d: d["links"][0]["joints"][0].pop("name"), "links[0].joints[0].name"),
        (lambda d: d["links"][0]["joints"][0].update(range=[10, -10]), "links[0].joints[0].range"),
        (lambda d: d.update(kind="octopus"), "kind"),
        (lambda d: d.update(reach=-1), "reach"),
        (lambda d: d.update(colour="red"), "colour"),
        (lambda d: d["effector"].update(type="laser"), "effector.type"),
        (lambda d: d["actuation"].update(angular_kv=0), "actuation.angular_kv"),
        (lambda d: d["actuation"].update(type="intvelocity"), "actuation.kp"),
        (lambda d: d["actuation"].update(kp=100), "actuation.kp"),
        (lambda d: d["actuation"].update(type="intvelocity", kp=-1), "actuation.kp"),
        (lambda d: (d["actuation"].update(type="intvelocity", kp=100), d["links"][1]["joints"][0].pop("range")),
         "actuation.type"),
    ],
)
def test_malformed_config_names_file_and_field(tmp_path, edit, field):
    data = copy.deepcopy(_raw("kuka"))
    edit(data)
    path = tmp_path / "broken_kuka.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(RobotConfigError) as err:
        load_robot_config(str(path))
    assert err.value.field == field
    assert str(path) in str(err.value) and field in str(err.value)


def test_unknown_robot_lists_known_ones():
    with pytest.raises(RobotConfigError, match="unknown robot 'r2d2'.*kuka"):
        load_robot_config("r2d2")


def test_config_from_a_mapping_names_its_source():
    with pytest.raises(RobotConfigError, match="hydra:robot: links"):
        parse_robot_config({**_raw("kuka"), "links": []}, "hydra:robot")
