"""Tennis (paper 3.3): keep a ball bouncing against a wall with a paddle held by one arm.

The arm (any arm robot, or the HCL virtual paddle) stands at the origin facing +x; a wall stands at
``wall_distance``. Its effector is a paddle whose face normal is the effector frame's x axis.

What counts as a bounce: the ball touching the wall after it touched the paddle, with no wall
contact in between (so a serve straight at the wall does not count, and a ball rattling along the
wall counts once). Contacts come from MuJoCo contact sensors, read at every physics substep.

Episode start (every range a config value): the ball appears at a random point between the arm and
the wall and is served either towards the wall or towards the paddle (probability
``serve_to_wall``), with random speed, elevation and azimuth. The arm starts at home; the HCL paddle
at its home pose in front of the base. The episode terminates when the ball falls below
``min_height`` or leaves the court, and is truncated at the time limit.

Task observation (6-D, world frame): ball position and ball velocity.
Reward terms: ``bounce`` (1 per bounce, the paper's Eq. 7), ``paddle_hit`` (1 per paddle contact
onset) and ``track`` (``exp(-||paddle - ball||^2 / track_scale^2)``, a dense shaping term).
Metrics: ``bounces`` and ``paddle_hits``.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import mujoco
import numpy as np
import torch

from unn_rl.envs.arena import add_contact_sensor, attach_robot, make_arena_spec
from unn_rl.envs.limb import EffectorPose
from unn_rl.envs.physics import BatchedPhysics
from unn_rl.envs.robot_builder import WORLD_CONAFFINITY, WORLD_CONTYPE
from unn_rl.envs.robot_config import RobotConfig
from unn_rl.envs.tasks.base import Task

LIMB = "arm"
# Near-elastic contacts (negative solref: direct stiffness and damping), as the authors' bounciness 1.
_BOUNCY = [-20000.0, -2.0]


class Tennis(Task):
    """Bounce a ball off a wall with a paddle.

    Args:
        robots: ``{"arm": config}``, an arm or the HCL virtual effector.
        reward_weights: weights of ``bounce``, ``paddle_hit`` and ``track``.
        time_limit: episode length in policy steps.
        wall_distance: x of the wall's face (m).
        gravity: vertical gravity (m/s^2, negative down).
        ball_radius: ball radius (m).
        serve_box: ((x lo, x hi), (y lo, y hi), (z lo, z hi)) of the ball's start.
        serve_to_wall: probability of serving towards the wall rather than the paddle.
        serve_speed: (lo, hi) serve speed (m/s).
        serve_elevation: (lo, hi) serve elevation (degrees).
        serve_azimuth: (lo, hi) serve azimuth (degrees).
        min_height: the episode ends when the ball falls below this height (m).
        court_halfwidth: the episode ends when the ball leaves |y| < this (m).
        track_scale: distance (m) of the ``track`` term's Gaussian.
        hcl_home: home position of the HCL paddle (m).
        paddle_size: half-sizes (m) of the paddle box: thickness, width, height.
    """

    name = "tennis"
    limb_kinds = {LIMB: ("arm", "virtual")}
    default_limbs = (LIMB,)
    task_obs_dim = 6

    def __init__(
        self,
        robots: Mapping[str, RobotConfig],
        reward_weights: Mapping[str, float] | None = None,
        time_limit: int = 500,
        wall_distance: float = 1.0,
        gravity: float = -9.81,
        ball_radius: float = 0.04,
        serve_box: Sequence[Sequence[float]] = ((0.75, 0.9), (-0.1, 0.1), (1.0, 1.2)),
        serve_to_wall: float = 0.0,
        serve_speed: Sequence[float] = (2.5, 3.5),
        serve_elevation: Sequence[float] = (0.0, 20.0),
        serve_azimuth: Sequence[float] = (-5.0, 5.0),
        min_height: float = 0.3,
        court_halfwidth: float = 1.5,
        track_scale: float = 0.3,
        hcl_home: Sequence[float] = (0.35, 0.0, 0.9),
        paddle_size: Sequence[float] = (0.012, 0.15, 0.15),
    ):
        robots = {name: config.with_tool("paddle", paddle_size) for name, config in robots.items()}
        super().__init__(robots, reward_weights or {"bounce": 1.0, "paddle_hit": 0.5, "track": 0.02}, time_limit)
        self.wall_distance, self.gravity, self.ball_radius = wall_distance, gravity, ball_radius
        self.serve_box = np.asarray(serve_box, dtype=np.float64)
        self.serve_to_wall = serve_to_wall
        self.serve_speed, self.serve_elevation = np.asarray(serve_speed), np.radians(serve_elevation)
        self.serve_azimuth = np.radians(serve_azimuth)
        self.min_height, self.court_halfwidth, self.track_scale = min_height, court_halfwidth, track_scale
        self.hcl_home = np.asarray(hcl_home, dtype=np.float64)

    reward_term_names = ("bounce", "paddle_hit", "track")

    metric_names = ("bounces", "paddle_hits")

    def build_arena(self):
        arena = make_arena_spec(name="tennis")
        arena.option.gravity = [0.0, 0.0, self.gravity]
        arena.worldbody.add_geom(name="wall", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.05, self.court_halfwidth, 1.5],
                                 pos=[self.wall_distance + 0.05, 0, 1.5], rgba=[0.7, 0.75, 0.85, 1],
                                 contype=WORLD_CONTYPE, conaffinity=WORLD_CONAFFINITY, solref=_BOUNCY)
        ball = arena.worldbody.add_body(name="ball", pos=[0.6, 0, 1.0])
        ball.add_freejoint(name="ball")
        ball.add_geom(name="ball", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[self.ball_radius, 0, 0], mass=0.06,
                      rgba=[0.9, 0.8, 0.1, 1], contype=WORLD_CONTYPE, conaffinity=WORLD_CONAFFINITY, solref=_BOUNCY)
        config = self.robots[LIMB]
        pos = self.hcl_home if config.kind == "virtual" else (0.0, 0.0, 0.0)
        robot = attach_robot(arena, config, f"{LIMB}/", pos=pos)
        arena.geom(robot.name("paddle")).solref = _BOUNCY
        # A paddle hit is a contact with any geom of the body holding the paddle: the link's own
        # end cap sits at the paddle's centre, and a hit there is a paddle hit too.
        paddle_body = arena.geom(robot.name("paddle")).parent.name
        for name, objtype, other in (("ball_wall", mujoco.mjtObj.mjOBJ_GEOM, "wall"),
                                     ("ball_paddle", mujoco.mjtObj.mjOBJ_BODY, paddle_body)):
            add_contact_sensor(arena, name, mujoco.mjtObj.mjOBJ_GEOM, "ball", objtype, other)
        return arena, {LIMB: robot}

    def bind(self, model, limbs, batch_size):
        super().bind(model, limbs, batch_size)
        joint = model.joint("ball")
        self._ball_qpos = slice(joint.qposadr[0], joint.qposadr[0] + 3)
        self._ball_qvel = slice(joint.dofadr[0], joint.dofadr[0] + 3)
        self._wall_sensor = model.sensor_adr[model.sensor("ball_wall").id]
        self._paddle_sensor = model.sensor_adr[model.sensor("ball_paddle").id]
        self.paddle = EffectorPose(limbs[0])
        self.armed = np.zeros(batch_size, dtype=bool)  # the paddle touched the ball since the last wall contact
        self._in_wall_contact = np.zeros(batch_size, dtype=bool)
        self._in_paddle_contact = np.zeros(batch_size, dtype=bool)
        self._events = None

    def initialize_episodes(self, physics: BatchedPhysics, ids: np.ndarray, rngs: list[np.random.Generator]) -> None:
        qpos, qvel = physics.qpos[ids], physics.qvel[ids]
        # A serve's seven uniform numbers (start x, y, z, speed, elevation, azimuth, direction), one
        # call per simulation and the arithmetic on all of them at once: Tennis resets about a
        # dozen simulations a step. numpy's uniform(low, high) is low + (high - low) * random(),
        # so these are the numbers seven uniform() calls in that order would give.
        u = np.array([rng.random(7) for rng in rngs]).reshape(len(rngs), 7)

        def scaled(column, bounds):
            return bounds[..., 0] + (bounds[..., 1] - bounds[..., 0]) * u[:, column]

        speed, elevation, azimuth = scaled(3, self.serve_speed), scaled(4, self.serve_elevation), scaled(5, self.serve_azimuth)
        direction = np.where(u[:, 6] < self.serve_to_wall, 1.0, -1.0)
        qpos[:, self._ball_qpos] = scaled(slice(0, 3), self.serve_box)
        qvel[:, self._ball_qvel] = speed[:, None] * np.stack(
            [direction * np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)], axis=1
        )
        physics.reset(ids, qpos=qpos, qvel=qvel)
        self.armed[ids] = False
        self._in_wall_contact[ids] = False
        self._in_paddle_contact[ids] = False

    def ball(self, physics: BatchedPhysics) -> tuple[np.ndarray, np.ndarray]:
        """Ball position and velocity of every simulation."""
        return physics.qpos[:, self._ball_qpos], physics.qvel[:, self._ball_qvel]

    def task_observation(self, physics: BatchedPhysics) -> torch.Tensor:
        pos, vel = self.ball(physics)
        return torch.from_numpy(np.concatenate([pos, vel], axis=1))

    def after_step(self, physics: BatchedPhysics, sensordata: np.ndarray) -> None:
        """Counts the step's bounces and paddle hits over its substeps, updating the contact state."""
        bounces = np.zeros(self.batch_size)
        hits = np.zeros(self.batch_size)
        for sub in range(sensordata.shape[1]):
            wall = sensordata[:, sub, self._wall_sensor] > 0
            paddle = sensordata[:, sub, self._paddle_sensor] > 0
            hit = paddle & ~self._in_paddle_contact
            hits += hit
            self.armed |= hit
            wall_onset = wall & ~self._in_wall_contact
            bounces += wall_onset & self.armed
            self.armed &= ~wall_onset
            self._in_wall_contact, self._in_paddle_contact = wall, paddle
        self._events = (bounces, hits)

    def reward_terms(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        bounces, hits = self._events
        paddle, _ = self.paddle(physics)
        ball, _ = self.ball(physics)
        distance2 = ((paddle - torch.from_numpy(ball)) ** 2).sum(-1)
        return {"bounce": torch.from_numpy(bounces), "paddle_hit": torch.from_numpy(hits),
                "track": torch.exp(-distance2 / self.track_scale**2)}

    def metrics(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        bounces, hits = self._events
        return {"bounces": torch.from_numpy(bounces), "paddle_hits": torch.from_numpy(hits)}

    def terminated(self, physics: BatchedPhysics) -> np.ndarray:
        pos, _ = self.ball(physics)
        return (pos[:, 2] < self.min_height) | (np.abs(pos[:, 1]) > self.court_halfwidth) | (pos[:, 0] < -1.0)

