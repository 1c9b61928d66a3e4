"""Cooperative Move Plank and Dual-Arm Raise Plank (paper 3.5, Fig. 4d and 4e).

Two limbs, ``left`` (+y) and ``right`` (-y), and one task module for both (Fig. 5 routing) move a
large plank from its support to a goal position. Each limb has a target point on the plank
(``target_points``, in the plank's frame).

* Cooperative Move Plank: two separate arms, each with a suction pad that holds the plank as soon
  as it touches it (grasp rule ``"each"``).
* Dual-Arm Raise Plank: two arms on one torso with suction pads that catch the plank only when
  both touch it (rule ``"all"``, the authors' prototype), the goal above the support; an HCL
  version puts two virtual effectors in the arms' place.

Task observation (18-D; the paper's R^16 x B^2): each limb's target point in that limb's effector
frame (3 + 3; the paper says "plank position", the target point tells each effector where its
grasp is), the plank centre relative to the goal (3, the goal frame is world-aligned), the plank
quaternion (4, w first) and angular velocity (3), world frame, and each pad's hold flag ``c_i``
(2). Dual-Arm Raise Plank appends each pad's contact flag (2) (20-D), as its hold flags only rise
together.

Reward (Eq. 9) as two terms, with ``n`` the number of pads holding the plank:

* ``approach`` = ``-(D_1 + D_2)`` when ``n = 0``, else 0, with ``D_i`` the distance from effector
  ``i`` to its target point (m); its weight is the paper's alpha;
* ``carry`` = ``1 / max(D_t, min_goal_distance)`` when ``n = 2``, else 0, with ``D_t`` the
  plank-centre-to-goal distance (m); its weight is beta. The paper writes ``beta / D_i`` in the
  formula but defines only ``D_t`` for this branch and says the task is to bring the plank to the
  goal, so this is ``beta / D_t``; the floor keeps it bounded at the goal.

``n = 1`` gives 0. No termination (see :mod:`unn_rl.envs.tasks.raise_plank`). Metric:
``near_goal``, 1 per step with the plank centre within ``goal_radius`` of the goal.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import mujoco
import numpy as np
import torch

from unn_rl.envs.physics import BatchedPhysics
from unn_rl.envs.robot_builder import WORLD_CONAFFINITY, WORLD_CONTYPE
from unn_rl.envs.robot_config import RobotConfig
from unn_rl.envs.tasks.plank import PlankTask

LIMBS = ("left", "right")


class CooperativeMovePlank(PlankTask):
    """Move a large plank to a goal with two separate arms.

    Args:
        robots: ``{"left": config, "right": config}``, arms or HCL virtual effectors.
        reward_weights: weights (alpha, beta) of ``approach`` and ``carry``.
        time_limit: episode length in policy steps.
        goal: the goal position of the plank centre (m).
        goal_radius: the ``near_goal`` metric counts steps with the plank centre this close (m).
        min_goal_distance: floor of ``D_t`` in the ``carry`` term (m).
        target_points: limb name to its target point in the plank's frame (m).
        **plank: the plank, support, robot placement and grasp joint (see :class:`PlankTask`).
    """

    name = "cooperative_move_plank"
    limb_kinds = {limb: ("arm", "virtual") for limb in LIMBS}
    default_limbs = LIMBS
    task_obs_dim = 18
    reward_term_names = ("approach", "carry")
    metric_names = ("near_goal",)
    pad = "suction"
    grasp_rule = "each"

    def __init__(
        self,
        robots: Mapping[str, RobotConfig],
        reward_weights: Mapping[str, float] | None = None,
        time_limit: int = 1000,
        goal: Sequence[float] = (0.4, 0.0, 0.75),
        goal_radius: float = 0.1,
        min_goal_distance: float = 0.05,
        target_points: Mapping[str, Sequence[float]] | None = None,
        plank_size: Sequence[float] = (0.05, 0.45, 0.02),
        plank_mass: float = 0.5,
        support_pos: Sequence[float] = (0.55, 0.0, 0.22),
        support_size: Sequence[float] = (0.1, 0.5, 0.22),
        start_offset: float = 0.05,
        start_yaw: float = 10.0,
        bases: Mapping[str, Sequence[float]] | None = None,
        ready: Mapping[str, Sequence[float]] | None = None,
        pad_size: Sequence[float] = (0.06, 0.05),
        grasp_joint: str = "weld",
    ):
        super().__init__(robots, reward_weights or {"approach": 1.0, "carry": 0.05}, time_limit, plank_size, plank_mass,
                         support_pos, support_size, start_offset, start_yaw,
                         bases or {"left": (0.0, 0.45, 0.0), "right": (0.0, -0.45, 0.0)},
                         ready or {"left": (0.3, 0.4, 0.7), "right": (0.3, -0.4, 0.7)}, pad_size, grasp_joint)
        self.goal = torch.tensor(goal, dtype=torch.float64)
        if self.goal.shape != (3,):
            raise ValueError(f"goal needs 3 values, got {list(goal)}")
        if goal_radius <= 0 or min_goal_distance <= 0:
            raise ValueError(f"goal_radius and min_goal_distance must be positive, got {goal_radius}, {min_goal_distance}")
        self.goal_radius, self.min_goal_distance = goal_radius, min_goal_distance
        thickness = float(self.plank_size[2])
        points = dict(target_points or {"left": (0.0, 0.35, thickness), "right": (0.0, -0.35, thickness)})
        if set(points) != set(LIMBS):
            raise ValueError(f"target_points must give a point for each limb {list(LIMBS)}, got {sorted(points)}")
        self.target_points = {limb: torch.tensor(point, dtype=torch.float64) for limb, point in points.items()}

    def _targets(self, physics: BatchedPhysics) -> list[torch.Tensor]:
        return [self.plank_point(physics, self.target_points[limb.name]) for limb in self.limbs]

    def task_observation(self, physics: BatchedPhysics) -> torch.Tensor:
        centre, quat = self.plank_pose(physics)
        _, angular = self.plank_velocity(physics)
        seen = [self.in_effector_frame(physics, i, target) for i, target in enumerate(self._targets(physics))]
        held = torch.from_numpy(self.grasp.held.astype(np.float64))
        return torch.cat([*seen, centre - self.goal, quat, angular, held], dim=1)

    def reward_terms(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        centre, _ = self.plank_pose(physics)
        reach = sum((pos - target).norm(dim=-1) for (pos, _), target in zip(self.effectors(physics), self._targets(physics)))
        holding = torch.from_numpy(self.grasp.held.sum(axis=1))
        goal_distance = (centre - self.goal).norm(dim=-1).clamp_min(self.min_goal_distance)
        return {"approach": torch.where(holding == 0, -reach, 0.0),
                "carry": torch.where(holding == len(LIMBS), 1.0 / goal_distance, 0.0)}

    def metrics(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        centre, _ = self.plank_pose(physics)
        return {"near_goal": ((centre - self.goal).norm(dim=-1) < self.goal_radius).to(torch.float64)}


class DualArmRaisePlank(CooperativeMovePlank):
    """Raise a plank to a goal with two arms on one torso whose suction pads catch it together.

    Args:
        robots: ``{"left": config, "right": config}``, arms or HCL virtual effectors.
        torso_size: half-sizes (m) of the torso box the arms stand on; its base is on the floor at
            the origin and the arms' ``bases`` are on its top.
        **kwargs: as :class:`CooperativeMovePlank`, with the dual-arm defaults below.
    """

    name = "dual_arm_raise_plank"
    task_obs_dim = 20
    grasp_rule = "all"

    def __init__(
        self,
        robots: Mapping[str, RobotConfig],
        reward_weights: Mapping[str, float] | None = None,
        time_limit: int = 2000,
        goal: Sequence[float] = (0.5, 0.0, 0.85),
        goal_radius: float = 0.1,
        min_goal_distance: float = 0.05,
        target_points: Mapping[str, Sequence[float]] | None = None,
        plank_size: Sequence[float] = (0.05, 0.3, 0.02),
        plank_mass: float = 0.4,
        support_pos: Sequence[float] = (0.55, 0.0, 0.27),
        support_size: Sequence[float] = (0.1, 0.35, 0.27),
        start_offset: float = 0.05,
        start_yaw: float = 10.0,
        bases: Mapping[str, Sequence[float]] | None = None,
        ready: Mapping[str, Sequence[float]] | None = None,
        pad_size: Sequence[float] = (0.06, 0.05),
        torso_size: Sequence[float] = (0.1, 0.35, 0.05),
        grasp_joint: str = "weld",
    ):
        thickness = plank_size[2]
        super().__init__(
            robots, reward_weights, time_limit, goal, goal_radius, min_goal_distance,
            target_points or {"left": (0.0, 0.2, thickness), "right": (0.0, -0.2, thickness)},
            plank_size, plank_mass, support_pos, support_size, start_offset, start_yaw,
            bases or {"left": (0.0, 0.25, 2 * torso_size[2]), "right": (0.0, -0.25, 2 * torso_size[2])},
            ready or {"left": (0.3, 0.25, 0.8), "right": (0.3, -0.25, 0.8)}, pad_size, grasp_joint,
        )
        self.torso_size = np.asarray(torso_size, dtype=np.float64)

    def add_fixtures(self, arena):
        if any(config.kind != "virtual" for config in self.robots.values()):
            arena.worldbody.add_geom(name="torso", type=mujoco.mjtGeom.mjGEOM_BOX, size=self.torso_size.tolist(),
                                     pos=[0.0, 0.0, self.torso_size[2]], rgba=[0.35, 0.4, 0.5, 1],
                                     contype=WORLD_CONTYPE, conaffinity=WORLD_CONAFFINITY)

    def task_observation(self, physics: BatchedPhysics) -> torch.Tensor:
        touching = torch.from_numpy(self.grasp.touching.astype(np.float64))
        return torch.cat([super().task_observation(physics), touching], dim=1)
