"""Turns a robot config into an MJCF model with MuJoCo's model-editing API (``mujoco.MjSpec``).

Each link is a body at its offset in the parent link, with its joints at the body origin and a
capsule reaching to the next link. The effector point is a site named :data:`EFFECTOR_SITE`; the
robot's joints are driven by velocity servos (one per DoF) whose limits come from the config.

Contact filtering: robot geoms use :data:`ROBOT_CONTYPE` / :data:`ROBOT_CONAFFINITY` and world
objects must use :data:`WORLD_CONTYPE` / :data:`WORLD_CONAFFINITY`, so robots touch the world
(balls, planks) but never themselves or each other. The floor has its own :data:`FLOOR_CONTYPE`;
whether robots touch it is the arena's choice (see :func:`unn_rl.envs.arena.make_arena_spec`).
"""
from __future__ import annotations

import hashlib
import math

import mujoco
import numpy as np

from unn_rl.envs.robot_config import JOINT_DOF, RobotConfig

EFFECTOR_SITE = "effector"
BASE_BODY = "base"
ROBOT_CONTYPE, ROBOT_CONAFFINITY = 2, 1
WORLD_CONTYPE, WORLD_CONAFFINITY = 1, 3
FLOOR_CONTYPE = 4

_GEOM = mujoco.mjtGeom
_JOINT_TYPES = {"hinge": mujoco.mjtJoint.mjJNT_HINGE, "slide": mujoco.mjtJoint.mjJNT_SLIDE,
                "ball": mujoco.mjtJoint.mjJNT_BALL}
# Default effector shapes (half-sizes, metres) when the config gives none.
_EFFECTOR_SIZES = {
    "paddle": (0.012, 0.11, 0.11),
    "gripper": (0.05, 0.05, 0.02),
    "suction": (0.05, 0.015),
    "foot": (0.05,),
    "point": (0.02,),
}


def _robot_rgba(name: str) -> list[float]:
    # A stable colour per robot, so pictures of different robots are told apart at a glance.
    hue = int(hashlib.md5(name.encode()).hexdigest()[:4], 16) / 0xFFFF
    rgb = np.clip(np.abs(np.mod(hue * 6 + np.array([0.0, 4.0, 2.0]), 6) - 3) - 1, 0, 1)
    return [*(0.25 + 0.6 * rgb), 1.0]


def _add_geom(body: mujoco.MjsBody, rgba: list[float], **kwargs) -> mujoco.MjsGeom:
    return body.add_geom(contype=ROBOT_CONTYPE, conaffinity=ROBOT_CONAFFINITY, rgba=rgba, **kwargs)


def _add_effector_geom(body: mujoco.MjsBody, cfg: RobotConfig, rgba: list[float]) -> None:
    kind = cfg.effector.type
    if kind == "none":
        return
    size = list(cfg.effector.size or _EFFECTOR_SIZES[kind])
    pos = list(cfg.effector.offset)
    tool_rgba = [0.85, 0.85, 0.85, 1.0]
    if kind == "paddle":
        # Paddle face normal along the link frame's x axis, face spanning y and z.
        _add_geom(body, tool_rgba, name="paddle", type=_GEOM.mjGEOM_BOX, size=size, pos=pos)
    elif kind == "gripper":
        _add_geom(body, tool_rgba, name="gripper", type=_GEOM.mjGEOM_BOX, size=size, pos=pos)
    elif kind == "suction":
        _add_geom(body, tool_rgba, name="suction", type=_GEOM.mjGEOM_CYLINDER, size=size, pos=pos)
    elif kind == "foot":
        _add_geom(body, tool_rgba, name="foot", type=_GEOM.mjGEOM_SPHERE, size=size, pos=pos, friction=[1.0, 0.01, 0.001])
    else:  # point: visual only
        body.add_geom(name="effector_marker", type=_GEOM.mjGEOM_SPHERE, size=size, pos=pos, rgba=rgba,
                      contype=0, conaffinity=0, group=1)


def _add_actuators(spec: mujoco.MjSpec, cfg: RobotConfig) -> None:
    act_cfg = cfg.actuation
    for joint in cfg.joints:
        # One servo per DoF: a ball (free) joint's gear picks one of its 3 (6) velocity components.
        ndof = JOINT_DOF.get(joint.type, 1)
        # A free joint's DoFs are 3 translations, then 3 rotations; a ball joint's 3 rotations.
        first_rotation = {"free": 3, "ball": 0}.get(joint.type, ndof)
        for k in range(ndof):
            gear = np.eye(6)[k]
            name = f"{joint.name}_v{k}" if ndof > 1 else f"{joint.name}_v"
            act = spec.add_actuator(name=name, target=joint.name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
            act.gear = gear.tolist()
            if act_cfg.type == "intvelocity":
                # The target's range is the joint's, so a command past a limit does not wind it up.
                act.set_to_intvelocity(kp=act_cfg.kp, kv=act_cfg.kv, inheritrange=True)
            else:
                act.set_to_velocity(kv=act_cfg.angular_kv if k >= first_rotation else act_cfg.kv)
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.ctrlrange = [-joint.max_velocity, joint.max_velocity]
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.forcerange = [-act_cfg.force_limit, act_cfg.force_limit]


def build_robot_spec(cfg: RobotConfig) -> mujoco.MjSpec:
    """Builds the MJCF model of one robot.

    Args:
        cfg: the checked robot config.

    Returns:
        A spec whose world holds the robot at the origin (arms and bases on a fixed ``base`` body,
        a virtual effector free in the world), ready to compile or to attach into an arena.
    """
    spec = mujoco.MjSpec()
    spec.modelname = cfg.name
    spec.compiler.degree = False
    rgba = _robot_rgba(cfg.name)
    gravcomp = 1.0 if cfg.actuation.gravity_compensation else 0.0

    if cfg.kind == "virtual":
        parent = spec.worldbody
    else:
        parent = spec.worldbody.add_body(name=BASE_BODY)
        if cfg.base_height > 0 and cfg.kind != "mobile_base":
            _add_geom(parent, [0.3, 0.3, 0.3, 1.0], name="base_geom", type=_GEOM.mjGEOM_CYLINDER,
                      size=[cfg.base_radius, cfg.base_height / 2], pos=[0, 0, cfg.base_height / 2])

    for i, link in enumerate(cfg.links):
        on_pedestal = i == 0 and cfg.kind != "mobile_base"
        pos = np.array(link.offset) + (np.array([0, 0, cfg.base_height]) if on_pedestal else 0.0)
        body = parent.add_body(name=link.name, pos=pos.tolist(), gravcomp=gravcomp)
        for joint in link.joints:
            if joint.type == "free":
                body.add_freejoint(name=joint.name)
                continue
            j = body.add_joint(name=joint.name, type=_JOINT_TYPES[joint.type], axis=list(joint.axis),
                               armature=0.01, damping=0.1)
            if joint.range is not None:
                j.limited = mujoco.mjtLimited.mjLIMITED_TRUE
                j.range = list(joint.range)
        reach_to = cfg.links[i + 1].offset if i + 1 < len(cfg.links) else cfg.effector.offset
        if cfg.kind == "mobile_base":
            # The chassis floats 2 cm above the floor: it has no vertical DoF, and floor friction
            # would otherwise fight the planar drive.
            _add_geom(body, rgba, name=f"{link.name}_geom", type=_GEOM.mjGEOM_BOX,
                      size=[link.radius, link.radius * 0.8, cfg.base_height / 2 - 0.01],
                      pos=[0, 0, cfg.base_height / 2 + 0.01])
        elif math.dist(reach_to, (0, 0, 0)) > 1e-9:
            _add_geom(body, rgba, name=f"{link.name}_geom", type=_GEOM.mjGEOM_CAPSULE,
                      fromto=[0, 0, 0, *reach_to], size=[link.radius, 0, 0])
        else:
            _add_geom(body, rgba, name=f"{link.name}_geom", type=_GEOM.mjGEOM_SPHERE, size=[link.radius, 0, 0])
        parent = body

    parent.add_site(name=EFFECTOR_SITE, pos=list(cfg.effector.offset), size=[0.01, 0, 0])
    _add_effector_geom(parent, cfg, rgba)
    for mount in cfg.mounts:
        parent.add_site(name=mount.name, pos=list(mount.pos), size=[0.02, 0, 0])
    _add_actuators(spec, cfg)
    return spec
