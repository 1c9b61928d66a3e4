"""Biped Walk (paper 3.6): a pelvis on two legs walks along a platform, forward along +x.

The pelvis is a free body (or, with ``planar``, a body that only moves in the sagittal x-z plane
and pitches about y, as dm_control's walker does); each leg (any leg robot, the two may differ)
hangs from a hip site under it and is its own limb, so its effector state and command are
expressed in the pelvis frame, as on the Reacher the leg modules were trained on. One task module
sets both feet's commands (Fig. 5).

Episode start: the pelvis level at the origin, each leg in its stance: the foot ``stance_depth``
(a fraction of the leg's reach) under the hip, straight under it or ``stance_split`` ahead or
behind, solved by IK biased towards the leg's ``posture`` (the knee-back, semi-folded bias of
paper 4.2), plus uniform joint noise; the pelvis height puts the lower foot on the floor. The
episode terminates when the pelvis falls below ``fall_fraction`` of its start height, tilts more
than ``fall_tilt`` from level (if set) or leaves the platform (|y| > ``platform_halfwidth``).

Effector orientation: each foot's is reported from its stance (``orientation_home="stance"``), the
posture in which its sole lies level, not from the straight leg. A sole sits on its foot at an
angle that depends on the leg (in the stances of ``conf/task/biped_walk.yaml``, Leg Type 1's foot
body is pitched about 0.65 rad, Leg Type 2's, whose ankle folds back, about 0.07 rad), so from the
straight leg two legs standing on level soles would report different orientations to the task
module; from the stance both report zero.

Task observation (11-D, world frame, paper 3.6): pelvis position relative to the centre of mass
(3), pelvis linear velocity (3), pelvis angular velocity (3), pelvis height above the floor (1),
pelvis lateral offset from the platform's axis (1). With ``observe_tilt``, 14-D: then the world's
vertical in the pelvis frame (3), the pelvis's tilt, which the 11 values lack: without it a task
module reads the tilt from the feet's orientations, which depend on the leg.
With ``gait_period``, 2 more: the sine and cosine of a gait clock's phase, which starts at 0
with each episode and turns once every ``gait_period`` seconds.

Reward terms (Eqs. 10-13): ``forward`` = max(V_f, 0) (not in the paper: at most ``forward_cap``,
if set), ``lateral`` = exp(-|P_l|), ``height`` = exp(-|P_v - P_v0|) with P_v0 the start height,
lengths in units of ``length_unit`` metres (1: in metres; the authors' Unity biped is about ten
times ours, so 0.1 puts Eqs. 11-13 in its units).
Not in the paper: ``backward`` = min(V_f, 0), weight 0 by default. Eq. 11 pays a pelvis that rocks
back and forth in place for every forward swing; at weight 1 the two terms sum to V_f, which pays
only for net forward motion. ``air_time`` (legged_gym's feet air time): at each foot's touchdown,
its time in the air since it left the floor minus ``air_time_target`` (s), summed over the feet;
weight 0 by default. It pays steps, which standing never takes, and charges shuffles shorter than
the target. A foot touches the floor in a step when its contact sensor (the foot's body against
the floor) finds a contact in any of the step's substeps. ``gait`` (the periodic reward of
Siekmann et al., 2021, with contacts in place of foot forces and speeds): the fraction of the
feet whose contact agrees with the clock, which swings the left foot for the first
``gait_swing_fraction`` of each period and the right foot half a period later; weight 0 by
default, and always 0 without a clock. Standing on both feet earns 1 - ``gait_swing_fraction``
of it, stepping in time 1.
Metric: ``distance``, the pelvis's forward displacement over the step (m); summed over an episode
it is the distance walked.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import mujoco
import numpy as np
import torch

from unn_rl.envs.arena import add_contact_sensor, attach_robot, make_arena_spec, touched_in_step
from unn_rl.envs.ik import solve_ik
from unn_rl.envs.physics import BatchedPhysics
from unn_rl.envs.robot_builder import EFFECTOR_SITE, ROBOT_CONAFFINITY, ROBOT_CONTYPE, build_robot_spec
from unn_rl.envs.robot_config import RobotConfig
from unn_rl.envs.tasks.base import Task
from unn_rl.modules.kinematics import KinematicChain
from unn_rl.modules.rotations import axis_angle_to_matrix, matrix_to_quat, quat_to_matrix

LIMBS = ("left", "right")
ORIENTATION_HOMES = ("stance", "straight")
PELVIS = "pelvis"
_ORIGIN_SITE = "com_origin"  # a site at the origin of every massive leg body, for the centre of mass
# The planar pelvis's joints, in order: slides along world x and z, then the pitch hinge.
_PLANAR_JOINTS = {"x": (mujoco.mjtJoint.mjJNT_SLIDE, [1, 0, 0]), "z": (mujoco.mjtJoint.mjJNT_SLIDE, [0, 0, 1]),
                  "pitch": (mujoco.mjtJoint.mjJNT_HINGE, [0, 1, 0])}


def _touch_sensor(limb: str) -> str:
    return f"touch/{limb}_foot"


def _step_time(physics: BatchedPhysics) -> float:
    """Seconds of simulated time per policy step."""
    return physics.model.opt.timestep * physics.substeps


class _Stance:
    """A leg's start pose: the foot ``depth`` (fraction of the reach) under the hip, ``forward`` ahead of it.

    Solved on the leg alone (its base is the hip), position only, by IK biased towards ``posture``.

    Attributes:
        qpos: the joint positions.
        lower, upper: the joint limits.
        foot_rot: the foot's rotation in the hip frame.
        foot_radius: radius of the foot sphere (m).
        height: hip-to-floor height that puts the foot on the floor (m).
    """

    def __init__(self, config: RobotConfig, posture: np.ndarray, depth: float, forward: float = 0.0):
        model = build_robot_spec(config).compile()
        chain = KinematicChain(model, EFFECTOR_SITE, dtype=torch.float64)
        self.lower, self.upper = model.jnt_range[:, 0].copy(), model.jnt_range[:, 1].copy()
        start = torch.from_numpy(posture)[None]
        _, start_rot = chain(start)
        target = torch.tensor([[forward * config.reach, 0.0, -depth * config.reach]], dtype=torch.float64)
        qpos = solve_ik(chain, target, start_rot, start, start, torch.from_numpy(self.lower),
                        torch.from_numpy(self.upper), orientation_weight=0.0)
        foot, rot = chain(qpos)
        self.qpos, self.foot_rot = qpos[0].numpy(), rot[0].numpy()
        self.foot_radius = float(model.geom_size[model.geom("foot").id][0])
        self.height = -float(foot[0, 2]) + self.foot_radius


class BipedWalk(Task):
    """Walk forward on two legs.

    Args:
        robots: ``{"left": config, "right": config}``, leg robots.
        reward_weights: weights of ``forward``, ``lateral``, ``height``, ``backward``,
            ``air_time``, ``gait`` and ``speed`` (0 if not given).
        time_limit: episode length in policy steps.
        posture: robot name to its preferred joint positions (radians), one per joint; straight
            (zeros) for a robot not given.
        stance_depth: the foot's start depth under the hip, as a fraction of the leg's reach.
        stance_split: the feet's start offset along x, as a fraction of the leg's reach: the left
            foot this far ahead of its hip (behind if negative), the right as far the other way;
            0: both under the hips. Round feet (``sole_size`` None) touch the floor at points, so
            only a split stance stands without balancing.
        hip_width: lateral distance (m) of each hip from the pelvis centre.
        pelvis_size: half-sizes (m) of the pelvis box: length, width, height.
        pelvis_mass: kg.
        fall_fraction: the episode ends when the pelvis is below this fraction of its start height.
        fall_tilt: the episode ends when the pelvis's up axis tilts more than this (rad) from the
            vertical; None: no tilt test.
        platform_halfwidth: the episode ends when the pelvis leaves |y| < this (m).
        reset_noise: half-range (rad) of the uniform noise added to the stance joint positions.
        sole_size: half-sizes (m) of each foot's flat sole: length, width, thickness; None: no
            sole, the leg's own foot sphere meets the floor (a round foot, whose contact with the
            floor does not depend on how the foot is turned).
        length_unit: the length (m) the reward measures positions and speeds in.
        planar: hold the pelvis in the sagittal plane: it slides along x and z and pitches about
            y (no roll, yaw or sideways motion), which takes lateral balance out of the task.
        orientation_home: ``"stance"``: each foot's orientation is encoded from its stance, where
            its sole is level; ``"straight"``: from the straight leg (the robot as built, as
            before this option).
        observe_tilt: append the world's vertical in the pelvis frame (3) to the task
            observation (14-D); False: the paper's 11-D observation.
        air_time_target: seconds in the air the ``air_time`` term subtracts at each touchdown.
        gait_period: seconds per turn of the gait clock, observed (2 values) and followed by the
            ``gait`` term; None: no clock.
        gait_swing_fraction: the share of each period a foot should be in the air.
        target_speed: the forward speed (length units a second, so 1.5 is 0.15 m/s at a
            ``length_unit`` of 0.1) the ``speed`` term pays most for.
        speed_std: the speed error (length units a second) at which ``speed`` falls to exp(-1).
        speed_window: policy steps over which ``speed`` measures the forward speed, as the
            pelvis's displacement over them (over the steps so far early in an episode), so that
            rocking in place earns what standing does; None: the pelvis's velocity at the step's end.
        forward_cap: the forward speed (length units a second) above which ``forward`` pays no
            more, so that with a ``speed`` term at the same target the reward peaks there and
            does not rise with speed past it; None: no cap (Eq. 11).
    """

    name = "biped_walk"
    limb_kinds = {limb: ("leg",) for limb in LIMBS}
    default_limbs = LIMBS
    task_obs_dim = 11
    reward_term_names = ("forward", "lateral", "height", "backward", "air_time", "gait", "speed")
    metric_names = ("distance",)
    camera_body = PELVIS

    def __init__(
        self,
        robots: Mapping[str, RobotConfig],
        reward_weights: Mapping[str, float] | None = None,
        time_limit: int = 1000,
        posture: Mapping[str, Sequence[float]] | None = None,
        stance_depth: float = 0.8,
        stance_split: float = 0.0,
        hip_width: float = 0.12,
        pelvis_size: Sequence[float] = (0.08, 0.16, 0.04),
        pelvis_mass: float = 4.0,
        fall_fraction: float = 0.6,
        fall_tilt: float | None = None,
        platform_halfwidth: float = 1.0,
        reset_noise: float = 0.05,
        sole_size: Sequence[float] | None = (0.07, 0.035, 0.008),
        length_unit: float = 1.0,
        planar: bool = False,
        orientation_home: str = "stance",
        observe_tilt: bool = False,
        air_time_target: float = 0.1,
        gait_period: float | None = None,
        gait_swing_fraction: float = 0.4,
        target_speed: float = 0.15,
        speed_std: float = 0.1,
        speed_window: int | None = None,
        forward_cap: float | None = None,
    ):
        super().__init__(robots, reward_weights or {"forward": 1.0, "lateral": 1.0, "height": 1.0}, time_limit)
        posture = dict(posture or {})
        for limb, config in self.robots.items():
            value = np.asarray(posture.get(config.name, np.zeros(config.dof)), dtype=np.float64)
            if value.shape != (config.dof,):
                raise ValueError(f"biped_walk posture for robot {config.name!r} needs {config.dof} values, "
                                 f"got {value.tolist()}")
            self.postures[limb] = value
        if not 0 < stance_depth < 1:
            raise ValueError(f"biped_walk stance_depth must be in (0, 1) (a fraction of the reach), got {stance_depth}")
        if not 0 < fall_fraction < 1:
            raise ValueError(f"biped_walk fall_fraction must be in (0, 1), got {fall_fraction}")
        if not length_unit > 0:
            raise ValueError(f"biped_walk length_unit must be a positive length in metres, got {length_unit}")
        if fall_tilt is not None and not 0 < fall_tilt < np.pi:
            raise ValueError(f"biped_walk fall_tilt must be an angle in (0, pi) radians or null, got {fall_tilt}")
        if orientation_home not in ORIENTATION_HOMES:
            raise ValueError(f"biped_walk orientation_home must be one of {ORIENTATION_HOMES}, got {orientation_home!r}")
        self.length_unit, self.fall_tilt, self.planar = length_unit, fall_tilt, planar
        self.orientation_home = orientation_home
        self.observe_tilt = observe_tilt
        if not air_time_target >= 0:
            raise ValueError(f"biped_walk air_time_target must be a duration >= 0 in seconds, got {air_time_target}")
        self.air_time_target = air_time_target
        if gait_period is not None and not gait_period > 0:
            raise ValueError(f"biped_walk gait_period must be a positive duration in seconds or null, got {gait_period}")
        if not 0 < gait_swing_fraction < 1:
            raise ValueError(f"biped_walk gait_swing_fraction must be in (0, 1) (a share of the period), "
                             f"got {gait_swing_fraction}")
        self.gait_period, self.gait_swing_fraction = gait_period, gait_swing_fraction
        if not np.isfinite(target_speed):
            raise ValueError(f"biped_walk target_speed must be a finite speed, got {target_speed}")
        if not speed_std > 0:
            raise ValueError(f"biped_walk speed_std must be a positive speed, got {speed_std}")
        self.target_speed, self.speed_std = target_speed, speed_std
        if speed_window is not None and not (isinstance(speed_window, int) and speed_window >= 1):
            raise ValueError(f"biped_walk speed_window must be a whole number of policy steps >= 1 or null, "
                             f"got {speed_window!r}")
        self.speed_window = speed_window
        if forward_cap is not None and not (np.isfinite(forward_cap) and forward_cap > 0):
            raise ValueError(f"biped_walk forward_cap must be a positive finite speed or null, got {forward_cap}")
        self.forward_cap = np.inf if forward_cap is None else forward_cap
        self.task_obs_dim = type(self).task_obs_dim + (3 if observe_tilt else 0) + (2 if gait_period else 0)
        self.stance_depth, self.hip_width = stance_depth, hip_width
        self.pelvis_size, self.pelvis_mass = tuple(pelvis_size), pelvis_mass
        self.fall_fraction, self.platform_halfwidth, self.reset_noise = fall_fraction, platform_halfwidth, reset_noise
        if sole_size is not None and (len(sole_size) != 3 or not all(half > 0 for half in sole_size)):
            raise ValueError(f"biped_walk sole_size must be 3 positive half-sizes in metres (length, width, "
                             f"thickness) or null for round feet, got {list(sole_size)}")
        self.sole_size = None if sole_size is None else tuple(sole_size)
        if not (stance_split**2 + stance_depth**2 < 1):
            raise ValueError(f"biped_walk stance_split (a fraction of the reach) must put the feet within reach with "
                             f"stance_depth {stance_depth}, got {stance_split}")
        ahead = {LIMBS[0]: stance_split, LIMBS[1]: -stance_split}
        self.stances = {limb: _Stance(config, self.postures[limb], stance_depth, ahead[limb])
                        for limb, config in self.robots.items()}
        # The hips sit at the pelvis's underside; the lower foot starts 5 mm above the floor.
        self.start_height = max(s.height for s in self.stances.values()) + self.pelvis_size[2] + 0.005

    def effector_home(self, limb: str) -> np.ndarray | None:
        return self.stances[limb].qpos if self.orientation_home == "stance" else None

    def build_arena(self):
        arena = make_arena_spec(name="biped_walk", robots_touch_floor=True)
        # The platform: a long strip along +x (the plane collides everywhere; its size is what is drawn).
        arena.geom("floor").size = [100.0, self.platform_halfwidth, 0.1]
        if self.planar:
            # The slides' coordinates are the pelvis's world x and z: the body sits at the origin.
            pelvis = arena.worldbody.add_body(name=PELVIS, pos=[0, 0, 0])
            for joint, (kind, axis) in _PLANAR_JOINTS.items():
                pelvis.add_joint(name=f"{PELVIS}_{joint}", type=kind, axis=axis)
        else:
            pelvis = arena.worldbody.add_body(name=PELVIS, pos=[0, 0, 1.0])
            pelvis.add_freejoint(name=PELVIS)
        pelvis.add_geom(name=PELVIS, type=mujoco.mjtGeom.mjGEOM_BOX, size=list(self.pelvis_size),
                        mass=self.pelvis_mass, rgba=[0.35, 0.35, 0.4, 1], contype=ROBOT_CONTYPE,
                        conaffinity=ROBOT_CONAFFINITY)
        robots = {}
        for limb, side in zip(LIMBS, (1.0, -1.0)):
            pelvis.add_site(name=f"{limb}_hip", pos=[0, side * self.hip_width, -self.pelvis_size[2]], size=[0.01, 0, 0])
            robots[limb] = attach_robot(arena, self.robots[limb], f"{limb}/", mount=f"{limb}_hip")
            foot = arena.site(robots[limb].name(EFFECTOR_SITE))
            if self.sole_size is not None:
                self._add_sole(foot, self.stances[limb], limb)
            add_contact_sensor(arena, _touch_sensor(limb), mujoco.mjtObj.mjOBJ_BODY, foot.parent.name,
                               mujoco.mjtObj.mjOBJ_GEOM, "floor")
        for body in arena.bodies:
            if body.name.startswith(tuple(f"{limb}/" for limb in LIMBS)) and body.geoms:
                body.add_site(name=f"{body.name}_{_ORIGIN_SITE}", pos=[0, 0, 0], size=[0.001, 0, 0])
        return arena, robots

    def _add_sole(self, foot: mujoco.MjsSite, stance: _Stance, limb: str) -> None:
        """A flat sole under ``foot``, level in the stance: a point foot gives no support polygon."""
        half, level = self.sole_size[2], stance.foot_rot.T
        foot.parent.add_geom(name=f"{limb}/sole", type=mujoco.mjtGeom.mjGEOM_BOX, size=list(self.sole_size),
                             pos=list(np.asarray(foot.pos) + level @ [0.0, 0.0, half - stance.foot_radius]),
                             quat=list(matrix_to_quat(torch.from_numpy(level)).numpy()), rgba=[0.85, 0.85, 0.85, 1],
                             friction=[1.0, 0.01, 0.001], contype=ROBOT_CONTYPE, conaffinity=ROBOT_CONAFFINITY)

    def bind(self, model, limbs, batch_size):
        super().bind(model, limbs, batch_size)
        # The pelvis's joints are adjacent: one free joint, or the planar slides and hinge in order.
        joint = model.joint(f"{PELVIS}_{next(iter(_PLANAR_JOINTS))}" if self.planar else PELVIS)
        nq, nv = (len(_PLANAR_JOINTS),) * 2 if self.planar else (7, 6)
        self._qpos = slice(joint.qposadr[0], joint.qposadr[0] + nq)
        self._qvel = slice(joint.dofadr[0], joint.dofadr[0] + nv)
        # Centre of mass in the pelvis frame: each leg body's origin by FK, plus its own CoM offset.
        pelvis_id = model.body(PELVIS).id
        self._com_chains = []
        for site in (model.site(i).name for i in range(model.nsite)):
            if site.endswith(_ORIGIN_SITE):
                body = model.site_bodyid[model.site(site).id]
                chain = KinematicChain(model, site, root_body=PELVIS, dtype=torch.float64)
                self._com_chains.append((chain, torch.from_numpy(model.body_ipos[body].copy()),
                                         float(model.body_mass[body])))
        self._pelvis_moment = float(model.body_mass[pelvis_id]) * torch.from_numpy(model.body_ipos[pelvis_id].copy())
        self._total_mass = float(model.body_mass[pelvis_id]) + sum(m for _, _, m in self._com_chains)
        self._last_x = np.zeros(batch_size)
        self._touch = np.array([model.sensor_adr[model.sensor(_touch_sensor(limb.name)).id] for limb in limbs])
        # Per foot: on the floor at the last step; in the air since it left the floor this episode
        # (a foot that starts above the floor has not stepped); seconds in the air; the touchdown
        # this step ended, in seconds (0: none).
        shape = (batch_size, len(limbs))
        self._on_floor, self._lifted = np.zeros(shape, dtype=bool), np.zeros(shape, dtype=bool)
        self._air_time, self._swing = np.zeros(shape), np.zeros(shape)
        # Policy steps since the episode started, for the gait clock: the env's own step count
        # starts at a random offset when episodes are staggered.
        self._steps = np.zeros(batch_size)
        # The pelvis's x at the ends of the last speed_window steps, a ring indexed by step count,
        # and the forward speed over them.
        if self.speed_window:
            self._x_ring = np.zeros((batch_size, self.speed_window))
            self._window_speed = np.zeros(batch_size)
        self._swing_offsets = np.array([LIMBS.index(limb.name) / len(LIMBS) for limb in limbs])

    def initialize_episodes(self, physics: BatchedPhysics, ids: np.ndarray, rngs: list[np.random.Generator]) -> None:
        qpos = physics.qpos[ids]
        qpos[:, self._qpos] = [0.0, self.start_height, 0.0] if self.planar else [0.0, 0.0, self.start_height, 1.0, 0.0, 0.0, 0.0]
        for limb in self.limbs:
            stance = self.stances[limb.name]
            noise = np.stack([rng.uniform(-self.reset_noise, self.reset_noise, len(stance.qpos)) for rng in rngs])
            qpos[:, limb.qpos_indices] = np.clip(stance.qpos + noise, stance.lower, stance.upper)
        physics.reset(ids, qpos=qpos)
        self._last_x[ids] = 0.0
        self._on_floor[ids], self._lifted[ids], self._air_time[ids], self._swing[ids] = False, False, 0.0, 0.0
        self._steps[ids] = 0.0
        if self.speed_window:
            self._x_ring[ids] = qpos[:, self._qpos.start, None]

    def after_step(self, physics: BatchedPhysics, sensordata: np.ndarray) -> None:
        on_floor = touched_in_step(sensordata, self._touch)
        touchdown = on_floor & self._lifted
        self._swing = np.where(touchdown, self._air_time, 0.0)
        self._lifted = ~on_floor & (self._lifted | self._on_floor)
        self._air_time = np.where(self._lifted, self._air_time + _step_time(physics), 0.0)
        self._on_floor = on_floor
        if self.speed_window:
            x = physics.qpos[:, self._qpos.start]
            rows, slot = np.arange(len(x)), (self._steps % self.speed_window).astype(int)
            steps = np.minimum(self._steps + 1, self.speed_window)
            self._window_speed = (x - self._x_ring[rows, slot]) / (steps * _step_time(physics))
            self._x_ring[rows, slot] = x
        self._steps += 1

    def gait_phase(self, physics: BatchedPhysics) -> np.ndarray:
        """The gait clock's phase in [0, 1) of every simulation, (batch,); requires ``gait_period``."""
        return (self._steps * _step_time(physics) / self.gait_period) % 1.0

    def pelvis(self, physics: BatchedPhysics) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Pelvis position, rotation matrix, linear and angular velocity (world frame) of every simulation.

        The observation, the reward and the tilt test all read the same state, so it is computed
        once per physics state.
        """
        return physics.per_state((self, "pelvis"), lambda: self._pelvis_state_of(physics))

    def _pelvis_state_of(self, physics: BatchedPhysics) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        qpos, qvel = physics.qpos[:, self._qpos], physics.qvel[:, self._qvel]
        if self.planar:
            (x, z, pitch), (vx, vz, pitch_rate) = qpos.T, qvel.T
            axis = np.asarray(_PLANAR_JOINTS["pitch"][1], dtype=np.float64)
            rot = axis_angle_to_matrix(torch.from_numpy(axis), torch.from_numpy(pitch)).numpy()
            zero = np.zeros_like(x)
            return np.stack([x, zero, z], -1), rot, np.stack([vx, zero, vz], -1), pitch_rate[:, None] * axis
        rot = quat_to_matrix(torch.from_numpy(qpos[:, 3:7])).numpy()
        # A free joint's angular velocity is in the body frame.
        return qpos[:, :3], rot, qvel[:, :3], np.einsum("bij,bj->bi", rot, qvel[:, 3:])

    def centre_of_mass(self, physics: BatchedPhysics, rot: np.ndarray) -> np.ndarray:
        """The whole biped's centre of mass minus the pelvis origin, world frame, (batch, 3)."""
        qpos = torch.from_numpy(physics.qpos)
        local = self._pelvis_moment
        for chain, ipos, mass in self._com_chains:
            pos, body_rot = chain(qpos[:, chain.qpos_indices])
            local = local + mass * (pos + body_rot @ ipos)
        return np.einsum("bij,bj->bi", rot, (local / self._total_mass).numpy())

    def task_observation(self, physics: BatchedPhysics) -> torch.Tensor:
        pos, rot, vel, angvel = self.pelvis(physics)
        com = self.centre_of_mass(physics, rot)
        parts = [-com, vel, angvel, pos[:, 2:3], pos[:, 1:2]]
        if self.observe_tilt:
            parts.append(rot[:, 2, :])  # the world's z axis in the pelvis frame: row 2 of R
        if self.gait_period:
            angle = 2 * np.pi * self.gait_phase(physics)
            parts.append(np.stack([np.sin(angle), np.cos(angle)], -1))
        return torch.from_numpy(np.concatenate(parts, axis=1))

    def reward_terms(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        pos, _, vel, _ = self.pelvis(physics)
        pos, vel = pos / self.length_unit, vel / self.length_unit
        return {"forward": torch.from_numpy(np.clip(vel[:, 0], 0.0, self.forward_cap)),
                "lateral": torch.from_numpy(np.exp(-np.abs(pos[:, 1]))),
                "height": torch.from_numpy(np.exp(-np.abs(pos[:, 2] - self.start_height / self.length_unit))),
                "backward": torch.from_numpy(np.minimum(vel[:, 0], 0.0)),
                "air_time": torch.from_numpy(np.where(self._swing > 0, self._swing - self.air_time_target, 0.0).sum(1)),
                "gait": torch.from_numpy(self._gait_agreement(physics)),
                "speed": torch.from_numpy(np.exp(-np.square((self._forward_speed(vel) - self.target_speed) / self.speed_std)))}

    def _forward_speed(self, vel: np.ndarray) -> np.ndarray:
        """The forward speed the ``speed`` term pays for, in length units a second, (batch,)."""
        return self._window_speed / self.length_unit if self.speed_window else vel[:, 0]

    def _gait_agreement(self, physics: BatchedPhysics) -> np.ndarray:
        if not self.gait_period:
            return np.zeros(physics.batch_size)
        swing = (self.gait_phase(physics)[:, None] + self._swing_offsets) % 1.0 < self.gait_swing_fraction
        return (self._on_floor != swing).mean(1)

    def metrics(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        x = physics.qpos[:, self._qpos.start].copy()
        distance = x - self._last_x
        self._last_x = x
        return {"distance": torch.from_numpy(distance)}

    def terminated(self, physics: BatchedPhysics) -> np.ndarray:
        qpos = physics.qpos[:, self._qpos]
        fallen = qpos[:, 1 if self.planar else 2] < self.fall_fraction * self.start_height
        if not self.planar:
            fallen |= np.abs(qpos[:, 1]) > self.platform_halfwidth
        if self.fall_tilt is not None:
            _, rot, _, _ = self.pelvis(physics)
            fallen |= rot[:, 2, 2] < np.cos(self.fall_tilt)  # the pelvis's z axis against the world's
        return fallen
