"""Reacher, the primitive task that trains a robot's output module (paper 3.2), in 3-D.

Each episode draws a target pose that the robot can reach (the FK of random joint positions
within ``target_range`` of the limits, above ``min_target_height``) and solves the reference
configuration q_r for it with :func:`unn_rl.envs.ik.solve_ik`, biased towards the robot's
``posture`` (the paper's pole target). The arm starts at home or, with probability
``random_start``, at random joint positions.

Task observation (7-D, world frame): the effector-to-target vector (3) and the target orientation
as a quaternion (4, w first), expressed like the effector-state encoding: relative to the
effector's home orientation, so task modules never need a robot's home pose.

Reward terms:
    ``ik_match``: Eq. 6 made bounded, ``1 / (1 + ||q - q_r|| / ik_scale)`` in (0, 1];
    ``reach``: ``exp(-||target - effector|| / reach_scale)``, a plain distance shaping term.
Metrics: ``position_error`` (m) and ``orientation_error`` (degrees) of every step.
"""
from __future__ import annotations

from typing import Mapping, Sequence

import mujoco
import numpy as np
import torch

from unn_rl.envs.arena import attach_robot, make_arena_spec
from unn_rl.envs.ik import solve_ik
from unn_rl.envs.physics import BatchedPhysics
from unn_rl.envs.robot_config import RobotConfig
from unn_rl.envs.tasks.base import Task
from unn_rl.modules.rotations import matrix_to_quat, matrix_to_rotvec

LIMB = "arm"


class Reacher(Task):
    """Reach a target pose with one limb.

    Args:
        robots: ``{"arm": config}`` for an arm or a leg.
        reward_weights: weights of ``ik_match`` and ``reach``.
        time_limit: episode length in policy steps.
        posture: preferred joint positions (radians / metres) of the robot, one per joint; home
            (zeros) when None.
        target_range: fraction of each joint's range the target configurations are drawn from.
        min_target_height: lowest target height (m) above the robot's base.
        random_start: probability of starting from random joint positions instead of home.
        ik_scale: joint-space distance (rad) at which ``ik_match`` is one half.
        reach_scale: distance (m) at which ``reach`` falls to 1/e.
    """

    name = "reacher"
    limb_kinds = {LIMB: ("arm", "leg")}
    task_obs_dim = 7

    def __init__(
        self,
        robots: Mapping[str, RobotConfig],
        reward_weights: Mapping[str, float] = None,
        time_limit: int = 100,
        posture: Sequence[float] | None = None,
        target_range: float = 0.7,
        min_target_height: float = 0.15,
        random_start: float = 0.5,
        ik_scale: float = 0.5,
        reach_scale: float = 0.1,
    ):
        super().__init__(robots, reward_weights or {"ik_match": 1.0}, time_limit)
        config = self.robots[LIMB]
        self.posture = np.zeros(config.dof) if posture is None else np.asarray(posture, dtype=np.float64)
        if self.posture.shape != (config.dof,):
            raise ValueError(f"reacher posture for {config.name!r} needs {config.dof} values, got {list(self.posture)}")
        self.target_range, self.min_target_height = target_range, min_target_height
        self.random_start, self.ik_scale, self.reach_scale = random_start, ik_scale, reach_scale
        self._base_height = 0.7 if config.kind == "leg" else 0.0

    @classmethod
    def reward_terms_names(cls) -> tuple[str, ...]:
        return ("ik_match", "reach")

    @classmethod
    def metric_names(cls) -> tuple[str, ...]:
        return ("position_error", "orientation_error")

    def build_arena(self):
        arena = make_arena_spec(name="reacher")
        target = arena.worldbody.add_body(name="target", mocap=True)
        target.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.03, 0, 0], rgba=[1, 0.3, 0.2, 0.6],
                        contype=0, conaffinity=0)
        robot = attach_robot(arena, self.robots[LIMB], f"{LIMB}/", pos=(0.0, 0.0, self._base_height))
        return arena, {LIMB: robot}

    def bind(self, model, limbs, batch_size):
        super().bind(model, limbs, batch_size)
        limb = limbs[0]
        self.chain = limb.chain.double()
        joint_ids = [model.joint(n).id for n in limb.chain.joint_names]
        self.lower = torch.tensor(model.jnt_range[joint_ids, 0])
        self.upper = torch.tensor(model.jnt_range[joint_ids, 1])
        self.target_pos = torch.zeros(batch_size, 3, dtype=torch.float64)
        self.target_rot = torch.eye(3, dtype=torch.float64).repeat(batch_size, 1, 1)
        self.reference = torch.zeros(batch_size, limb.nq, dtype=torch.float64)

    def _draw_configurations(self, rngs: list[np.random.Generator], fraction: float) -> np.ndarray:
        lo, hi = self.lower.numpy(), self.upper.numpy()
        mid, half = (lo + hi) / 2, fraction * (hi - lo) / 2
        return np.stack([mid + half * rng.uniform(-1, 1, len(lo)) for rng in rngs])

    def initialize_episodes(self, physics: BatchedPhysics, ids: np.ndarray, rngs: list[np.random.Generator]) -> None:
        limb = self.limbs[0]
        targets = self._draw_configurations(rngs, self.target_range)
        pos, rot = self.chain(torch.from_numpy(targets))
        low = pos[:, 2] < self._base_height + self.min_target_height
        for _ in range(10):  # redraw targets below the floor margin, each from its own generator
            if not low.any():
                break
            redo = np.flatnonzero(low.numpy())
            targets[redo] = self._draw_configurations([rngs[i] for i in redo], self.target_range)
            pos[redo], rot[redo] = self.chain(torch.from_numpy(targets[redo]))
            low = pos[:, 2] < self._base_height + self.min_target_height
        self.target_pos[ids], self.target_rot[ids] = pos, rot
        posture = torch.from_numpy(self.posture)
        self.reference[ids] = solve_ik(self.chain, pos, rot, posture.expand(len(ids), -1).clone(), posture,
                                       self.lower, self.upper)
        start = np.zeros((len(ids), limb.nq))
        random_start = np.array([rng.uniform() < self.random_start for rng in rngs])
        if random_start.any():
            start[random_start] = self._draw_configurations([r for r, s in zip(rngs, random_start) if s], 1.0)
        qpos = physics.qpos[ids]
        qpos[:, limb.qpos_indices] = start
        physics.reset(ids, qpos=qpos)

    def _effector(self, physics: BatchedPhysics):
        limb = self.limbs[0]
        return self.chain(torch.from_numpy(physics.qpos[:, limb.qpos_indices]))

    def task_observation(self, physics: BatchedPhysics) -> torch.Tensor:
        pos, _ = self._effector(physics)
        relative = self.target_rot @ self.chain.home_rot.transpose(-1, -2)
        return torch.cat([self.target_pos - pos, matrix_to_quat(relative)], dim=-1)

    def _errors(self, physics: BatchedPhysics):
        pos, rot = self._effector(physics)
        position = (self.target_pos - pos).norm(dim=-1)
        orientation = matrix_to_rotvec(self.target_rot @ rot.transpose(-1, -2)).norm(dim=-1)
        return position, orientation

    def reward_terms(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        q = torch.from_numpy(physics.qpos[:, self.limbs[0].qpos_indices])
        position, _ = self._errors(physics)
        return {
            "ik_match": 1.0 / (1.0 + (q - self.reference).norm(dim=-1) / self.ik_scale),
            "reach": torch.exp(-position / self.reach_scale),
        }

    def metrics(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        position, orientation = self._errors(physics)
        return {"position_error": position, "orientation_error": torch.rad2deg(orientation)}
