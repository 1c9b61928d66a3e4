"""Basket-Ball (paper 3.7, Fig. 4g): two arms on a holonomic mobile base catch a thrown ball and hold it.

Limbs: ``left`` and ``right``, arms or HCL virtual hands (``hcl_mounted``: a free-floating
effector cannot ride on a body), on the base's ``left_mount`` and ``right_mount``, and ``base``,
the mobile base itself (``conf/robot/mobile_base.yaml``, chosen by the task's ``base`` argument,
not by ``robot``). The base is a limb like the others: its input module reports the chassis's
effector state and the task module gives it a command, of which the base realises the forward
and lateral velocity (the paper's "in addition to the usual output, the UNN also returns the
forward and lateral velocity for the mobile base"); its output module is the analytic one. The
hands' effector states are in the chassis's frame (the frame of the body they are mounted on),
so the virtual hands and every arm report the same numbers for the same hand placement.

Each hand holds a flat palm (a box), level at the start where the arm can reach its ``ready``
point (chassis frame) so: arms start at the joint positions solved for it, the virtual hands are
attached there.

Catching: the ball sticks to a palm once it touches it (a :class:`~unn_rl.envs.grasp.WeldGrasp`,
rule ``catch_rule``: ``"each"``, or ``"all"`` for both palms at the same step, the dual-arm
suction prototype's rule, ``reference/original_implementation_facts.md`` 3.3). The authors'
hands were kinematic transforms that nothing could push; with velocity-servoed arms a ball only
resting on two palms rolls off at the slightest tilt, so holding is what the catch rule gives and
catching, getting a palm to the ball in time, is what the policy learns. With ``"all"`` PPO made
no progress here in 2M frames (the HCL's episodes stayed at about 60 steps): the two hands must
meet the ball together, and exploration noise drifts them apart.

An episode throws the ball from ``throw_from`` (plus a random lateral shift) so that it passes
through a random catch point near ``catch_point`` after a random flight time; the robot has to
drive under it and keep it on its palms. Task observation (6-D): the ball's position and
velocity, in the world frame or, with ``ball_frame="base"``, relative to the chassis (the Table 5
experiment's choice: in the world frame a caught ball moves with the base, and PPO's policies,
which drive the base along the ball's velocity to meet it, drove off with the ball at full
speed). Reward: Eq. 14 as two terms, ``alive`` (1 per step, weight alpha) and
``ball_still`` (``exp(-|v_ball|)``), and a third, ``approach`` = ``exp(-(d / approach_scale)^2)``
with ``d`` the distance from the ball to where a caught ball sits (above the palms' midpoint).
The authors' code rewarded the ball's nearness to the body, unbounded (``0.1 + 1 / (0.5 d^2)``,
``reference/original_implementation_facts.md`` 3.5 and bug 3); this is a bounded version, its
weight in config (0 gives Eq. 14 alone). It only acts in the last moments of a throw and after a
catch, and tells a policy where the ball must come down. A fourth, ``intercept`` =
``exp(-(m / intercept_scale)^2)``, with ``m`` the distance from the seat to where the ball will
come down through the seat's height (:meth:`BasketBall.landing`), acts all through a throw; its
weight is 0 by default and 1 in the Table 5 experiment, in place of ``approach``. A fifth,
``hands_home`` = the mean over the hands of ``exp(-(h / home_scale)^2)``, with ``h`` a palm's
distance from its ``ready`` point, pays for hands that stay where they started: a task module
that drives the base and holds the hands there catches every throw (the hand-written catcher), and
a hand that keeps moving after a catch carries the ball with it until it strays beyond
``hand_reach`` (weight 0 by default; it did not lift the learned HCL's figures,
``results/basket_ball/README.md``).
With ``held_start`` above 0, that share of the training episodes starts with the ball at rest on
the palms (it sticks to them in the first steps), so that holding, which a policy otherwise
practises only after its rare catches, is trained from the start; test episodes are all thrown.
The episode terminates when the ball falls below ``drop_height`` (that step earns nothing), when
the base strays beyond ``base_reach`` of its start (if set), and when a hand is farther than
``hand_reach`` from its mount: no arm can be, and a virtual hand must
stay within an arm's reach (one that may roam keeps the ball "up" by flying off with it). With
``reach_limit="tendon"`` a length-limited tendon from the mount holds a virtual hand within
``hand_reach`` instead, as an arm stops at full stretch, and straying ends no episode. Joint
limits on the virtual hands would bound them too, but trap them: a hand pushed against a limit
moves the same whatever the command, so nothing brings the command back (PPO's HCL policies ended
with their hands pinned there, away from the ball). Metric ``kept``: 1 per step with the ball
above ``drop_height`` (Table 5). What PPO learns here (nothing with white exploration noise,
to catch with noise correlated in time, :mod:`unn_rl.exploration`), and a hand-written task
module that catches every throw (:mod:`unn_rl.modules.basket_catcher`), are in
``results/basket_ball/README.md``.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import mujoco
import numpy as np
import torch

from unn_rl.envs.arena import attach_robot, make_arena_spec
from unn_rl.envs.grasp import WeldGrasp
from unn_rl.envs.ik import limb_start_pose
from unn_rl.envs.limb import EffectorPose
from unn_rl.envs.physics import BatchedPhysics
from unn_rl.envs.robot_builder import EFFECTOR_SITE, WORLD_CONAFFINITY, WORLD_CONTYPE
from unn_rl.envs.robot_config import RobotConfig, load_robot_config
from unn_rl.envs.tasks.base import Task, TaskInterfaceError

HANDS = ("left", "right")
BASE = "base"
BALL = "ball"
PALM = "gripper"  # the tool geom each hand holds
BALL_FRAMES = ("world", "base")
# How a virtual hand is kept within hand_reach of its mount: the episode ends, or a tendon holds it.
REACH_LIMITS = ("end", "tendon")


def ballistic_landing(ball: torch.Tensor, velocity: torch.Tensor, height: torch.Tensor, gravity: float) -> torch.Tensor:
    """Where a ball in free flight comes down through ``height`` (..., 3).

    Args:
        ball: positions (..., 3), m.
        velocity: linear velocities (..., 3), m/s.
        height: the height of each (...), m.
        gravity: its magnitude, m/s^2 (acting along -z).

    Returns:
        The crossing point on the way down; a ball that will not reach ``height`` again (below it
        and falling, or resting at it) is its own landing point.
    """
    disc = velocity[..., 2] ** 2 + 2 * gravity * (ball[..., 2] - height)
    fall_time = (velocity[..., 2] + disc.clamp_min(0).sqrt()) / gravity
    crosses = (disc > 0) & (fall_time > 0)
    landing = ball + velocity * fall_time.clamp_min(0)[..., None]
    landing[..., 2] = height
    return torch.where(crosses[..., None], landing, ball)


def _pair(values: Sequence[float], name: str) -> tuple[float, float]:
    low, high = (float(v) for v in values)
    if not 0 < low <= high:
        raise ValueError(f"{name} needs 0 < low <= high, got {list(values)}")
    return low, high


class BasketBall(Task):
    """Catch a thrown ball with two hands on a mobile base and keep it up.

    Args:
        robots: ``{"left": config, "right": config}``, arms or mounted HCL virtual hands.
        reward_weights: weights of ``alive`` (the paper's alpha), ``ball_still``, ``approach``,
            ``intercept`` and ``hands_home``.
        time_limit: episode length in policy steps.
        base: the mobile base's robot config name; it needs mounts ``left_mount`` and ``right_mount``.
        ball_radius: m.
        ball_mass: kg.
        drop_height: the episode ends when the ball's centre falls below this height (m).
        throw_from: where the ball starts (m, world frame; the base starts at the origin).
        throw_spread: largest random lateral shift of the start (m).
        catch_point: the centre of the region the ball is thrown through (m).
        catch_spread: largest random shift of the catch point along x and y (m).
        flight_time: range of the time the ball takes to reach the catch point (s).
        ready: hand name to its palm's start position in the chassis frame (m); an arm starts
            with the palm level there when it can (see :func:`~unn_rl.envs.ik.solve_ready_pose`).
        hand_size: half-sizes of each palm box (m); thicker than the radius of an arm's last link,
            so the palm, not the link, meets the ball.
        approach_scale: length scale of the ``approach`` term (m).
        intercept_scale: length scale of the ``intercept`` term (m).
        home_scale: length scale of the ``hands_home`` term (m).
        catch_rule: ``"all"``: the ball sticks once both palms touch it; ``"each"``: once one does.
        hand_reach: the episode ends when a palm is farther than this from its mount (m).
        reach_limit: ``"end"``: so it does; ``"tendon"``: a virtual hand is held within
            ``hand_reach`` of its mount by a length-limited tendon, as an arm stops at full
            stretch, and straying ends no episode.
        base_reach: the episode ends when the base is farther than this from where it started,
            horizontally (m); None: it may roam.
        ball_frame: the task observation's frame: ``"world"``, or ``"base"``, the ball's position
            and velocity relative to the chassis (world axes: the base does not turn).
        held_start: the share of training episodes (:attr:`~unn_rl.envs.tasks.base.Task.training`)
            that start with the ball at rest on the palms, where a caught ball sits, instead of
            thrown; test episodes are all thrown.
    """

    name = "basket_ball"
    limb_kinds = {"left": ("arm", "virtual"), "right": ("arm", "virtual"), BASE: ("mobile_base",)}
    default_limbs = HANDS
    task_obs_dim = 6
    reward_term_names = ("alive", "ball_still", "approach", "intercept", "hands_home")
    metric_names = ("kept",)
    camera_body = f"{BASE}/chassis"

    def __init__(
        self,
        robots: Mapping[str, RobotConfig],
        reward_weights: Mapping[str, float] | None = None,
        time_limit: int = 500,
        base: str = "mobile_base",
        ball_radius: float = 0.12,
        ball_mass: float = 0.3,
        drop_height: float = 0.6,
        throw_from: Sequence[float] = (1.2, 0.0, 1.0),
        throw_spread: float = 0.3,
        catch_point: Sequence[float] = (0.3, 0.0, 1.1),
        catch_spread: Sequence[float] = (0.5, 0.6),
        flight_time: Sequence[float] = (0.8, 1.1),
        ready: Mapping[str, Sequence[float]] | None = None,
        hand_size: Sequence[float] = (0.07, 0.07, 0.04),
        approach_scale: float = 0.3,
        catch_rule: str = "each",
        hand_reach: float = 1.05,
        intercept_scale: float = 0.5,
        base_reach: float | None = None,
        ball_frame: str = "world",
        home_scale: float = 0.2,
        held_start: float = 0.0,
        reach_limit: str = "end",
    ):
        hands = {}
        for limb, config in robots.items():
            if config.kind == "virtual" and any(j.type == "free" for j in config.joints):
                raise TaskInterfaceError(
                    f"task {self.name!r}: robot {config.name!r} on limb {limb!r} floats free and cannot ride on the "
                    f"base; use a mounted virtual effector (robot hcl_mounted, or mode.robot=hcl_mounted)")
            hands[limb] = config.with_tool(PALM, tuple(float(x) for x in hand_size))
        weights = reward_weights or {"alive": 0.1, "ball_still": 1.0, "approach": 0.5, "intercept": 0.0}
        super().__init__({**hands, BASE: load_robot_config(base)}, weights, time_limit)
        scales = {"approach_scale": approach_scale, "intercept_scale": intercept_scale, "home_scale": home_scale}
        if ball_radius <= 0 or ball_mass <= 0 or throw_spread < 0 or min(scales.values()) <= 0:
            raise ValueError(f"need ball_radius > 0, ball_mass > 0, throw_spread >= 0 and every length scale > 0; got "
                             f"ball_radius={ball_radius}, ball_mass={ball_mass}, throw_spread={throw_spread}, "
                             + ", ".join(f"{name}={value}" for name, value in scales.items()))
        self.approach_scale, self.intercept_scale = float(approach_scale), float(intercept_scale)
        self.home_scale = float(home_scale)
        self.catch_rule, self.hand_reach = catch_rule, float(hand_reach)
        if base_reach is not None and base_reach <= 0:
            raise ValueError(f"base_reach must be > 0 or None, got {base_reach}")
        self.base_reach = None if base_reach is None else float(base_reach)
        if reach_limit not in REACH_LIMITS:
            raise ValueError(f"reach_limit must be one of {REACH_LIMITS}, got {reach_limit!r}")
        self.reach_limit = reach_limit
        if not 0 <= held_start <= 1:
            raise ValueError(f"held_start must be a share in [0, 1], got {held_start}")
        self.held_start = float(held_start)
        if ball_frame not in BALL_FRAMES:
            raise ValueError(f"ball_frame must be one of {BALL_FRAMES}, got {ball_frame!r}")
        self.ball_frame = ball_frame
        # Where a caught ball sits, above the palms' midpoint.
        self.seat_offset = torch.tensor([0.0, 0.0, float(hand_size[2]) + float(ball_radius)], dtype=torch.float64)
        self.ball_radius, self.ball_mass, self.drop_height = float(ball_radius), float(ball_mass), float(drop_height)
        self.throw_from = np.asarray(throw_from, dtype=np.float64)
        self.catch_point = np.asarray(catch_point, dtype=np.float64)
        self.catch_spread = np.asarray(catch_spread, dtype=np.float64)
        for name, value, size in (("throw_from", self.throw_from, 3), ("catch_point", self.catch_point, 3),
                                  ("catch_spread", self.catch_spread, 2)):
            if value.shape != (size,):
                raise ValueError(f"{name} needs {size} values, got {value.tolist()}")
        self.throw_spread = float(throw_spread)
        self.flight_time = _pair(flight_time, "flight_time")
        ready = dict(ready or {"left": (0.3, 0.12, 0.95), "right": (0.3, -0.12, 0.95)})
        if set(ready) != set(HANDS):
            raise ValueError(f"ready must give a position for each hand {list(HANDS)}, got {sorted(ready)}")
        self.ready = {limb: np.asarray(pos, dtype=np.float64) for limb, pos in ready.items()}

    def build_arena(self):
        arena = make_arena_spec(name=self.name)
        base = attach_robot(arena, self.robots[BASE], f"{BASE}/")
        robots = {}
        for limb in HANDS:
            config, mount = self.robots[limb], f"{BASE}/{limb}_mount"
            # A virtual hand is attached at its ready point; an arm stands on the mount.
            offset = self.ready[limb] - self._mount_position(limb) if config.kind == "virtual" else np.zeros(3)
            robots[limb] = attach_robot(arena, config, f"{limb}/", pos=tuple(offset), mount=mount)
            if config.kind == "virtual" and self.reach_limit == "tendon":
                reach = arena.add_tendon(name=f"{limb}/reach", limited=True, range=[0.0, self.hand_reach])
                reach.wrap_site(mount)
                reach.wrap_site(robots[limb].name(EFFECTOR_SITE))
        robots[BASE] = base
        ball = arena.worldbody.add_body(name=BALL, pos=self.throw_from.tolist())
        ball.add_freejoint(name=BALL)
        ball.add_geom(name=BALL, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[self.ball_radius, 0, 0], mass=self.ball_mass,
                      rgba=[0.9, 0.45, 0.1, 1], contype=WORLD_CONTYPE, conaffinity=WORLD_CONAFFINITY,
                      friction=[1.0, 0.01, 0.001])
        self.grasp = WeldGrasp([robots[limb].name(PALM) for limb in HANDS], BALL, rule=self.catch_rule)
        self.grasp.add_to(arena)
        return arena, robots

    def _mount_position(self, limb: str) -> np.ndarray:
        mounts = {mount.name: mount.pos for mount in self.robots[BASE].mounts}
        if f"{limb}_mount" not in mounts:
            raise TaskInterfaceError(f"task {self.name!r}: base {self.robots[BASE].name!r} has no mount "
                                     f"'{limb}_mount'; its mounts are {sorted(mounts)}")
        return np.asarray(mounts[f"{limb}_mount"], dtype=np.float64)

    def bind(self, model, limbs, batch_size):
        super().bind(model, limbs, batch_size)
        joint = model.joint(BALL)
        self._ball_qpos = slice(joint.qposadr[0], joint.qposadr[0] + 7)
        self._ball_qvel = slice(joint.dofadr[0], joint.dofadr[0] + 6)
        self._gravity = np.asarray(model.opt.gravity, dtype=np.float64)
        self.grasp.bind(model, batch_size)
        self._poses = [EffectorPose(limb) for limb in limbs]
        self._mounts = [torch.from_numpy(self._mount_position(limb)) for limb in HANDS]
        self._ready = [torch.from_numpy(self.ready[limb]) for limb in HANDS]
        # The base and the virtual hands (attached at their ready points) start at home.
        self._start_qpos = [limb_start_pose(model, limb, pose.chain, self.ready.get(limb.name), orientation_weight=1.0)
                            for limb, pose in zip(limbs, self._poses)]
        start_poses = [pose.chain(torch.from_numpy(np.asarray(start, dtype=np.float64)))
                       for pose, start in zip(self._poses, self._start_qpos)]
        self._seat_at_start = self._seat_of(*start_poses).numpy()

    def initialize_episodes(self, physics: BatchedPhysics, ids: np.ndarray, rngs: list[np.random.Generator]) -> None:
        qpos, qvel = physics.qpos[ids], np.zeros((len(ids), physics.model.nv))
        for limb, start in zip(self.limbs, self._start_qpos):
            qpos[:, limb.qpos_indices] = start
        for row, rng in enumerate(rngs):
            start = self.throw_from + [0.0, rng.uniform(-self.throw_spread, self.throw_spread), 0.0]
            catch = self.catch_point + [*rng.uniform(-self.catch_spread, self.catch_spread), 0.0]
            time = rng.uniform(*self.flight_time)
            if self.training and self.held_start and rng.random() < self.held_start:
                qpos[row, self._ball_qpos] = [*self._seat_at_start, 1.0, 0.0, 0.0, 0.0]  # at rest on the palms
                continue
            qpos[row, self._ball_qpos] = [*start, 1.0, 0.0, 0.0, 0.0]
            # The ballistic velocity that reaches the catch point after `time` seconds.
            qvel[row, self._ball_qvel.start : self._ball_qvel.start + 3] = (catch - start) / time - 0.5 * self._gravity * time
        physics.reset(ids, qpos=qpos, qvel=qvel)
        self.grasp.reset(ids)

    def after_step(self, physics: BatchedPhysics, sensordata: np.ndarray) -> None:
        self.grasp.update(physics, sensordata)

    def ball_state(self, physics: BatchedPhysics) -> tuple[torch.Tensor, torch.Tensor]:
        """The ball's position and linear velocity (batch, 3 each), world frame."""
        return (torch.from_numpy(physics.qpos[:, self._ball_qpos][:, :3]),
                torch.from_numpy(physics.qvel[:, self._ball_qvel][:, :3]))

    def seat(self, physics: BatchedPhysics) -> torch.Tensor:
        """Where a caught ball sits (batch, 3), world frame: above the palms' midpoint."""
        return self._seat_of(*(pose(physics) for pose in self._poses))

    def _seat_of(self, left: tuple[torch.Tensor, torch.Tensor], right: tuple[torch.Tensor, torch.Tensor],
                 base: tuple[torch.Tensor, torch.Tensor]) -> torch.Tensor:
        """The seat for the hands' poses (chassis frame) and the base's (world frame), each (position, rotation)."""
        (left_pos, _), (right_pos, _), (base_pos, base_rot) = left, right, base
        midpoint = base_pos + (base_rot @ ((left_pos + right_pos) / 2)[..., None])[..., 0]
        return midpoint + self.seat_offset

    @property
    def gravity(self) -> float:
        """The magnitude of the model's gravity (m/s^2), which acts along -z."""
        return -float(self._gravity[2])

    def landing(self, physics: BatchedPhysics) -> torch.Tensor:
        """Where the ball comes down through the seat's height (batch, 3), world frame (:func:`ballistic_landing`)."""
        return ballistic_landing(*self.ball_state(physics), self.seat(physics)[:, 2], self.gravity)

    def _hand_positions(self, physics: BatchedPhysics) -> list[torch.Tensor]:
        """Each hand's palm position (batch, 3), in the chassis frame, in the order of ``HANDS``."""
        return [pose(physics)[0] for pose in self._poses[: len(HANDS)]]

    def _up(self, physics: BatchedPhysics) -> np.ndarray:
        return physics.qpos[:, self._ball_qpos.start + 2] >= self.drop_height

    def task_observation(self, physics: BatchedPhysics) -> torch.Tensor:
        ball, velocity = self.ball_state(physics)
        if self.ball_frame == "base":
            base = self.limbs[-1]
            chassis = self._poses[-1](physics)[0]
            chassis_velocity = torch.zeros_like(velocity)
            chassis_velocity[:, :2] = torch.from_numpy(physics.qvel[:, base.dof_indices])
            ball, velocity = ball - chassis, velocity - chassis_velocity
        return torch.cat((ball, velocity), dim=1)

    def reward_terms(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        up = torch.from_numpy(self._up(physics)).to(torch.float64)
        ball, velocity = self.ball_state(physics)
        seat = self.seat(physics)
        distance = (ball - seat).norm(dim=-1)
        miss = (ballistic_landing(ball, velocity, seat[:, 2], self.gravity) - seat).norm(dim=-1)
        home = torch.stack([torch.exp(-(((hand - ready).norm(dim=-1) / self.home_scale) ** 2))
                            for hand, ready in zip(self._hand_positions(physics), self._ready)]).mean(dim=0)
        return {"alive": up, "ball_still": up * torch.exp(-velocity.norm(dim=-1)),
                "approach": up * torch.exp(-((distance / self.approach_scale) ** 2)),
                "intercept": up * torch.exp(-((miss / self.intercept_scale) ** 2)),
                "hands_home": up * home}

    def metrics(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        return {"kept": torch.from_numpy(self._up(physics)).to(torch.float64)}

    def terminated(self, physics: BatchedPhysics) -> np.ndarray:
        strayed = torch.zeros(physics.batch_size, dtype=torch.bool)
        if self.reach_limit == "end":
            for hand, mount in zip(self._hand_positions(physics), self._mounts):
                strayed |= (hand - mount).norm(dim=-1) > self.hand_reach
        if self.base_reach is not None:  # the base starts at the origin
            strayed |= self._poses[-1](physics)[0][:, :2].norm(dim=-1) > self.base_reach
        return ~self._up(physics) | strayed.numpy()
