"""Analytic robot output module: damped least squares (DLS) on the FK Jacobian, nothing trained.

It maps the 6-D effector command (a normalised world-frame twist, see :mod:`unn_rl.keys`) to the
normalised joint action. With ``J`` the chain's 6 x nv Jacobian and ``W = diag(1, 1, 1, w, w, w)``
the row weights, the joint velocity is

    qdot = (WJ)^T ((WJ)(WJ)^T + l^2 I)^-1 W twist = ((WJ)^T (WJ) + l^2 I)^-1 (WJ)^T W twist,

the two forms being equal (push-through identity); the module solves the smaller system
(nv x nv when nv <= 6, else 6 x 6) with ``torch.linalg.solve``, never an inverse.

Weighting: a limb with fewer than 6 DoF cannot realise every twist, and DLS then returns the
least-squares best, in the metric ``W`` sets. The default ``w = 0.25`` m/rad weighs an angular
velocity error of 1 rad/s like a linear one of 0.25 m/s: the linear part, the one tasks mostly
need, is realised first; with w = 1 (SI units) a 5-DoF arm would trade position for rotation.
With w = 0 the effector's orientation is free: only the linear rows are solved (a round foot,
whose turn does not matter), and a limb of more than 3 DoF has joints to spare.

Posture: spare joints (the Jacobian's null space) are pulled towards a preferred ``posture`` at
``posture_gain`` (1/s), which keeps a redundant leg folded the way it started rather than
drifting to a joint limit. With the bias ``b = gain (posture - q)`` the module solves for a
correction, ``qdot = b + DLS(twist - J b)``: away from singularities the twist is still realised
exactly and the bias moves only the spare joints; where damping sets in, the bias moves the
effector a little too (near a straight knee, it folds the leg).

Damping: away from singularities the damping l is 0 and qdot is exact (nv = 6), the weighted
least-squares best (nv < 6) or the least-norm solution (nv > 6). It grows, up to ``damping``, only
as the smallest singular value sigma of ``WJ`` falls below ``singular_threshold``, as
``l^2 = damping^2 (1 - (sigma / threshold)^2)`` (Maciejewski and Klein, 1988): a constant l would
shrink every weak but well-conditioned direction too, by sigma^2 / (sigma^2 + l^2): 20 % at
sigma = 0.1 m/rad and l = 0.05.

Limits: joints within ``limit_margin`` of a joint limit and moving towards it are taken out of the
solve (the other joints make up for them where they can) and held still; then, if any joint would
exceed its ``max_velocity``, the whole vector is scaled down by one factor (the twist keeps its
direction) and divided by ``max_velocity`` (the env multiplies the action back).
"""
from __future__ import annotations

from collections.abc import Sequence

import torch
from tensordict.nn import TensorDictModule

from unn_rl import keys
from unn_rl.envs.robot_config import JOINT_DOF, RobotConfig
from unn_rl.modules.kinematics import KinematicChain

_QPOS = {"ball": 4, "free": 7}  # position coordinates per joint type; hinge and slide have one
LIMIT_MARGIN = 0.1  # rad (m for a slide): the default ``limit_margin``
# 1/s: the posture pull of a redundant leg under position-only commands; a 0.5 rad fold error
# pulls at 1 rad/s, a sixth of the legs' max_velocity.
POSTURE_GAIN = 2.0


class AnalyticOutputModule(torch.nn.Module):
    """DLS output module of one limb (see the module docstring).

    Args:
        chain: forward kinematics of the limb, root to effector; its joints must be the config's,
            in order (their compiled names end with the config's joint names).
        config: the limb's robot config, for each joint's ``max_velocity`` and ``range``.
        damping: the largest damping lambda, reached at a singularity (m/rad on linear rows).
        singular_threshold: smallest singular value of the weighted Jacobian below which damping
            starts (m/rad); 0 gives the constant damping ``damping``. The default damps about
            the worst quarter of uniformly drawn poses of the shipped 5- and 6-DoF arms.
        angular_weight: weight ``w`` (m/rad) of the angular rows (see the module docstring).
        limit_margin: distance to a joint limit (rad or m) inside which a joint is not driven
            further towards that limit. It must exceed the stopping distance: a joint at full
            speed goes on for one control step and then the servo's lag (I / kv), about 0.06 rad
            for the shipped arms at 2.5 rad/s and 50 Hz.
        posture: preferred joint positions, one per joint (hinge and slide joints only), that the
            spare joints are pulled towards; None: no pull.
        posture_gain: the pull's gain (1/s); needs ``posture`` when above 0.
    """

    def __init__(
        self,
        chain: KinematicChain,
        config: RobotConfig,
        damping: float = 0.05,
        singular_threshold: float = 0.03,
        angular_weight: float = 0.25,
        limit_margin: float = LIMIT_MARGIN,
        posture: Sequence[float] | None = None,
        posture_gain: float = 0.0,
    ):
        super().__init__()
        if damping <= 0 or singular_threshold < 0 or angular_weight < 0 or limit_margin < 0 or posture_gain < 0:
            raise ValueError(
                f"need damping > 0, singular_threshold >= 0, angular_weight >= 0, limit_margin >= 0, "
                f"posture_gain >= 0; got {damping}, {singular_threshold}, {angular_weight}, {limit_margin}, "
                f"{posture_gain}"
            )
        if posture_gain > 0 and posture is None:
            raise ValueError(f"posture_gain {posture_gain} needs a posture for robot {config.name!r}")
        joints = config.joints
        if len(chain.joint_names) != len(joints) or not all(
            name.endswith(j.name) for name, j in zip(chain.joint_names, joints)
        ):
            raise ValueError(
                f"chain joints {chain.joint_names} are not the joints of robot {config.name!r} "
                f"({[j.name for j in joints]}) in order"
            )
        self.chain = chain
        self.damping, self.singular_threshold = float(damping), float(singular_threshold)
        self.angular_weight, self.limit_margin = float(angular_weight), float(limit_margin)
        dtype = chain.body_pos.dtype
        max_velocity, lower, upper, qpos_index = [], [], [], []
        q_offset = 0
        for joint in joints:
            ndof = JOINT_DOF.get(joint.type, 1)
            lo, hi = joint.range if joint.range is not None else (-torch.inf, torch.inf)
            max_velocity += [joint.max_velocity] * ndof
            lower += [lo] * ndof
            upper += [hi] * ndof
            # A ball or free joint has no limit, so its DoF read any coordinate: the bounds are infinite.
            qpos_index += [q_offset] * ndof
            q_offset += _QPOS.get(joint.type, 1)
        if len(max_velocity) != chain.nv or q_offset != chain.nq:
            raise ValueError(f"robot {config.name!r} has {len(max_velocity)} DoF, the chain {chain.nv}")
        self.register_buffer("max_velocity", torch.tensor(max_velocity, dtype=dtype), persistent=False)
        self.register_buffer("lower", torch.tensor(lower, dtype=dtype), persistent=False)
        self.register_buffer("upper", torch.tensor(upper, dtype=dtype), persistent=False)
        self.register_buffer("qpos_index", torch.tensor(qpos_index), persistent=False)
        # Orientation free: the angular rows are dropped rather than weighted 0, so that a limb
        # of more than 3 DoF gets the least-norm solution, not a singular 6-row system.
        self.rows = 3 if self.angular_weight == 0 else 6
        self.register_buffer(
            "row_weight", torch.tensor([1.0] * 3 + [self.angular_weight] * 3, dtype=dtype), persistent=False
        )
        self.posture_gain = float(posture_gain)
        if posture is not None and (len(posture) != chain.nv or chain.nq != chain.nv):
            raise ValueError(f"posture {list(posture)} of robot {config.name!r} needs one value per joint "
                             f"({chain.nv}), and hinge or slide joints only")
        posture = torch.zeros(chain.nv) if posture is None else torch.as_tensor(posture)
        self.register_buffer("posture", posture.to(dtype), persistent=False)
        self.register_buffer(
            "command_scale",
            torch.tensor([keys.COMMAND_LINEAR_SCALE] * 3 + [keys.COMMAND_ANGULAR_SCALE] * 3, dtype=dtype),
            persistent=False,
        )

    @property
    def nv(self) -> int:
        """Number of joint velocities (the action size)."""
        return self.chain.nv

    def twist(self, command: torch.Tensor) -> torch.Tensor:
        """Desired world-frame twist [linear (m/s), angular (rad/s)] of a command (..., 6)."""
        return command.to(self.command_scale.dtype) * self.command_scale

    def _solve(self, wjac: torch.Tensor, wtwist: torch.Tensor, free: torch.Tensor, bias: torch.Tensor) -> torch.Tensor:
        # Joints not free are zero columns: they are out of the solve and get qdot = 0.
        jac = wjac * free[..., None, :].to(wjac.dtype)
        bias = torch.where(free, bias, 0.0)
        wtwist = wtwist - torch.einsum("...ij,...j->...i", jac, bias)
        eye_v = torch.eye(self.nv, dtype=jac.dtype, device=jac.device)
        if self.nv <= self.rows:
            # A held joint's row of J^T J is zero; a 1 on its diagonal keeps the system regular
            # without touching the other joints (its right-hand side is zero, so its qdot is 0).
            gram = jac.transpose(-1, -2) @ jac + torch.diag_embed((~free).to(jac.dtype))
        else:
            gram = jac @ jac.transpose(-1, -2)
        # sigma_min^2 from the Gram matrix; held joints count as sigma = 1, which the threshold
        # (well below 1) ignores. Clamped: eigvalsh may return -1e-17 at a singularity.
        if self.singular_threshold > 0:
            # Where G - threshold^2 I is positive definite, sigma_min is above the threshold and
            # the damping is 0: a cheap Cholesky test spares the eigenvalues of most poses.
            eye = torch.eye(gram.shape[-1], dtype=gram.dtype, device=gram.device)
            near = torch.linalg.cholesky_ex(gram - self.singular_threshold**2 * eye).info != 0
            ratio = torch.ones(gram.shape[:-2], dtype=gram.dtype, device=gram.device)
            if near.any():
                sigma_min = torch.linalg.eigvalsh(gram[near])[..., 0].clamp_min(0.0).sqrt()
                ratio = ratio.masked_scatter(near, (sigma_min / self.singular_threshold).clamp(max=1.0))
            damping_sq = self.damping**2 * (1.0 - ratio**2)
        else:
            damping_sq = torch.full(gram.shape[:-2], self.damping**2, dtype=gram.dtype, device=gram.device)
        # A floor of eps, not 0: the system stays regular under rounding at sigma_min ~ threshold.
        damping_sq = damping_sq.clamp_min(torch.finfo(jac.dtype).eps)[..., None, None]
        if self.nv <= self.rows:
            rhs = torch.einsum("...ji,...j->...i", jac, wtwist)
            return bias + torch.linalg.solve(gram + damping_sq * eye_v, rhs)
        eye_rows = torch.eye(self.rows, dtype=jac.dtype, device=jac.device)
        y = torch.linalg.solve(gram + damping_sq * eye_rows, wtwist)
        return bias + torch.einsum("...ji,...j->...i", jac, y)

    def joint_velocity(self, command: torch.Tensor, joint_pos: torch.Tensor) -> torch.Tensor:
        """Joint velocity (..., nv) in rad/s or m/s, within the velocity and joint limits."""
        _, _, jac = self.chain.pose_and_jacobian(joint_pos)
        wjac = (jac * self.row_weight[:, None])[..., : self.rows, :]
        wtwist = (self.twist(command) * self.row_weight)[..., : self.rows]
        q = joint_pos.to(jac.dtype)[..., self.qpos_index]
        bias = self.posture_gain * (self.posture - q)
        at_upper = q >= self.upper - self.limit_margin
        at_lower = q <= self.lower + self.limit_margin
        free = torch.ones(q.shape, dtype=torch.bool, device=q.device)
        qdot = self._solve(wjac, wtwist, free, bias)
        blocked = (at_upper & (qdot > 0)) | (at_lower & (qdot < 0))
        if blocked.any():
            qdot = torch.where(blocked.any(-1, keepdim=True), self._solve(wjac, wtwist, ~blocked, bias), qdot)
            # The re-solve may turn another joint near its limit towards it: hold that one too.
            qdot = torch.where((at_upper & (qdot > 0)) | (at_lower & (qdot < 0)), 0.0, qdot)
        # One factor for all joints, so the realised twist keeps the command's direction.
        excess = (qdot.abs() / self.max_velocity).amax(-1, keepdim=True).clamp_min(1.0)
        return qdot / excess

    def forward(self, command: torch.Tensor, joint_pos: torch.Tensor, joint_vel: torch.Tensor) -> torch.Tensor:
        """Normalised joint action of a command.

        Args:
            command: normalised effector twist (..., 6), see :mod:`unn_rl.keys`.
            joint_pos: chain joint positions (..., nq).
            joint_vel: chain joint velocities (..., nv); DLS does not need them, they are taken
                for the output module's contract.

        Returns:
            Joint velocities divided by each joint's ``max_velocity``, (..., nv), in [-1, 1],
            in the command's dtype.
        """
        del joint_vel
        action = self.joint_velocity(command, joint_pos) / self.max_velocity
        # Exact already up to rounding of the division; the clamp makes [-1, 1] a guarantee.
        return action.clamp(-1.0, 1.0).to(command.dtype)


def position_only_module(chain: KinematicChain, config: RobotConfig,
                         posture: Sequence[float] | None = None) -> AnalyticOutputModule:
    """The DLS module on the effector's position alone (its turn free), spare joints pulled to ``posture``.

    Args:
        chain: forward kinematics of the limb.
        config: the limb's robot config.
        posture: the joint positions the spare joints lean towards (the task's); None: no pull.
    """
    return AnalyticOutputModule(chain, config, angular_weight=0.0, posture=posture,
                                posture_gain=0.0 if posture is None else POSTURE_GAIN)


def make_analytic_output_module(
    chain: KinematicChain,
    config: RobotConfig,
    limb: str,
    module: AnalyticOutputModule | None = None,
) -> TensorDictModule:
    """The DLS output module of a limb, reading its command and joint state, writing its action.

    Args:
        chain: forward kinematics of the limb (see :class:`AnalyticOutputModule`).
        config: the limb's robot config.
        limb: the limb's name in the key contract.
        module: the DLS module to run (e.g. :func:`position_only_module`); None: the default one.

    Returns:
        A module with in_keys ``[command, joint_pos, joint_vel]`` and out_keys ``[action]`` of ``limb``.
    """
    return TensorDictModule(
        AnalyticOutputModule(chain, config) if module is None else module,
        in_keys=[keys.command(limb), keys.joint_pos(limb), keys.joint_vel(limb)],
        out_keys=[keys.action(limb)],
    )
