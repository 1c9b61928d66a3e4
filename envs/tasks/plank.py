"""What the plank tasks share: a plank on a support, robots whose pads weld to it, plank queries.

A plank is a free box lying on a fixed support box; each robot (an arm, or the HCL virtual
effector) holds a pad at its effector point (a gripper box or a suction cylinder) that welds to
the plank on contact (:class:`~unn_rl.envs.grasp.WeldGrasp`). Episodes start with the plank at a
random offset and yaw on its support and every effector at its limb's ``ready`` point: an HCL
effector is placed there, an arm starts at the joint positions that put its effector there (solved
once by :func:`~unn_rl.envs.ik.solve_ik` from home). Arms stretched straight up at home sit in a
singularity from which a velocity controller may fold them onto the support; from the ready pose
every arm, and the virtual effector, starts the task from the same effector position.

Frames: world-frame quantities are world frame; "in a robot's effector frame" means rotated by the
effector's rotation from its home orientation (the effector-state encoding of
:mod:`unn_rl.modules.kinematics`), so at home it is the world frame and task modules never see a
robot's own effector axes.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import mujoco
import numpy as np
import torch

from unn_rl.envs.arena import AttachedRobot, attach_robot, make_arena_spec
from unn_rl.envs.grasp import WeldGrasp
from unn_rl.envs.ik import limb_start_pose
from unn_rl.envs.limb import EffectorPose
from unn_rl.envs.physics import BatchedPhysics
from unn_rl.envs.robot_builder import WORLD_CONAFFINITY, WORLD_CONTYPE
from unn_rl.envs.robot_config import RobotConfig
from unn_rl.envs.tasks.base import Task
from unn_rl.modules.rotations import quat_to_matrix

PLANK = "plank"


def _vector(values: Sequence[float], size: int, name: str) -> np.ndarray:
    array = np.asarray(values, dtype=np.float64)
    if array.shape != (size,):
        raise ValueError(f"{name} needs {size} values, got {list(values)}")
    return array


class PlankTask(Task):
    """Base of Raise Plank, Cooperative Move Plank and Dual-Arm Raise Plank.

    Args:
        robots: limb name to robot config (arms or the HCL virtual effector).
        reward_weights: weight of each reward term.
        time_limit: episode length in policy steps.
        plank_size: the plank's half-sizes (m): depth (x), length (y), thickness (z).
        plank_mass: kg.
        support_pos: centre of the support box (m).
        support_size: the support's half-sizes (m).
        start_offset: largest random shift (m) of the plank's start along x and y.
        start_yaw: largest random yaw (degrees) of the plank's start.
        bases: limb name to the base position (m) of its robot.
        ready: limb name to the effector's start position (m).
        pad_size: the pads' half-sizes (m): a box's three, or a cylinder's radius and half height; the
            pad is centred on the effector point and must enclose the end of the robot's last link
            (larger than its radius), or the link, not the pad, would touch the plank.
        grasp_joint: how a pad holds the plank, ``"weld"`` or ``"ball"`` (see :mod:`unn_rl.envs.grasp`).
    """

    #: the tool every robot holds, and how the pads grasp (see :mod:`unn_rl.envs.grasp`).
    pad: str = "suction"
    grasp_rule: str = "each"

    def __init__(
        self,
        robots: Mapping[str, RobotConfig],
        reward_weights: Mapping[str, float],
        time_limit: int,
        plank_size: Sequence[float],
        plank_mass: float,
        support_pos: Sequence[float],
        support_size: Sequence[float],
        start_offset: float,
        start_yaw: float,
        bases: Mapping[str, Sequence[float]],
        ready: Mapping[str, Sequence[float]],
        pad_size: Sequence[float],
        grasp_joint: str = "weld",
    ):
        self.pad_size = tuple(float(x) for x in pad_size)
        robots = {name: config.with_tool(self.pad, self.pad_size) for name, config in robots.items()}
        super().__init__(robots, reward_weights, time_limit)
        self.plank_size = _vector(plank_size, 3, "plank_size")
        self.support_pos = _vector(support_pos, 3, "support_pos")
        self.support_size = _vector(support_size, 3, "support_size")
        if plank_mass <= 0:
            raise ValueError(f"plank_mass must be positive, got {plank_mass}")
        self.plank_mass, self.start_offset, self.start_yaw = plank_mass, start_offset, np.radians(start_yaw)
        for name, table in (("bases", bases), ("ready", ready)):
            if set(table) != set(self.limb_kinds):
                raise ValueError(f"{name} must give a position for each limb {sorted(self.limb_kinds)}, got {sorted(table)}")
        self.bases = {limb: _vector(pos, 3, f"bases.{limb}") for limb, pos in bases.items()}
        self.ready = {limb: _vector(pos, 3, f"ready.{limb}") for limb, pos in ready.items()}
        self.grasp_joint = grasp_joint

    @property
    def plank_start(self) -> np.ndarray:
        """Where the plank's centre rests at the start, before the random shift (m)."""
        return self.support_pos + np.array([0.0, 0.0, self.support_size[2] + self.plank_size[2]])

    def build_arena(self):
        arena = make_arena_spec(name=self.name)
        self.add_fixtures(arena)
        self.add_plank(arena)
        return arena, self.attach_robots(arena)

    def add_fixtures(self, arena: mujoco.MjSpec) -> None:  # noqa: B027 (optional hook)
        """Adds a task's fixed geometry besides the support (e.g. a torso the arms stand on)."""

    def add_plank(self, arena: mujoco.MjSpec) -> None:
        """Adds the support and the plank resting on it."""
        arena.worldbody.add_geom(name="support", type=mujoco.mjtGeom.mjGEOM_BOX, size=self.support_size.tolist(),
                                 pos=self.support_pos.tolist(), rgba=[0.45, 0.35, 0.3, 1],
                                 contype=WORLD_CONTYPE, conaffinity=WORLD_CONAFFINITY)
        plank = arena.worldbody.add_body(name=PLANK, pos=self.plank_start.tolist())
        plank.add_freejoint(name=PLANK)
        plank.add_geom(name=PLANK, type=mujoco.mjtGeom.mjGEOM_BOX, size=self.plank_size.tolist(), mass=self.plank_mass,
                       rgba=[0.8, 0.6, 0.35, 1], contype=WORLD_CONTYPE, conaffinity=WORLD_CONAFFINITY,
                       friction=[1.0, 0.01, 0.001])

    def attach_robots(self, arena: mujoco.MjSpec) -> dict[str, AttachedRobot]:
        """Attaches each limb's robot at its base (an HCL effector at its home) and adds the grasp."""
        robots = {}
        for limb, config in self.robots.items():
            pos = self.ready[limb] if config.kind == "virtual" else self.bases[limb]
            robots[limb] = attach_robot(arena, config, f"{limb}/", pos=tuple(pos))
        self.grasp = WeldGrasp([robot.name(self.pad) for robot in robots.values()], PLANK, self.grasp_rule,
                               joint=self.grasp_joint)
        self.grasp.add_to(arena)
        return robots

    def bind(self, model, limbs, batch_size):
        super().bind(model, limbs, batch_size)
        joint = model.joint(PLANK)
        self._plank_qpos = slice(joint.qposadr[0], joint.qposadr[0] + 7)
        self._plank_qvel = slice(joint.dofadr[0], joint.dofadr[0] + 6)
        self._poses = [EffectorPose(limb) for limb in limbs]
        self.grasp.bind(model, batch_size)
        # An HCL effector is attached at its ready point, so it starts at home.
        self._ready_qpos = [limb_start_pose(model, limb, pose.chain, self.ready[limb.name])
                            for limb, pose in zip(limbs, self._poses)]

    def initialize_episodes(self, physics: BatchedPhysics, ids: np.ndarray, rngs: list[np.random.Generator]) -> None:
        qpos = physics.qpos[ids]
        for limb, ready in zip(self.limbs, self._ready_qpos):
            qpos[:, limb.qpos_indices] = ready
        for row, rng in enumerate(rngs):
            shift = rng.uniform(-self.start_offset, self.start_offset, 2)
            yaw = rng.uniform(-self.start_yaw, self.start_yaw)
            qpos[row, self._plank_qpos] = [*(self.plank_start + [*shift, 0.0]), np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
        physics.reset(ids, qpos=qpos)
        self.grasp.reset(ids)

    def after_step(self, physics: BatchedPhysics, sensordata: np.ndarray) -> None:
        self.grasp.update(physics, sensordata)

    def plank_pose(self, physics: BatchedPhysics) -> tuple[torch.Tensor, torch.Tensor]:
        """The plank's centre (batch, 3) and quaternion (batch, 4, w first), world frame."""
        qpos = torch.from_numpy(physics.qpos[:, self._plank_qpos])
        return qpos[:, :3], qpos[:, 3:]

    def plank_velocity(self, physics: BatchedPhysics) -> tuple[torch.Tensor, torch.Tensor]:
        """The plank's linear and angular velocity (batch, 3 each), world frame."""
        qvel = torch.from_numpy(physics.qvel[:, self._plank_qvel])
        # A free joint's angular velocity is in the body's own frame.
        return qvel[:, :3], (self.plank_rotation(physics) @ qvel[:, 3:, None])[..., 0]

    def plank_rotation(self, physics: BatchedPhysics) -> torch.Tensor:
        """The plank's rotation matrix (batch, 3, 3), world frame; computed once per physics state."""
        return physics.per_state((self, "plank_rotation"), lambda: quat_to_matrix(self.plank_pose(physics)[1]))

    def plank_point(self, physics: BatchedPhysics, local: torch.Tensor) -> torch.Tensor:
        """World position (batch, 3) of a point given in the plank's frame (3,)."""
        pos, _ = self.plank_pose(physics)
        return pos + (self.plank_rotation(physics) @ local.to(pos.dtype)[:, None])[..., 0]

    def effectors(self, physics: BatchedPhysics) -> list[tuple[torch.Tensor, torch.Tensor]]:
        """Each limb's effector position (batch, 3) and rotation from its home (batch, 3, 3), in limb
        order; computed once per physics state."""
        def compute():
            effectors = []
            for pose in self._poses:
                pos, rot = pose(physics)
                effectors.append((pos, rot @ pose.chain.home_rot.transpose(-1, -2)))
            return effectors
        return physics.per_state((self, "effectors"), compute)

    def in_effector_frame(self, physics: BatchedPhysics, limb: int, point: torch.Tensor) -> torch.Tensor:
        """A world point (batch, 3) seen from limb ``limb``'s effector, in its frame (see the module docstring)."""
        pos, rot = self.effectors(physics)[limb]
        return (rot.transpose(-1, -2) @ (point - pos)[..., None])[..., 0]
