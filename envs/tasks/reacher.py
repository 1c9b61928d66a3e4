"""Reacher, the primitive task that trains a robot's output module (paper 3.2), in 3-D.

One limb (``"arm"``) by default; several limbs (each its own target, placed ``spacing`` apart
along y) give the same task for multi-limb pipelines. Each episode draws a target pose that the
robot can reach (the FK of random joint positions within ``target_range`` of the limits, above
``min_target_height``) and solves the reference
configuration q_r for it with :func:`unn_rl.envs.ik.solve_ik`, biased towards the robot's
``posture`` (the paper's pole target). The arm starts at home or, with probability
``random_start``, at random joint positions.

Task observation (7-D per limb, limbs in order, world frame): the effector-to-target vector (3)
and the target orientation as a quaternion (4, w first), expressed like the effector-state
encoding: relative to the effector's home orientation, so task modules never need a robot's home
pose.

Reward terms (averaged over limbs):
    ``ik_match``: Eq. 6 made bounded, ``1 / (1 + ||q - q_r|| / ik_scale)`` in (0, 1];
    ``reach``: ``exp(-||target - effector|| / reach_scale)``, a plain distance shaping term;
    ``orient``: ``exp(-angle(target, effector) / orient_scale)``, its orientation twin.
Metrics (averaged over limbs): ``position_error`` (m) and ``orientation_error`` (degrees).
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import mujoco
import numpy as np
import torch

from unn_rl.envs.arena import attach_robot, make_arena_spec
from unn_rl.envs.ik import solve_ik
from unn_rl.envs.limb import EffectorPose
from unn_rl.envs.physics import BatchedPhysics
from unn_rl.envs.robot_config import RobotConfig
from unn_rl.envs.tasks.base import Task
from unn_rl.modules.rotations import matrix_to_quat, matrix_to_rotvec

LIMB = "arm"


class _LimbTarget:
    """One limb's chain, limits, posture and current target."""

    def __init__(self, limb, model, batch_size: int, posture: np.ndarray):
        self.limb, self.effector = limb, EffectorPose(limb)
        self.chain = self.effector.chain
        joint_ids = [model.joint(n).id for n in limb.chain.joint_names]
        self.lower = torch.tensor(model.jnt_range[joint_ids, 0])
        self.upper = torch.tensor(model.jnt_range[joint_ids, 1])
        self.posture = torch.from_numpy(posture)
        self.pos = torch.zeros(batch_size, 3, dtype=torch.float64)
        self.rot = torch.eye(3, dtype=torch.float64).repeat(batch_size, 1, 1)
        self.reference = torch.zeros(batch_size, limb.nq, dtype=torch.float64)

    def draw(self, rngs: list[np.random.Generator], fraction: float) -> np.ndarray:
        lo, hi = self.lower.numpy(), self.upper.numpy()
        mid, half = (lo + hi) / 2, fraction * (hi - lo) / 2
        return np.stack([mid + half * rng.uniform(-1, 1, len(lo)) for rng in rngs])


class Reacher(Task):
    """Reach a target pose with each limb.

    Args:
        robots: limb name to robot config (arms or legs); ``{"arm": config}`` for the primitive.
        reward_weights: weights of ``ik_match`` and ``reach``.
        time_limit: episode length in policy steps.
        posture: limb name to preferred joint positions (radians / metres), one per joint; home
            (zeros) for limbs not given.
        target_range: fraction of each joint's range the target configurations are drawn from.
        min_target_height: lowest target height (m) above the robot's base.
        random_start: probability of starting from random joint positions instead of home.
        ik_scale: joint-space distance (rad) at which ``ik_match`` is one half.
        reach_scale: distance (m) at which ``reach`` falls to 1/e.
        orient_scale: angle (rad) at which ``orient`` falls to 1/e.
        spacing: distance (m) between the bases of consecutive limbs along y.
        stagger_step: see :attr:`Task.stagger_step`. Each reset solves the targets' IK, 60 solver
            iterations whose cost hardly depends on how many simulations it solves for; with a reset
            in every step (staggered episodes one step apart) a collection step took about four
            times as long as unstaggered (``results/throughput.md``).
    """

    name = "reacher"
    default_limbs = (LIMB,)

    def __init__(
        self,
        robots: Mapping[str, RobotConfig],
        reward_weights: Mapping[str, float] | None = None,
        time_limit: int = 100,
        posture: Mapping[str, Sequence[float]] | None = None,
        target_range: float = 0.7,
        min_target_height: float = 0.15,
        random_start: float = 0.5,
        ik_scale: float = 0.5,
        reach_scale: float = 0.1,
        orient_scale: float = 0.3,
        spacing: float = 1.0,
        stagger_step: int = 10,
    ):
        self.limb_kinds = {name: ("arm", "leg") for name in robots}
        self.task_obs_dim = 7 * len(robots)
        super().__init__(robots, reward_weights or {"ik_match": 1.0}, time_limit)
        if isinstance(stagger_step, bool) or not isinstance(stagger_step, int) or stagger_step < 1:
            raise ValueError(f"stagger_step must be a whole number of policy steps >= 1, got {stagger_step!r}")
        self.stagger_step = stagger_step
        posture = dict(posture or {})
        unknown = set(posture) - set(robots)
        if unknown:
            raise ValueError(f"reacher posture given for unknown limb(s) {sorted(unknown)}; limbs: {sorted(robots)}")
        for name, config in self.robots.items():
            value = np.asarray(posture.get(name, np.zeros(config.dof)), dtype=np.float64)
            if value.shape != (config.dof,):
                raise ValueError(f"reacher posture for limb {name!r} ({config.name}) needs {config.dof} values, "
                                 f"got {value.tolist()}")
            self.postures[name] = value
        self.target_range, self.min_target_height = target_range, min_target_height
        self.random_start, self.ik_scale, self.reach_scale, self.spacing = random_start, ik_scale, reach_scale, spacing
        self.orient_scale = orient_scale

    reward_term_names = ("ik_match", "reach", "orient")

    metric_names = ("position_error", "orientation_error")

    def _base_height(self, config: RobotConfig) -> float:
        return 0.7 if config.kind == "leg" else 0.0

    def build_arena(self):
        arena = make_arena_spec(name="reacher")
        robots = {}
        for i, (name, config) in enumerate(self.robots.items()):
            y = (i - (len(self.robots) - 1) / 2) * self.spacing
            target = arena.worldbody.add_body(name=f"{name}_target", mocap=True)
            target.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.03, 0, 0], rgba=[1, 0.3, 0.2, 0.6],
                            contype=0, conaffinity=0)
            robots[name] = attach_robot(arena, config, f"{name}/", pos=(0.0, y, self._base_height(config)))
        return arena, robots

    def bind(self, model, limbs, batch_size):
        super().bind(model, limbs, batch_size)
        self.targets = [_LimbTarget(limb, model, batch_size, self.postures[limb.name]) for limb in limbs]

    def initialize_episodes(self, physics: BatchedPhysics, ids: np.ndarray, rngs: list[np.random.Generator]) -> None:
        qpos = physics.qpos[ids]
        for target in self.targets:
            floor = physics.model.body(target.limb.robot.name("base")).pos[2] + self.min_target_height
            configurations = target.draw(rngs, self.target_range)
            pos, rot = target.chain(torch.from_numpy(configurations))
            for _ in range(10):  # redraw targets too close to the floor, each from its own generator
                low = np.flatnonzero((pos[:, 2] < floor).numpy())
                if not len(low):
                    break
                configurations[low] = target.draw([rngs[i] for i in low], self.target_range)
                pos[low], rot[low] = target.chain(torch.from_numpy(configurations[low]))
            target.pos[ids], target.rot[ids] = pos, rot
            start_posture = target.posture.expand(len(ids), -1).clone()
            target.reference[ids] = solve_ik(target.chain, pos, rot, start_posture, target.posture,
                                             target.lower, target.upper)
            start = np.zeros((len(ids), target.limb.nq))
            random_start = np.array([rng.uniform() < self.random_start for rng in rngs])
            if random_start.any():
                start[random_start] = target.draw([r for r, s in zip(rngs, random_start) if s], 1.0)
            qpos[:, target.limb.qpos_indices] = start
        physics.reset(ids, qpos=qpos)

    def task_observation(self, physics: BatchedPhysics) -> torch.Tensor:
        parts = []
        for target in self.targets:
            pos, _ = target.effector(physics)
            relative = target.rot @ target.chain.home_rot.transpose(-1, -2)
            parts += [target.pos - pos, matrix_to_quat(relative)]
        return torch.cat(parts, dim=-1)

    def _errors(self, physics: BatchedPhysics):
        position, orientation = [], []
        for target in self.targets:
            pos, rot = target.effector(physics)
            position.append((target.pos - pos).norm(dim=-1))
            orientation.append(matrix_to_rotvec(target.rot @ rot.transpose(-1, -2)).norm(dim=-1))
        return torch.stack(position, -1), torch.stack(orientation, -1)

    def reward_terms(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        position, orientation = self._errors(physics)
        match = torch.stack([
            1.0 / (1.0 + (torch.from_numpy(physics.qpos[:, t.limb.qpos_indices]) - t.reference).norm(dim=-1) / self.ik_scale)
            for t in self.targets
        ], -1)
        return {"ik_match": match.mean(-1), "reach": torch.exp(-position / self.reach_scale).mean(-1),
                "orient": torch.exp(-orientation / self.orient_scale).mean(-1)}

    def metrics(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        position, orientation = self._errors(physics)
        return {"position_error": position.mean(-1), "orientation_error": torch.rad2deg(orientation).mean(-1)}
