"""A limb: one robot attached in a task's arena, with its joints, actuators and kinematic chain."""
from __future__ import annotations

import copy
import dataclasses

import mujoco
import numpy as np
import torch

from unn_rl import keys
from unn_rl.envs.arena import AttachedRobot
from unn_rl.envs.robot_builder import EFFECTOR_SITE
from unn_rl.modules.kinematics import KinematicChain
from unn_rl.modules.rotations import quat_to_matrix


@dataclasses.dataclass
class Limb:
    """Where one robot's coordinates live in the compiled model, and how its action becomes ctrl.

    Attributes:
        name: the limb's key prefix in tensordicts (e.g. ``"arm"``, ``"left"``).
        robot: the attached robot (config and name prefix).
        chain: forward kinematics from the world to the limb's effector site.
        qpos_indices: the limb's entries of ``qpos``.
        dof_indices: the limb's entries of ``qvel``.
        actuator_indices: the limb's actuators, in DoF order.
        action_scale: ctrl per unit of normalised action, per actuator.
    """

    name: str
    robot: AttachedRobot
    chain: KinematicChain
    qpos_indices: np.ndarray
    dof_indices: np.ndarray
    actuator_indices: np.ndarray
    action_scale: np.ndarray

    @classmethod
    def from_model(cls, name: str, robot: AttachedRobot, model: mujoco.MjModel,
                   home_qpos: np.ndarray | None = None) -> Limb:
        """Locates an attached robot's joints and actuators in a compiled model.

        Args:
            name: the limb's name.
            robot: the attached robot.
            model: the compiled arena.
            home_qpos: the robot's joint positions at which its effector's orientation encoding is
                zero (:class:`~unn_rl.modules.kinematics.KinematicChain`); its ``qpos0`` when None.

        Returns:
            The limb.
        """
        site = robot.name(EFFECTOR_SITE)
        chain = KinematicChain(model, site)
        own = [j for j in chain.joint_names if j.startswith(robot.prefix)]
        root = None
        if len(own) != len(chain.joint_names):
            # The chain runs through another robot (an arm on a mobile base): keep the limb's own
            # joints, expressed in the frame of the body it is mounted on, so every robot on the
            # same mount (an arm on its pedestal, a virtual effector) reports in the same frame.
            body = model.jnt_bodyid[model.joint(own[0]).id]
            while model.body(body).name.startswith(robot.prefix):
                body = model.body_parentid[body]
            root = model.body(body).name
        if root is not None or home_qpos is not None:
            chain = KinematicChain(model, site, root_body=root, home_qpos=home_qpos)
        actuators = [a for a in range(model.nu) if model.actuator(a).name.startswith(robot.prefix)]
        if robot.config.kind == "virtual":
            scale = np.array([keys.COMMAND_LINEAR_SCALE] * 3 + [keys.COMMAND_ANGULAR_SCALE] * 3)
        else:
            scale = np.array([model.actuator_ctrlrange[a, 1] for a in actuators])
        # Copies, not views of the chain's buffers: a multi-process collector moves those buffers to
        # shared memory (``share_memory_``), which frees the storage a view would still point to.
        return cls(name=name, robot=robot, chain=chain, qpos_indices=chain.qpos_indices.numpy().copy(),
                   dof_indices=chain.dof_indices.numpy().copy(), actuator_indices=np.array(actuators), action_scale=scale)

    @property
    def nq(self) -> int:
        """Size of the limb's joint-position observation."""
        return self.chain.nq

    @property
    def nv(self) -> int:
        """Size of the limb's joint-velocity observation."""
        return self.chain.nv

    @property
    def action_dim(self) -> int:
        """Size of the limb's action."""
        return len(self.actuator_indices)

    @property
    def is_virtual(self) -> bool:
        """Whether this is the HCL virtual effector, whose action is the effector command itself."""
        return self.robot.config.kind == "virtual"

    @property
    def is_base(self) -> bool:
        """Whether this is a mobile base, whose output module is always the analytic one."""
        return self.robot.config.kind == "mobile_base"

    def ctrl(self, action: np.ndarray, qpos: np.ndarray) -> np.ndarray:
        """Actuator controls for normalised actions.

        Args:
            action: (batch, action_dim) in [-1, 1].
            qpos: (batch, nq) the limb's joint positions.

        Returns:
            (batch, action_dim) controls.
        """
        ctrl = action * self.action_scale
        if self.is_virtual:
            # The free joint's rotational DoFs turn about the body's own axes: express the
            # commanded world-frame angular velocity in the body frame.
            rot = quat_to_matrix(torch.from_numpy(qpos[:, 3:7])).numpy()
            ctrl[:, 3:] = np.einsum("bji,bj->bi", rot, ctrl[:, 3:])
        return ctrl


class EffectorPose:
    """A limb's effector pose in float64 for a task's observation, reward and metrics.

    They all read the pose of the same state, so it is computed once per physics state
    (:meth:`~unn_rl.envs.physics.BatchedPhysics.per_state`). The chain is a float64 copy: the
    env's own float32 chain serves the input module.

    Args:
        limb: the limb.
    """

    def __init__(self, limb: Limb):
        self.limb = limb
        self.chain = copy.deepcopy(limb.chain).double()

    def __call__(self, physics) -> tuple[torch.Tensor, torch.Tensor]:
        """Effector position (batch, 3) and rotation (batch, 3, 3) of every simulation of ``physics``."""
        return physics.per_state(self, lambda: self.chain(torch.from_numpy(physics.qpos[:, self.limb.qpos_indices])))
