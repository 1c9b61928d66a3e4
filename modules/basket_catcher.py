"""A hand-written Basket-Ball task module: drive the base so the ball comes down onto the palms.

It is not learned. It reads what a learned Basket-Ball task module reads (each limb's effector
state and the task observation) and writes the same commands. While the ball is in the air, the
base heads for the point where the ball will come down through the palms' height, at a speed
proportional to the distance left, and moves with the ball over its last centimetres (so the palms
meet it at little relative speed); it stops once the ball is down (caught, or gone). The hands
hold their ready points throughout: a velocity servo left at zero gives way slowly under a ball's
weight (the HCL's hands sank about 1.5 cm/s). Like any task module it is robot-agnostic, so it
runs on every hand pairing through that pairing's output modules: it shows what the task asks of
a task module and how much of a good one the robots' modules carry out
(``python -m unn_rl.basket_ball_bounds``).
"""
from __future__ import annotations

import numpy as np
import torch
from tensordict.nn import TensorDictModule

from unn_rl import keys
from unn_rl.envs.tasks.basket_ball import BASE, HANDS, ballistic_landing
from unn_rl.modules.task_module import task_in_keys


class BaseUnderBall(torch.nn.Module):
    """Commands (left, right, base) from the three effector states and the ball's position and velocity.

    Args:
        seat_offset: where a caught ball sits above the palms' midpoint (3,), m.
        ready: the left and the right palm's ready point (2, 3), chassis frame, m.
        gravity: its magnitude, m/s^2.
        gain: base speed per metre between the palms' midpoint and the landing point, 1/s.
        hold_gain: hand speed per metre between a palm and its ready point, 1/s.
        margin: the ball counts as in the air while higher than this above the seat, m.
        match_distance: the base moves with the ball once it is this close to its landing point
            (horizontally), m.
        ball_frame: the task's ``ball_frame``: ``"world"``, or ``"base"`` (the ball relative to
            the chassis).
    """

    def __init__(self, seat_offset: torch.Tensor, ready: torch.Tensor, gravity: float, gain: float = 3.0,
                 hold_gain: float = 5.0, margin: float = 0.05, match_distance: float = 0.1, ball_frame: str = "world"):
        super().__init__()
        self.register_buffer("seat_offset", seat_offset.to(torch.float32), persistent=False)
        self.register_buffer("ready", ready.to(torch.float32), persistent=False)
        self.gravity, self.gain, self.hold_gain, self.margin = gravity, gain, hold_gain, margin
        self.match_distance = match_distance
        self.relative = ball_frame == "base"

    def forward(self, left: torch.Tensor, right: torch.Tensor, base: torch.Tensor, task_obs: torch.Tensor
                ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        ball, velocity = task_obs[..., :3], task_obs[..., 3:6]
        if self.relative:  # back to the world frame, in which the base reports its own state
            ball, velocity = ball + base[..., :3], velocity + base[..., 3:6]
        # The hands report in the chassis frame and the base (which does not turn) in the world's.
        seat = base[..., :3] + (left[..., :3] + right[..., :3]) / 2 + self.seat_offset
        landing = ballistic_landing(ball, velocity, seat[..., 2], self.gravity)
        in_air = (ball[..., 2] > seat[..., 2] + self.margin)[..., None]
        commands = torch.zeros(3, *ball.shape[:-1], keys.COMMAND_DIM, dtype=ball.dtype, device=ball.device)
        for k, hand in enumerate((left, right)):
            commands[k, ..., :3] = self.hold_gain * (self.ready[k] - hand[..., :3])
        arriving = ((landing - ball)[..., :2].norm(dim=-1, keepdim=True) < self.match_distance).to(ball.dtype)
        base_velocity = self.gain * (landing - seat)[..., :2] + arriving * velocity[..., :2]
        commands[2, ..., :2] = torch.where(in_air, base_velocity, 0.0)
        return tuple((commands / keys.COMMAND_LINEAR_SCALE).clamp(-1.0, 1.0).unbind(0))


def make_basket_catcher(task, gain: float = 3.0) -> TensorDictModule:
    """The hand-written task module for a bound :class:`~unn_rl.envs.tasks.basket_ball.BasketBall` task."""
    limbs = [*HANDS, BASE]
    ready = torch.tensor(np.stack([task.ready[hand] for hand in HANDS]))
    return TensorDictModule(BaseUnderBall(task.seat_offset, ready, task.gravity, gain, ball_frame=task.ball_frame),
                            in_keys=task_in_keys(limbs),
                            out_keys=[keys.command(limb) for limb in limbs])
