"""Batched, differentiable forward kinematics in torch, read off a compiled MuJoCo model.

:class:`KinematicChain` walks the kinematic tree of any ``mujoco.MjModel`` from a root body down
to a tip site and replays MuJoCo's own ``mj_kinematics`` recursion in torch (hinge, slide, ball
and free joints; several joints per body), so any MJCF serial chain works, not only ours.

Effector state (9-D): position (3), linear velocity (3) and orientation encoded as the rotation
vector of ``R @ R_home.T`` (3): the world-frame rotation taking the effector from its home
orientation to the current one. Home is the orientation at the chain's home posture: the model's
``qpos0``, unless the task names another (a leg's stance, where its sole is level, see
:meth:`~unn_rl.envs.tasks.base.Task.effector_home`). The encoding is continuous and smooth for
every orientation less than 180 degrees from home and has no wrap-around such as Euler angles
have at +-180 degrees; any 3-D encoding of SO(3) must be discontinuous somewhere (SO(3) does not
embed in R^3), and this one puts that place as far from home as rotations go.
"""
from __future__ import annotations

import weakref

import mujoco
import numpy as np
import torch

from unn_rl.modules.rotations import matrix_to_rotvec, quat_to_matrix, skew

_FREE, _BALL = int(mujoco.mjtJoint.mjJNT_FREE), int(mujoco.mjtJoint.mjJNT_BALL)
_SLIDE, _HINGE = int(mujoco.mjtJoint.mjJNT_SLIDE), int(mujoco.mjtJoint.mjJNT_HINGE)


def _rotate(rot: torch.Tensor, vec: torch.Tensor) -> torch.Tensor:
    if vec.dim() == 1:  # a constant of the model: one matmul for the whole batch
        return rot @ vec
    return (rot @ vec[..., None])[..., 0]


class KinematicChain(torch.nn.Module):
    """Forward kinematics and Jacobian of the chain from ``root_body`` to ``tip_site``.

    The chain's joint coordinates are the ``qpos`` (resp. ``qvel``) entries of the joints on the
    path, in path order: ``qpos_indices`` and ``dof_indices`` locate them in MuJoCo's vectors.

    Args:
        model: a compiled MuJoCo model.
        tip_site: name of the site whose pose is computed.
        root_body: name of the body the pose is expressed in; the world when None. Joints of the
            root body and above are not part of the chain.
        dtype: floating dtype of the computation (the model's float64 numbers are cast once, here).
        home_qpos: the chain's joint positions (``nq`` values) at which the orientation encoding is
            zero; the model's ``qpos0`` when None.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        tip_site: str,
        root_body: str | None = None,
        dtype: torch.dtype = torch.float32,
        home_qpos: np.ndarray | None = None,
    ):
        super().__init__()
        site_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, tip_site)
        if site_id < 0:
            sites = [model.site(i).name for i in range(model.nsite)]
            raise ValueError(f"tip site {tip_site!r} not in model; sites: {sites}")
        root_id = 0
        if root_body is not None:
            root_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, root_body)
            if root_id < 0:
                raise ValueError(f"root body {root_body!r} not in model")
        path, body = [], int(model.site_bodyid[site_id])
        while body != root_id:
            if body == 0:
                raise ValueError(f"root body {root_body!r} is not an ancestor of site {tip_site!r}")
            path.append(body)
            body = int(model.body_parentid[body])
        path.reverse()

        self.tip_site, self.root_body = tip_site, root_body
        # pose_and_jacobian's last (weak reference to qpos, its version, result); no module state.
        self._memo = None
        # The chain is a short program over bodies; its numbers are buffers so .to(device) applies.
        self._bodies: list[list[tuple[int, int, int]]] = []  # per body: (type, q offset, joint row)
        body_pos, body_rot, axes, anchors, qpos0 = [], [], [], [], []
        qpos_indices, dof_indices, self.joint_names = [], [], []
        q_offset = 0
        for b in path:
            quat = model.body_quat[b]
            body_pos.append(model.body_pos[b])
            body_rot.append(quat_to_matrix(torch.as_tensor(quat, dtype=torch.float64)).numpy())
            joints = []
            for j in range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b]):
                jtype = int(model.jnt_type[j])
                nq = {_FREE: 7, _BALL: 4}.get(jtype, 1)
                nv = {_FREE: 6, _BALL: 3}.get(jtype, 1)
                joints.append((jtype, q_offset, len(axes)))
                axes.append(model.jnt_axis[j])
                anchors.append(model.jnt_pos[j])
                qpos0.append(model.qpos0[model.jnt_qposadr[j]] if nq == 1 else 0.0)
                qpos_indices += range(model.jnt_qposadr[j], model.jnt_qposadr[j] + nq)
                dof_indices += range(model.jnt_dofadr[j], model.jnt_dofadr[j] + nv)
                self.joint_names.append(model.joint(j).name)
                q_offset += nq
            self._bodies.append(joints)
        if not dof_indices:
            raise ValueError(f"no joint between {root_body or 'world'!r} and site {tip_site!r}")

        def buffer(name, value):
            self.register_buffer(name, torch.as_tensor(np.asarray(value), dtype=dtype), persistent=False)

        buffer("body_pos", np.array(body_pos))
        buffer("body_rot", np.array(body_rot))
        buffer("joint_axis", np.array(axes))
        buffer("joint_pos", np.array(anchors))
        buffer("joint_qpos0", np.array(qpos0))
        buffer("site_pos", model.site_pos[site_id])
        buffer("site_rot", quat_to_matrix(torch.as_tensor(model.site_quat[site_id], dtype=torch.float64)).numpy())
        # Precomputed for speed: Rodrigues' K and K^2 of each hinge, which bodies and joints sit
        # at their parent's origin without rotation, and which DoFs translate.
        self._hinge_rows = [row for joints in self._bodies for jtype, _, row in joints if jtype == _HINGE]
        k = skew(torch.as_tensor(np.array(axes), dtype=torch.float64).reshape(-1, 3))[self._hinge_rows]
        buffer("hinge_k", k.numpy())
        buffer("hinge_k2", (k @ k).numpy())
        buffer("hinge_eye", np.eye(3))
        self._hinge_offsets = [off for joints in self._bodies for jtype, off, _ in joints if jtype == _HINGE]
        self._hinge_index = {row: i for i, row in enumerate(self._hinge_rows)}
        self._identity_body = [bool(np.allclose(r, np.eye(3))) for r in body_rot]
        self._joint_offset = [bool(np.any(p != 0)) for p in anchors]
        slides = [jtype in (_SLIDE,) for joints in self._bodies for jtype, _, _ in joints for _ in
                  range({_FREE: 6, _BALL: 3}.get(jtype, 1))]
        free_slides = [i < 3 for joints in self._bodies for jtype, _, _ in joints if jtype == _FREE for i in range(6)]
        if free_slides:  # a free joint's first three DoFs translate
            slides = free_slides + slides[6:]
        self.register_buffer("_slide_mask", torch.tensor(slides).reshape(1, -1), persistent=False)
        self.register_buffer("qpos_indices", torch.tensor(qpos_indices), persistent=False)
        self.register_buffer("dof_indices", torch.tensor(dof_indices), persistent=False)
        home_q = model.qpos0[qpos_indices] if home_qpos is None else np.asarray(home_qpos, dtype=np.float64)
        if home_q.shape != (len(qpos_indices),):
            raise ValueError(f"home_qpos of the chain to {tip_site!r} needs {len(qpos_indices)} values, "
                             f"got shape {home_q.shape}")
        home_q = torch.as_tensor(home_q, dtype=dtype)
        with torch.no_grad():
            _, home_rot, _ = self._kinematics(home_q, jacobian=False)
        self.register_buffer("home_rot", home_rot, persistent=False)

    @property
    def nq(self) -> int:
        """Number of position coordinates of the chain."""
        return len(self.qpos_indices)

    @property
    def nv(self) -> int:
        """Number of velocity coordinates (DoF) of the chain."""
        return len(self.dof_indices)

    def _kinematics(self, qpos: torch.Tensor, jacobian: bool):
        dtype = self.body_pos.dtype
        batch = qpos.shape[:-1]
        pos = torch.zeros(*batch, 3, dtype=dtype, device=qpos.device)
        rot = torch.eye(3, dtype=dtype, device=qpos.device).expand(*batch, 3, 3)
        # Every hinge's rotation at once, by Rodrigues' formula R = I + sin(a) K + (1 - cos(a)) K^2
        # with K and K^2 precomputed: the walk below then costs one matmul per hinge. Small
        # batches are dominated by the number of torch calls, not by their size.
        if self._hinge_rows:
            angles = qpos[..., self._hinge_offsets] - self.joint_qpos0[self._hinge_rows]
            hinge_rot = (self.hinge_eye + torch.sin(angles)[..., None, None] * self.hinge_k
                         + (1 - torch.cos(angles))[..., None, None] * self.hinge_k2).unbind(-3)
        # Rows of the model's constants, taken apart once rather than indexed in the walk.
        body_pos, body_rot = self.body_pos.unbind(0), self.body_rot.unbind(0)
        joint_pos, joint_axis = self.joint_pos.unbind(0), self.joint_axis.unbind(0)
        dof_axes, dof_anchors, dof_slides = [], [], []  # per DoF: world axis, anchor, is_translation
        for k, joints in enumerate(self._bodies):
            if joints and joints[0][0] == _FREE:
                _, off, _ = joints[0]
                pos, rot = qpos[..., off : off + 3], quat_to_matrix(qpos[..., off + 3 : off + 7])
                eye = torch.eye(3, dtype=dtype, device=qpos.device).expand(*batch, 3, 3)
                dof_axes += list(eye.unbind(-1)) + list(rot.unbind(-1))
                dof_anchors += [pos] * 6
                dof_slides += [True] * 3 + [False] * 3
                continue
            pos = pos + _rotate(rot, body_pos[k])
            if not self._identity_body[k]:
                rot = rot @ body_rot[k]
            for jtype, off, row in joints:
                offset = self._joint_offset[row]
                anchor = pos + _rotate(rot, joint_pos[row]) if offset else pos
                if jtype == _SLIDE:
                    axis = _rotate(rot, joint_axis[row])
                    pos = pos + axis * (qpos[..., off] - self.joint_qpos0[row])[..., None]
                    dof_axes.append(axis), dof_anchors.append(anchor), dof_slides.append(True)
                    continue
                if jtype == _HINGE:
                    rot = rot @ hinge_rot[self._hinge_index[row]]
                    if jacobian:
                        dof_axes.append(_rotate(rot, joint_axis[row]))
                    dof_anchors.append(anchor), dof_slides.append(False)
                else:  # ball
                    rot = rot @ quat_to_matrix(qpos[..., off : off + 4])
                    dof_axes += list(rot.unbind(-1))
                    dof_anchors += [anchor] * 3
                    dof_slides += [False] * 3
                pos = anchor - _rotate(rot, joint_pos[row]) if offset else anchor
        tip_pos = pos + _rotate(rot, self.site_pos)
        tip_rot = rot @ self.site_rot
        if not jacobian:
            return tip_pos, tip_rot, None
        axes = torch.stack(dof_axes, dim=-1)  # (..., 3, nv)
        lever = tip_pos[..., None] - torch.stack(dof_anchors, dim=-1)
        linear = torch.where(self._slide_mask, axes, torch.linalg.cross(axes, lever, dim=-2))
        angular = torch.where(self._slide_mask, torch.zeros_like(axes), axes)
        return tip_pos, tip_rot, torch.cat([linear, angular], dim=-2)

    def forward(self, qpos: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Tip pose.

        Args:
            qpos: chain joint positions of shape (..., nq).

        Returns:
            Tip position (..., 3) and rotation matrix (..., 3, 3), in the root frame.
        """
        pos, rot, _ = self._kinematics(qpos.to(self.body_pos.dtype), jacobian=False)
        return pos, rot

    def pose_and_jacobian(self, qpos: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Tip pose and the 6 x nv Jacobian (linear rows first, then angular, root frame).

        A call on the very tensor of the previous call, unchanged since (same object, same
        version), returns the previous result: in one policy step the limb's input module and its
        DLS output module both read the step's joint positions. Tensors that require grad are
        always computed afresh, so every backward has its own graph. Writes through a NumPy view
        of a tensor leave its version as it was: pass a new tensor after those.

        Args:
            qpos: chain joint positions of shape (..., nq).

        Returns:
            Tip position (..., 3), rotation (..., 3, 3) and Jacobian (..., 6, nv).
        """
        memo = self._memo
        if memo is not None and memo[0]() is qpos and memo[1] == qpos._version:
            return memo[2]
        result = self._kinematics(qpos.to(self.body_pos.dtype), jacobian=True)
        self._memo = None if qpos.requires_grad else (weakref.ref(qpos), qpos._version, result)
        return result

    def _apply(self, fn, recurse=True):
        self._memo = None  # a dtype or device change invalidates the stored result
        return super()._apply(fn, recurse)

    def __getstate__(self):
        return {**super().__getstate__(), "_memo": None}  # a weak reference does not pickle

    def orientation_encoding(self, rot: torch.Tensor) -> torch.Tensor:
        """The continuous 3-D orientation encoding (see module docstring) of tip rotations."""
        return matrix_to_rotvec(rot @ self.home_rot.transpose(-1, -2))

    def effector_state(self, qpos: torch.Tensor, qvel: torch.Tensor) -> torch.Tensor:
        """The 9-D effector state: position, linear velocity, orientation encoding.

        Args:
            qpos: chain joint positions (..., nq).
            qvel: chain joint velocities (..., nv).

        Returns:
            Effector state of shape (..., 9).
        """
        pos, rot, jac = self.pose_and_jacobian(qpos)
        linear_velocity = (jac[..., :3, :] @ qvel.to(jac.dtype)[..., None])[..., 0]
        return torch.cat([pos, linear_velocity, self.orientation_encoding(rot)], dim=-1)
