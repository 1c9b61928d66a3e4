"""Grasping that RL can learn: a weld between a pad and an object, switched on by their contact.

Each pad (a robot's gripper or suction geom) gets a MuJoCo contact sensor against the object and a
weld equality to it, off at the start of an episode. After each step the contact sensors (read at
every substep) say which pads touch the object; a weld switches on with the pad-to-object pose of
that moment, so the object does not jump, and stays on for the rest of the episode. Two rules,
after the authors' prototypes (``reference/original_implementation_facts.md`` 3.3):

* ``"each"``: a pad holds the object as soon as it touches it (a gripper; two separate arms);
* ``"all"``: the pads hold it only once all of them touch it at the same step (the dual-arm
  suction pads: the object is caught when both pads touch it).

Two joints: ``"weld"`` (the authors' prototype) holds the object's pose in the pad's frame;
``"ball"`` (MuJoCo's connect equality) holds only the pad's centre on the object, which may turn
about it, as a suction cup's lip gives.

:attr:`WeldGrasp.touching` and :attr:`WeldGrasp.held` (batch, pads) are the flags tasks observe;
both come from the simulation's contact sensors, not from distances.
"""
from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from unn_rl.envs.arena import add_contact_sensor, touched_in_step
from unn_rl.envs.physics import BatchedPhysics

RULES = ("each", "all")
JOINTS = {"weld": mujoco.mjtEq.mjEQ_WELD, "ball": mujoco.mjtEq.mjEQ_CONNECT}


def _point_in_frame(pos: np.ndarray, quat: np.ndarray, point: np.ndarray) -> np.ndarray:
    """A world point in the frame at ``pos``, ``quat``."""
    inverse, rotated = np.empty(4), np.empty(3)
    mujoco.mju_negQuat(inverse, quat)
    mujoco.mju_rotVecQuat(rotated, point - pos, inverse)
    return rotated


def _point_in_world(pos: np.ndarray, quat: np.ndarray, point: np.ndarray) -> np.ndarray:
    """A point of the frame at ``pos``, ``quat`` in the world."""
    rotated = np.empty(3)
    mujoco.mju_rotVecQuat(rotated, point, quat)
    return pos + rotated


def _relative_pose(pos1: np.ndarray, quat1: np.ndarray, pos2: np.ndarray, quat2: np.ndarray) -> np.ndarray:
    """Pose of frame 2 in frame 1, as MuJoCo's weld ``relpose``: position (3) then quaternion (4)."""
    inverse, relative = np.empty(4), np.empty(4)
    mujoco.mju_negQuat(inverse, quat1)
    mujoco.mju_mulQuat(relative, inverse, quat2)
    return np.concatenate([_point_in_frame(pos1, quat1, pos2), relative])


class WeldGrasp:
    """Pads that weld to one object when they touch it.

    Args:
        pads: the compiled names of the pad geoms.
        target: the object's body name.
        rule: ``"each"`` or ``"all"`` (see the module docstring).
        solref: the holds' constraint time constant and damping ratio (MuJoCo ``solref``).
        joint: ``"weld"`` or ``"ball"`` (see the module docstring).
    """

    def __init__(self, pads: Sequence[str], target: str, rule: str = "each", solref: Sequence[float] = (0.02, 1.0),
                 joint: str = "weld"):
        if rule not in RULES:
            raise ValueError(f"grasp rule {rule!r} is not one of {RULES}")
        if joint not in JOINTS:
            raise ValueError(f"grasp joint {joint!r} is not one of {tuple(JOINTS)}")
        if not pads:
            raise ValueError("a grasp needs at least one pad")
        self.pads, self.target, self.rule, self.solref, self.joint = list(pads), target, rule, list(solref), joint

    def _sensor(self, pad: str) -> str:
        return f"touch/{pad}"

    def _hold(self, pad: str) -> str:
        return f"grasp/{pad}"

    def add_to(self, arena: mujoco.MjSpec) -> None:
        """Adds a contact sensor and an inactive hold (weld or ball joint) per pad to an arena holding the pads and the object."""
        for pad in self.pads:
            geom = arena.geom(pad)
            if geom is None:
                raise ValueError(f"pad geom {pad!r} not found in arena {arena.modelname!r}")
            add_contact_sensor(arena, self._sensor(pad), mujoco.mjtObj.mjOBJ_GEOM, pad,
                               mujoco.mjtObj.mjOBJ_BODY, self.target)
            arena.add_equality(name=self._hold(pad), type=JOINTS[self.joint], objtype=mujoco.mjtObj.mjOBJ_BODY,
                               name1=geom.parent.name, name2=self.target, active=False, solref=self.solref)

    def bind(self, model: mujoco.MjModel, batch_size: int) -> None:
        """Looks up the sensors and holds in the compiled model and allocates the flags."""
        self._sensors = np.array([model.sensor_adr[model.sensor(self._sensor(p)).id] for p in self.pads])
        self._holds = [model.equality(self._hold(p)).id for p in self.pads]
        self._pad_bodies = [model.geom_bodyid[model.geom(p).id] for p in self.pads]
        self._pad_centres = [model.geom_pos[model.geom(p).id].copy() for p in self.pads]
        self._target_body = model.body(self.target).id
        self.touching = np.zeros((batch_size, len(self.pads)), dtype=bool)
        self.held = np.zeros((batch_size, len(self.pads)), dtype=bool)

    def reset(self, ids: np.ndarray) -> None:
        """Forgets the grasps of simulations ``ids`` (their holds are switched off by the physics reset)."""
        self.touching[ids] = False
        self.held[ids] = False

    def update(self, physics: BatchedPhysics, sensordata: np.ndarray) -> None:
        """Reads the step's contacts and switches on the holds the rule grants."""
        self.touching = touched_in_step(sensordata, self._sensors)
        grant = self.touching if self.rule == "each" else self.touching.all(axis=1, keepdims=True) & self.touching
        new = grant & ~self.held
        ids = np.flatnonzero(new.any(axis=1))
        if not len(ids):
            return
        pos, quat = physics.body_poses(ids, [*self._pad_bodies, self._target_body])
        for row, index in enumerate(ids):
            for k in np.flatnonzero(new[index]):
                data = physics.model.eq_data[self._holds[k]].copy()
                if self.joint == "weld":
                    data[:3] = 0.0  # the weld point is the object's origin
                    data[3:10] = _relative_pose(pos[row, k], quat[row, k], pos[row, -1], quat[row, -1])
                else:  # the pad's centre, in the pad's frame and in the object's
                    data[:3] = self._pad_centres[k]
                    data[3:6] = _point_in_frame(pos[row, -1], quat[row, -1],
                                                _point_in_world(pos[row, k], quat[row, k], self._pad_centres[k]))
                physics.set_equality(index, self._holds[k], True, data)
        self.held |= new
