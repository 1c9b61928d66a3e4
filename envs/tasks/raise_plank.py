"""Raise Plank (paper 3.4): one arm with a gripper reaches a plank on a support and raises it.

The gripper welds to the plank when it touches it (:mod:`unn_rl.envs.grasp`, rule ``"each"``).

Task observation (10-D): plank linear and angular velocity (world frame), plank centre in the
effector frame (:mod:`unn_rl.envs.tasks.plank`), and the contact flag ``c`` (1 once the gripper
holds the plank).

Reward (Eq. 8, ``R = -(1 - c) d + c exp(-|h - h_d|)``) as two terms: ``approach`` is
``-(1 - c) d``, with ``d`` the effector-to-plank-centre distance (m), and ``raise`` is
``c exp(-|h - h_d| / height_scale)``, with ``h`` the plank centre's height. ``height_scale`` (m)
puts the exponential at this arena's size (the paper's, 1, is in Unity units). No termination: the
episode runs to its time limit (ending it when the plank falls would pay a policy to knock it off,
as the ``approach`` term is negative).

Metric (Table 5): ``raised``, 1 per step with the plank centre above ``height_threshold``.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import torch

from unn_rl.envs.physics import BatchedPhysics
from unn_rl.envs.robot_config import RobotConfig
from unn_rl.envs.tasks.plank import PlankTask

LIMB = "arm"


class RaisePlank(PlankTask):
    """Raise a plank to a height with one arm's gripper.

    Args:
        robots: ``{"arm": config}``, an arm or the HCL virtual effector.
        reward_weights: weights of ``approach`` and ``raise`` (Eq. 8: both 1).
        time_limit: episode length in policy steps.
        target_height: the desired plank height ``h_d`` (m).
        height_scale: distance (m) over which the ``raise`` term falls by 1/e.
        height_threshold: the ``raised`` metric counts steps with the plank above this height (m).
        **plank: the plank, support, robot placement and grasp joint (see :class:`PlankTask`).
    """

    name = "raise_plank"
    limb_kinds = {LIMB: ("arm", "virtual")}
    default_limbs = (LIMB,)
    task_obs_dim = 10
    reward_term_names = ("approach", "raise")
    metric_names = ("raised",)
    pad = "gripper"
    grasp_rule = "each"

    def __init__(
        self,
        robots: Mapping[str, RobotConfig],
        reward_weights: Mapping[str, float] | None = None,
        time_limit: int = 1000,
        target_height: float = 0.8,
        height_scale: float = 0.25,
        height_threshold: float = 0.65,
        plank_size: Sequence[float] = (0.04, 0.2, 0.015),
        plank_mass: float = 0.2,
        support_pos: Sequence[float] = (0.55, 0.0, 0.22),
        support_size: Sequence[float] = (0.1, 0.25, 0.22),
        start_offset: float = 0.05,
        start_yaw: float = 15.0,
        bases: Mapping[str, Sequence[float]] | None = None,
        ready: Mapping[str, Sequence[float]] | None = None,
        pad_size: Sequence[float] = (0.06, 0.06, 0.05),
        grasp_joint: str = "weld",
    ):
        super().__init__(robots, reward_weights or {"approach": 1.0, "raise": 1.0}, time_limit, plank_size, plank_mass,
                         support_pos, support_size, start_offset, start_yaw, bases or {LIMB: (0.0, 0.0, 0.0)},
                         ready or {LIMB: (0.3, 0.0, 0.7)}, pad_size, grasp_joint)
        if height_scale <= 0:
            raise ValueError(f"height_scale must be positive, got {height_scale}")
        self.target_height, self.height_scale, self.height_threshold = target_height, height_scale, height_threshold

    def task_observation(self, physics: BatchedPhysics) -> torch.Tensor:
        linear, angular = self.plank_velocity(physics)
        centre, _ = self.plank_pose(physics)
        held = torch.from_numpy(self.grasp.held.astype(np.float64))
        return torch.cat([linear, angular, self.in_effector_frame(physics, 0, centre), held], dim=1)

    def reward_terms(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        centre, _ = self.plank_pose(physics)
        effector, _ = self.effectors(physics)[0]
        held = torch.from_numpy(self.grasp.held[:, 0].astype(np.float64))
        distance = (effector - centre).norm(dim=-1)
        height_error = (centre[:, 2] - self.target_height).abs()
        return {"approach": -(1 - held) * distance, "raise": held * torch.exp(-height_error / self.height_scale)}

    def metrics(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        centre, _ = self.plank_pose(physics)
        return {"raised": (centre[:, 2] > self.height_threshold).to(torch.float64)}
