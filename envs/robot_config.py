"""Robot configs: the data a robot is made of, read and checked before anything is built.

A robot config (``conf/robot/<name>.yaml``) describes one limb, a virtual effector or a mobile
base as a chain of links. Each link sits at ``offset`` in its parent link's frame and carries one
or more joints at its origin (two hinges in one link make a 2-DoF joint). Offsets are given as
proportions and scaled so the straight chain from the first joint to the effector point measures
``reach`` metres; radii and base sizes are in metres. Hinge ranges are in degrees, slide ranges in
metres, velocity limits in rad/s or m/s.

Every error names the file and the field, e.g. ``conf/robot/kuka.yaml: links[2].joints[0].axis:
expected 3 numbers, got [0, 1]``.
"""
from __future__ import annotations

import dataclasses
import math
import os
from typing import Any

import yaml

from unn_rl.conf import ROBOT_CONF_DIR

ROBOT_KINDS = ("arm", "leg", "virtual", "mobile_base")
JOINT_TYPES = ("hinge", "slide", "ball", "free")
# Joints that turn about any axis: they take no axis, no range, and several DoF.
JOINT_DOF = {"ball": 3, "free": 6}
EFFECTOR_TYPES = ("paddle", "gripper", "suction", "foot", "point", "none")
ACTUATION_TYPES = ("velocity", "intvelocity")


class RobotConfigError(ValueError):
    """A robot config that cannot be built; the message names the file and the field."""

    def __init__(self, source: str, field: str, problem: str):
        self.source, self.field, self.problem = source, field, problem
        super().__init__(f"{source}: {field}: {problem}")


@dataclasses.dataclass(frozen=True)
class JointConfig:
    """One joint at a link's origin."""

    name: str
    type: str
    axis: tuple[float, float, float]
    range: tuple[float, float] | None
    max_velocity: float


@dataclasses.dataclass(frozen=True)
class LinkConfig:
    """One rigid link: where its frame sits in the parent link and which joints move it."""

    name: str
    offset: tuple[float, float, float]
    radius: float
    joints: tuple[JointConfig, ...]


@dataclasses.dataclass(frozen=True)
class EffectorConfig:
    """The tool at the end of the chain and the point whose state the input module reports."""

    type: str
    offset: tuple[float, float, float]
    size: tuple[float, ...]


@dataclasses.dataclass(frozen=True)
class ActuationConfig:
    """How joint commands reach the simulation: servos on joint velocity, with a force limit.

    ``velocity``: a velocity servo, force ``kv * (command - joint velocity)``. ``intvelocity``:
    MuJoCo's integrated-velocity servo, a position servo whose target moves at the commanded
    velocity within the joint's range, force ``kp * (target - joint position) - kv * joint
    velocity``; a zero command holds the joint where it is under load instead of letting it
    yield at ``load / kv`` (the authors' legs were position-target drives with a rate limit).

    ``angular_kv`` is the gain of the servos on a free or ball joint's rotational DoFs (``kv``
    unless given): a virtual effector's body is light in translation but its rotational inertia
    is tiny, so a translational gain stiff enough to carry a load would make its rotation
    unstable at the control step.
    """

    type: str
    kv: float
    force_limit: float
    gravity_compensation: bool
    angular_kv: float
    kp: float | None = None


@dataclasses.dataclass(frozen=True)
class MountConfig:
    """A place on the robot where another robot can be attached (e.g. an arm on a base)."""

    name: str
    pos: tuple[float, float, float]


@dataclasses.dataclass(frozen=True)
class RobotConfig:
    """A whole robot, checked and with offsets already scaled to metres."""

    name: str
    kind: str
    description: str
    reach: float | None
    base_height: float
    base_radius: float
    links: tuple[LinkConfig, ...]
    effector: EffectorConfig
    actuation: ActuationConfig
    mounts: tuple[MountConfig, ...]
    source: str

    @property
    def joints(self) -> tuple[JointConfig, ...]:
        """All joints in chain order."""
        return tuple(j for link in self.links for j in link.joints)

    @property
    def dof(self) -> int:
        """Degrees of freedom (a ball joint counts 3, a free joint 6)."""
        return sum(JOINT_DOF.get(j.type, 1) for j in self.joints)

    def with_tool(self, tool: str, size: tuple[float, ...]) -> RobotConfig:
        """The same robot holding another tool (a task's paddle, gripper or suction pad) at its effector point."""
        return dataclasses.replace(self, effector=EffectorConfig(tool, self.effector.offset, tuple(size)))


class _Reader:
    """Reads typed fields out of nested dicts, raising errors that name the file and field."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, field: str, problem: str) -> RobotConfigError:
        return RobotConfigError(self.source, field, problem)

    def mapping(self, value: Any, field: str) -> dict:
        if not isinstance(value, dict):
            raise self.fail(field, f"expected a mapping, got {value!r}")
        return value

    def get(self, data: dict, key: str, field: str, default: Any = dataclasses.MISSING) -> Any:
        if key in data and data[key] is not None:
            return data[key]
        if default is dataclasses.MISSING:
            raise self.fail(f"{field}{key}", "missing required field")
        return default

    def number(self, value: Any, field: str, positive: bool = False) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise self.fail(field, f"expected a finite number, got {value!r}")
        if positive and value <= 0:
            raise self.fail(field, f"expected a positive number, got {value!r}")
        return float(value)

    def vector(self, value: Any, field: str, size: int) -> tuple[float, ...]:
        if not isinstance(value, (list, tuple)) or len(value) != size:
            raise self.fail(field, f"expected {size} numbers, got {value!r}")
        return tuple(self.number(v, f"{field}[{i}]") for i, v in enumerate(value))

    def choice(self, value: Any, field: str, allowed: tuple[str, ...]) -> str:
        if value not in allowed:
            raise self.fail(field, f"unknown value {value!r}; expected one of {', '.join(allowed)}")
        return value

    def check_keys(self, data: dict, field: str, allowed: set[str]) -> None:
        unknown = sorted(set(data) - allowed)
        if unknown:
            raise self.fail(
                f"{field}{unknown[0]}", f"unknown field; expected one of {', '.join(sorted(allowed))}"
            )


def _parse_joint(r: _Reader, data: Any, field: str, default_max_velocity: float) -> JointConfig:
    data = r.mapping(data, field)
    r.check_keys(data, f"{field}.", {"name", "type", "axis", "range", "max_velocity"})
    name = str(r.get(data, "name", f"{field}."))
    jtype = r.choice(r.get(data, "type", f"{field}.", "hinge"), f"{field}.type", JOINT_TYPES)
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    if jtype not in JOINT_DOF:
        axis = r.vector(r.get(data, "axis", f"{field}."), f"{field}.axis", 3)
        norm = math.sqrt(sum(a * a for a in axis))
        if norm < 1e-9:
            raise r.fail(f"{field}.axis", f"axis must be non-zero, got {list(axis)}")
        axis = tuple(a / norm for a in axis)
    jrange = None
    if "range" in data and data["range"] is not None:
        if jtype in JOINT_DOF:
            raise r.fail(f"{field}.range", f"a {jtype} joint has no range")
        lo, hi = r.vector(data["range"], f"{field}.range", 2)
        if lo >= hi:
            raise r.fail(f"{field}.range", f"lower bound must be below upper bound, got {[lo, hi]}")
        jrange = (math.radians(lo), math.radians(hi)) if jtype == "hinge" else (lo, hi)
    max_velocity = r.number(
        r.get(data, "max_velocity", f"{field}.", default_max_velocity), f"{field}.max_velocity", positive=True
    )
    return JointConfig(name=name, type=jtype, axis=axis, range=jrange, max_velocity=max_velocity)


def parse_robot_config(data: Any, source: str) -> RobotConfig:
    """Checks a robot config mapping and returns it with offsets scaled to metres.

    Args:
        data: the mapping read from the YAML file (or composed by Hydra).
        source: where it came from, used in error messages.

    Returns:
        The checked robot config.

    Raises:
        RobotConfigError: naming the source and the first field that is wrong.
    """
    r = _Reader(source)
    data = r.mapping(data, "<top>")
    r.check_keys(
        data, "", {"name", "kind", "description", "reach", "base", "links", "effector", "actuation", "mounts"}
    )
    name = str(r.get(data, "name", ""))
    kind = r.choice(r.get(data, "kind", ""), "kind", ROBOT_KINDS)
    reach = r.number(r.get(data, "reach", ""), "reach", positive=True) if kind in ("arm", "leg") else None

    base = r.mapping(r.get(data, "base", "", {}), "base")
    r.check_keys(base, "base.", {"height", "radius"})
    base_height = r.number(r.get(base, "height", "base.", 0.0), "base.height")
    base_radius = r.number(r.get(base, "radius", "base.", 0.0), "base.radius")

    actuation_data = r.mapping(r.get(data, "actuation", ""), "actuation")
    r.check_keys(actuation_data, "actuation.",
                 {"type", "kv", "kp", "angular_kv", "force_limit", "max_velocity", "gravity_compensation"})
    kv = r.number(r.get(actuation_data, "kv", "actuation."), "actuation.kv", positive=True)
    actuation_type = r.choice(r.get(actuation_data, "type", "actuation.", "velocity"), "actuation.type", ACTUATION_TYPES)
    kp = r.get(actuation_data, "kp", "actuation.", None)
    if actuation_type == "intvelocity":
        if kp is None:
            raise r.fail("actuation.kp", "actuation.type 'intvelocity' needs a position gain kp (N m/rad or N/m)")
        kp = r.number(kp, "actuation.kp", positive=True)
    elif kp is not None:
        raise r.fail("actuation.kp", f"a position gain is for actuation.type 'intvelocity', not {actuation_type!r}")
    actuation = ActuationConfig(
        type=actuation_type,
        kp=kp,
        kv=kv,
        force_limit=r.number(r.get(actuation_data, "force_limit", "actuation."), "actuation.force_limit", positive=True),
        gravity_compensation=bool(r.get(actuation_data, "gravity_compensation", "actuation.", True)),
        angular_kv=r.number(r.get(actuation_data, "angular_kv", "actuation.", kv), "actuation.angular_kv", positive=True),
    )
    default_max_velocity = r.number(
        r.get(actuation_data, "max_velocity", "actuation."), "actuation.max_velocity", positive=True
    )

    links_data = r.get(data, "links", "")
    if not isinstance(links_data, list) or not links_data:
        raise r.fail("links", f"expected a non-empty list of links, got {links_data!r}")
    raw_links = []
    for i, link in enumerate(links_data):
        field = f"links[{i}]"
        link = r.mapping(link, field)
        r.check_keys(link, f"{field}.", {"name", "offset", "radius", "joints"})
        joints_data = r.get(link, "joints", f"{field}.", [])
        if not isinstance(joints_data, list):
            raise r.fail(f"{field}.joints", f"expected a list of joints, got {joints_data!r}")
        joints = tuple(
            _parse_joint(r, j, f"{field}.joints[{k}]", default_max_velocity) for k, j in enumerate(joints_data)
        )
        if any(j.type == "free" for j in joints) and (i != 0 or len(joints) != 1):
            raise r.fail(f"{field}.joints", "a free joint must be the only joint of the first link")
        raw_links.append(
            (
                str(r.get(link, "name", f"{field}.")),
                r.vector(r.get(link, "offset", f"{field}.", [0.0, 0.0, 0.0]), f"{field}.offset", 3),
                r.number(r.get(link, "radius", f"{field}.", 0.04), f"{field}.radius", positive=True),
                joints,
            )
        )
    if not any(j for *_, joints in raw_links for j in joints):
        raise r.fail("links", "the robot has no joint")
    if actuation.type == "intvelocity":
        unranged = next((j.name for *_, js in raw_links for j in js if j.range is None), None)
        if unranged is not None:
            raise r.fail("actuation.type", f"'intvelocity' servos keep their targets inside the joint ranges, "
                                           f"and joint {unranged!r} has none; use 'velocity' for this robot")

    effector_data = r.mapping(r.get(data, "effector", ""), "effector")
    r.check_keys(effector_data, "effector.", {"type", "offset", "size"})
    effector_type = r.choice(r.get(effector_data, "type", "effector."), "effector.type", EFFECTOR_TYPES)
    effector_offset = r.vector(r.get(effector_data, "offset", "effector.", [0.0, 0.0, 0.0]), "effector.offset", 3)
    size_data = r.get(effector_data, "size", "effector.", [])
    if not isinstance(size_data, list):
        raise r.fail("effector.size", f"expected a list of numbers, got {size_data!r}")
    effector_size = tuple(r.number(v, f"effector.size[{i}]", positive=True) for i, v in enumerate(size_data))

    # Scale proportions so the straight chain from the first joint to the effector is `reach` long.
    scale = 1.0
    if reach is not None:
        chain = sum(math.dist(offset, (0, 0, 0)) for _, offset, _, _ in raw_links[1:])
        chain += math.dist(effector_offset, (0, 0, 0))
        if chain <= 0:
            raise r.fail("links", "link and effector offsets are all zero, so the reach cannot be scaled")
        scale = reach / chain
    links = tuple(
        LinkConfig(name=n, offset=tuple(scale * v for v in off), radius=rad, joints=js)
        for n, off, rad, js in raw_links
    )
    effector = EffectorConfig(
        type=effector_type, offset=tuple(scale * v for v in effector_offset), size=effector_size
    )

    mounts_data = r.get(data, "mounts", "", [])
    if not isinstance(mounts_data, list):
        raise r.fail("mounts", f"expected a list of mounts, got {mounts_data!r}")
    mounts = []
    for i, mount in enumerate(mounts_data):
        mount = r.mapping(mount, f"mounts[{i}]")
        r.check_keys(mount, f"mounts[{i}].", {"name", "pos"})
        mounts.append(
            MountConfig(
                name=str(r.get(mount, "name", f"mounts[{i}].")),
                pos=r.vector(r.get(mount, "pos", f"mounts[{i}]."), f"mounts[{i}].pos", 3),
            )
        )

    names = [link[0] for link in raw_links] + [j.name for *_, js in raw_links for j in js]
    duplicate = next((n for n in names if names.count(n) > 1), None)
    if duplicate is not None:
        raise r.fail("links", f"name {duplicate!r} is used twice; link and joint names must be unique")

    return RobotConfig(
        name=name,
        kind=kind,
        description=str(data.get("description", "")),
        reach=reach,
        base_height=base_height,
        base_radius=base_radius,
        links=links,
        effector=effector,
        actuation=actuation,
        mounts=tuple(mounts),
        source=source,
    )


def available_robots() -> list[str]:
    """Names of the robot configs shipped in ``conf/robot``."""
    return sorted(f[:-5] for f in os.listdir(ROBOT_CONF_DIR) if f.endswith(".yaml"))


def robot_config_path(name: str) -> str:
    """Path of a shipped robot config, with an error listing the known robots if it is unknown."""
    path = os.path.join(ROBOT_CONF_DIR, f"{name}.yaml")
    if not os.path.isfile(path):
        raise RobotConfigError(
            f"conf/robot/{name}.yaml", "robot", f"unknown robot {name!r}; known robots: {', '.join(available_robots())}"
        )
    return path


def load_robot_config(name_or_path: str) -> RobotConfig:
    """Reads and checks a robot config.

    Args:
        name_or_path: a shipped robot's name (``"kuka"``) or a path to a YAML file.

    Returns:
        The checked robot config.
    """
    path = name_or_path if name_or_path.endswith((".yaml", ".yml")) else robot_config_path(name_or_path)
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except OSError as err:
        raise RobotConfigError(path, "<file>", f"cannot read: {err}") from err
    except yaml.YAMLError as err:
        raise RobotConfigError(path, "<file>", f"not valid YAML: {err}") from err
    return parse_robot_config(data, path)
