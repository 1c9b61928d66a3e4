"""A scripted controller for the plank tasks' grasp tests: reach each limb's grasp point, then lift.

Each limb first goes to a point ``clearance`` above its grasp point, then (once every limb is
there) down onto it, and once the task holds the plank, every effector moves by ``lift``. Each
limb's effector is driven by a proportional twist, through the robot's analytic (DLS) output
module for arms or directly for HCL virtual effectors, with its pad turned to face down.
"""
from __future__ import annotations

import copy

import numpy as np
import torch
from tensordict import TensorDict

from unn_rl import keys
from unn_rl.envs.unn_env import UNNEnv
from unn_rl.modules.analytic_output import AnalyticOutputModule
from unn_rl.modules.rotations import axis_angle_to_matrix, matrix_to_rotvec

# Pad facing down: half a turn from home (pointing up) about the world y axis.
_DOWN = axis_angle_to_matrix(torch.tensor([0.0, 1.0, 0.0], dtype=torch.float64), torch.tensor(np.pi, dtype=torch.float64))


class ScriptedGrasp:
    """Reaches ``grasp_points(env)`` (one world point per limb) until the task holds the plank, then
    moves every effector by ``lift`` (m).

    Args:
        env: a plank task's env.
        grasp_points: env -> list of (batch, 3) world points, one per limb in order.
        lift: the displacement (3,) applied to every effector once the plank is held.
        gain: proportional gain (1/s).
        clearance: height (m) of the approach point above each grasp point.
        tolerance: distance (m) to the approach points at which the descent starts.
        face_down: whether to turn the pads to face down (an arm of fewer than 6 DoF may not be able to).
    """

    def __init__(self, env: UNNEnv, grasp_points, lift, gain: float = 4.0, clearance: float = 0.15,
                 tolerance: float = 0.03, face_down: bool = True):
        self.env, self.grasp_points, self.gain, self.tolerance = env, grasp_points, gain, tolerance
        self.angular_gain = gain if face_down else 0.0
        self.lift = torch.as_tensor(lift, dtype=torch.float64)
        self.above = torch.tensor([0.0, 0.0, clearance], dtype=torch.float64)
        self.descending = torch.zeros(env.batch_size[0], 1, dtype=torch.bool)
        self.outputs = [None if limb.is_virtual else AnalyticOutputModule(copy.deepcopy(limb.chain).double(), limb.robot.config)
                        for limb in env.limbs]
        self.lift_from = None

    def __call__(self, td: TensorDict) -> TensorDict:
        task, physics = self.env.task, self.env.physics
        effectors = task.effectors(physics)
        held = torch.from_numpy(task.grasp.held.all(axis=1))[:, None]
        if self.lift_from is None:
            self.lift_from = [pos.clone() for pos, _ in effectors]
        targets = self.grasp_points(self.env)
        arrived = torch.stack([(pos - (target + self.above)).norm(dim=-1) < self.tolerance
                               for (pos, _), target in zip(effectors, targets)]).all(0)[:, None]
        self.descending |= arrived
        for i, (limb, output) in enumerate(zip(self.env.limbs, self.outputs)):
            pos, rot = effectors[i]
            self.lift_from[i] = torch.where(held, self.lift_from[i], pos)
            approach = torch.where(self.descending, targets[i], targets[i] + self.above)
            target = torch.where(held, self.lift_from[i] + self.lift, approach)
            linear = self.gain * (target - pos) / keys.COMMAND_LINEAR_SCALE
            angular = self.angular_gain * matrix_to_rotvec(_DOWN @ rot.transpose(-1, -2)) / keys.COMMAND_ANGULAR_SCALE
            command = torch.cat([linear, angular], dim=1).clamp(-1, 1)
            if output is None:
                action = command
            else:
                action = output(command, td[limb.name, keys.JOINT_POS].double(), td[limb.name, keys.JOINT_VEL].double())
            td[keys.action(limb.name)] = action.to(torch.float32)
        return td
