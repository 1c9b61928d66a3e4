"""Batched inverse kinematics: damped least squares with a null-space posture bias.

Used by the Reacher primitive to get the reference configuration q_r of paper Eq. 6. The posture
term pulls the solution, inside the Jacobian's null space, towards a preferred configuration
(elbow up, knee back...): the bias that gives a robot module its character. We solve it ourselves
because ``mink`` 1.3.0 stalled far from reachable targets with mujoco 4.0.1 (checked here), and
a batched torch solver on our own FK serves every robot at once.
"""
from __future__ import annotations

import mujoco
import numpy as np
import torch

from unn_rl.modules.kinematics import KinematicChain
from unn_rl.modules.rotations import matrix_to_rotvec


def solve_ik(
    chain: KinematicChain,
    target_pos: torch.Tensor,
    target_rot: torch.Tensor,
    q_init: torch.Tensor,
    posture: torch.Tensor,
    lower: torch.Tensor,
    upper: torch.Tensor,
    iterations: int = 60,
    damping: float = 0.05,
    orientation_weight: float = 0.3,
    posture_gain: float = 0.2,
) -> torch.Tensor:
    """Joint positions reaching a target pose, biased towards a posture.

    Args:
        chain: the limb's kinematic chain (hinge and slide joints).
        target_pos: (batch, 3) target positions.
        target_rot: (batch, 3, 3) target orientations.
        q_init: (batch, nq) starting joint positions.
        posture: (nq,) or (batch, nq) preferred joint positions.
        lower: (nq,) lower joint limits.
        upper: (nq,) upper joint limits.
        iterations: solver iterations.
        damping: DLS damping.
        orientation_weight: weight of the orientation error against the position error (m/rad).
        posture_gain: step towards the posture per iteration, inside the null space.

    Returns:
        (batch, nq) joint positions within the limits.
    """
    q = q_init.clone()
    weights = torch.tensor([1.0] * 3 + [orientation_weight] * 3, dtype=q.dtype)
    eye6 = torch.eye(6, dtype=q.dtype)
    eye_n = torch.eye(q.shape[-1], dtype=q.dtype)
    for _ in range(iterations):
        pos, rot, jac = chain.pose_and_jacobian(q)
        error = torch.cat([target_pos - pos, matrix_to_rotvec(target_rot @ rot.transpose(-1, -2))], dim=-1)
        jw = jac * weights[:, None]
        jjt = jw @ jw.transpose(-1, -2) + damping**2 * eye6
        pinv = jw.transpose(-1, -2) @ torch.linalg.inv(jjt)
        dq = torch.einsum("bij,bj->bi", pinv, error * weights)
        null = eye_n - pinv @ jw
        dq = dq + torch.einsum("bij,bj->bi", null, posture_gain * (posture - q))
        q = torch.minimum(torch.maximum(q + dq, lower), upper)
    return q


def solve_ready_pose(
    model: mujoco.MjModel, chain: KinematicChain, target: np.ndarray, orientation_weight: float = 0.0,
    tolerance: float = 0.01,
) -> np.ndarray:
    """The joint positions that put a chain's effector at a task's start point, solved from home.

    The position is solved first; then, when ``orientation_weight`` is positive, the effector's
    home orientation is sought from there with that weight, or a third or a tenth of it, the
    first that keeps the position within ``tolerance`` (an arm with few DoF may only reach the
    point tilted, and then starts tilted).

    Args:
        model: the compiled model (home positions and joint limits).
        chain: the limb's chain (float64), in the frame ``target`` is given in.
        target: (3,) the effector's start position (m).
        orientation_weight: weight of keeping the effector's home orientation (m/rad).
        tolerance: the largest position error accepted (m).

    Returns:
        (nq,) joint positions.

    Raises:
        ValueError: the point is out of the chain's reach, naming the point and the error.
    """
    home = np.asarray(model.qpos0[chain.qpos_indices.numpy()], dtype=np.float64)
    joints = [model.joint(name).id for name in chain.joint_names]
    lower, upper = (torch.from_numpy(model.jnt_range[joints, k].copy()) for k in (0, 1))
    q = torch.from_numpy(home)[None]
    _, home_rot = chain(q)
    goal = torch.as_tensor(target, dtype=torch.float64)[None]

    def error(solution):
        return float((chain(solution)[0] - goal).norm())

    ready = solve_ik(chain, goal, home_rot, q, q[0], lower, upper, iterations=200, orientation_weight=0.0)
    if error(ready) > tolerance:
        raise ValueError(f"start point {list(np.asarray(target).tolist())} is out of reach of the chain to "
                         f"{chain.tip_site!r} ({error(ready):.3f} m off); choose one nearer its base")
    for weight in (orientation_weight, orientation_weight / 3, orientation_weight / 10) if orientation_weight > 0 else ():
        level = solve_ik(chain, goal, home_rot, ready, ready[0], lower, upper, iterations=300,
                         orientation_weight=weight, posture_gain=0.0)
        if error(level) <= tolerance:
            return level[0].numpy()
    return ready[0].numpy()


def limb_start_pose(model: mujoco.MjModel, limb, chain: KinematicChain, target: np.ndarray,
                    orientation_weight: float = 0.0) -> np.ndarray:
    """A limb's start joint positions for a task's ready point (see :func:`solve_ready_pose`).

    A virtual effector or a mobile base is placed rather than posed (attached at its start), so it
    starts at home.

    Args:
        model: the compiled model.
        limb: the env's :class:`~unn_rl.envs.limb.Limb`.
        chain: its chain (float64), in the frame ``target`` is given in.
        target: (3,) the effector's start position (m).
        orientation_weight: see :func:`solve_ready_pose`.

    Raises:
        ValueError: the point is out of reach, naming the limb and its robot.
    """
    if limb.is_virtual or limb.is_base:
        return np.asarray(model.qpos0[limb.qpos_indices], dtype=np.float64)
    try:
        return solve_ready_pose(model, chain, target, orientation_weight=orientation_weight)
    except ValueError as exc:
        raise ValueError(f"ready point of limb {limb.name!r} (robot {limb.robot.config.name!r}): {exc}") from None
