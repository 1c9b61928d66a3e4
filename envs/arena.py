"""Arenas: a floor, light and physics options, into which robots are attached at a base pose."""
from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from unn_rl.envs.robot_builder import FLOOR_CONTYPE, ROBOT_CONTYPE, WORLD_CONTYPE, build_robot_spec
from unn_rl.envs.robot_config import RobotConfig


@dataclasses.dataclass(frozen=True)
class AttachedRobot:
    """A robot placed in an arena; its MJCF names are ``prefix + name``."""

    prefix: str
    config: RobotConfig

    def name(self, element: str) -> str:
        """The compiled model's name of one of this robot's elements (body, joint, site...)."""
        return f"{self.prefix}{element}"


def make_arena_spec(
    timestep: float = 0.005, floor: bool = True, name: str = "arena", robots_touch_floor: bool = False
) -> mujoco.MjSpec:
    """An empty arena: implicit-fast integration (velocity servos stay stable), a floor and a light.

    Args:
        timestep: physics step in seconds.
        floor: whether to add a ground plane at z = 0.
        name: the model name.
        robots_touch_floor: whether robots collide with the floor (legs must; arms on a pedestal
            should not, or a pose folding an arm through the floor would be fought by contacts).

    Returns:
        The arena spec.
    """
    spec = mujoco.MjSpec()
    spec.modelname = name
    spec.compiler.degree = False
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    # MuJoCo silently resets a diverging simulation; keep the NaNs so the env sees, resets and counts it.
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_AUTORESET
    spec.worldbody.add_light(name="top", pos=[0, 0, 4], dir=[0, 0, -1], diffuse=[0.8, 0.8, 0.8])
    if floor:
        spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[5, 5, 0.1],
                                rgba=[0.55, 0.6, 0.65, 1], contype=FLOOR_CONTYPE,
                                conaffinity=WORLD_CONTYPE | (ROBOT_CONTYPE if robots_touch_floor else 0))
    return spec


def attach_robot(
    arena: mujoco.MjSpec,
    config: RobotConfig,
    prefix: str,
    pos=(0.0, 0.0, 0.0),
    yaw: float = 0.0,
    mount: str | None = None,
) -> AttachedRobot:
    """Attaches a robot into an arena, on the world or on another robot's mount site.

    Args:
        arena: the arena spec, modified in place.
        config: the robot to build and attach.
        prefix: prepended to every name of the robot (e.g. ``"left/"``); must be unique per arena.
        pos: base position in the parent frame (metres).
        yaw: base rotation about the parent's z axis (radians).
        mount: name of a site already in the arena (e.g. ``"base/left_mount"``) to attach onto;
            the world when None.

    Returns:
        The attached robot, which maps element names to compiled names.
    """
    if any(b.name.startswith(prefix) for b in arena.bodies if b.name):
        raise ValueError(f"prefix {prefix!r} is already used in arena {arena.modelname!r}; give each robot its own")
    if mount is None:
        parent = arena.worldbody
    else:
        site = arena.site(mount)
        if site is None:
            sites = [s.name for s in arena.sites if s.name]
            raise ValueError(f"mount site {mount!r} not found in arena {arena.modelname!r}; sites: {sites}")
        parent = site.parent
        pos = np.asarray(site.pos) + np.asarray(pos)
    quat = [np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
    frame = parent.add_frame(pos=list(pos), quat=quat)
    arena.attach(build_robot_spec(config), prefix=prefix, frame=frame)
    return AttachedRobot(prefix=prefix, config=config)


def add_contact_sensor(arena: mujoco.MjSpec, name: str, objtype: mujoco.mjtObj, objname: str,
                       reftype: mujoco.mjtObj, refname: str) -> None:
    """Adds a contact sensor between two objects (geoms or bodies) that reads above 0 while they touch.

    Args:
        arena: the arena spec.
        name: the sensor's name.
        objtype, objname: the first object.
        reftype, refname: the second object.
    """
    # intprm: report the "found" field (how many contacts matched), no reduction, one slot.
    arena.add_sensor(name=name, type=mujoco.mjtSensor.mjSENS_CONTACT, objtype=objtype, objname=objname,
                     reftype=reftype, refname=refname, intprm=[1, 0, 1])


def touched_in_step(sensordata: np.ndarray, addresses: np.ndarray) -> np.ndarray:
    """Which contact sensors found a contact in any substep of a step.

    Args:
        sensordata: one step's readings, (batch, substeps, nsensordata).
        addresses: the sensors' addresses in ``sensordata``.

    Returns:
        (batch, len(addresses)) bool.
    """
    return (sensordata[:, :, addresses] > 0).any(axis=1)
