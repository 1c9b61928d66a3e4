"""Batched rotation helpers in torch (matrices act on column vectors; quaternions are w, x, y, z)."""
from __future__ import annotations

import torch


def skew(v: torch.Tensor) -> torch.Tensor:
    """The cross-product matrix [v]x of vectors of shape (..., 3)."""
    x, y, z = v.unbind(-1)
    zero = torch.zeros_like(x)
    return torch.stack([zero, -z, y, z, zero, -x, -y, x, zero], dim=-1).reshape(*v.shape[:-1], 3, 3)


def axis_angle_to_matrix(axis: torch.Tensor, angle: torch.Tensor) -> torch.Tensor:
    """Rodrigues' formula.

    Args:
        axis: unit axes of shape (3,) or (..., 3).
        angle: angles in radians of shape (...).

    Returns:
        Rotation matrices of shape (..., 3, 3).
    """
    k = skew(axis.expand(*angle.shape, 3))
    s, c = torch.sin(angle)[..., None, None], torch.cos(angle)[..., None, None]
    eye = torch.eye(3, dtype=angle.dtype, device=angle.device)
    return eye + s * k + (1 - c) * (k @ k)


def quat_to_matrix(q: torch.Tensor) -> torch.Tensor:
    """Rotation matrices (..., 3, 3) from quaternions (..., 4), normalising them first."""
    q = q / q.norm(dim=-1, keepdim=True)
    w, x, y, z = q.unbind(-1)
    return torch.stack(
        [
            1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
            2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
            2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y),
        ],
        dim=-1,
    ).reshape(*q.shape[:-1], 3, 3)


def matrix_to_quat(r: torch.Tensor) -> torch.Tensor:
    """Unit quaternions (..., 4) with w >= 0 from rotation matrices (..., 3, 3).

    Each of the four candidate formulas is exact where its pivot is largest; picking that one per
    element (Shepperd's method) keeps the result accurate and differentiable everywhere.
    """
    m00, m01, m02 = r[..., 0, 0], r[..., 0, 1], r[..., 0, 2]
    m10, m11, m12 = r[..., 1, 0], r[..., 1, 1], r[..., 1, 2]
    m20, m21, m22 = r[..., 2, 0], r[..., 2, 1], r[..., 2, 2]
    pivots = torch.stack(
        [1 + m00 + m11 + m22, 1 + m00 - m11 - m22, 1 - m00 + m11 - m22, 1 - m00 - m11 + m22], dim=-1
    )
    root = 2 * torch.sqrt(pivots.clamp_min(1e-12))
    candidates = torch.stack(
        [
            torch.stack([root[..., 0] / 4, (m21 - m12) / root[..., 0], (m02 - m20) / root[..., 0], (m10 - m01) / root[..., 0]], -1),
            torch.stack([(m21 - m12) / root[..., 1], root[..., 1] / 4, (m01 + m10) / root[..., 1], (m02 + m20) / root[..., 1]], -1),
            torch.stack([(m02 - m20) / root[..., 2], (m01 + m10) / root[..., 2], root[..., 2] / 4, (m12 + m21) / root[..., 2]], -1),
            torch.stack([(m10 - m01) / root[..., 3], (m02 + m20) / root[..., 3], (m12 + m21) / root[..., 3], root[..., 3] / 4], -1),
        ],
        dim=-2,
    )
    best = pivots.argmax(dim=-1)
    q = torch.gather(candidates, -2, best[..., None, None].expand(*best.shape, 1, 4)).squeeze(-2)
    q = q / q.norm(dim=-1, keepdim=True)
    return q * torch.where(q[..., :1] < 0, -1.0, 1.0).to(q.dtype)


def quat_to_rotvec(q: torch.Tensor) -> torch.Tensor:
    """Rotation vectors (axis times angle in [0, pi]) of quaternions (..., 4)."""
    q = q * torch.where(q[..., :1] < 0, -1.0, 1.0).to(q.dtype)
    w, v = q[..., :1], q[..., 1:]
    n = v.norm(dim=-1, keepdim=True)
    small = n < 1e-7
    safe_n = torch.where(small, torch.ones_like(n), n)
    # angle / sin(angle / 2), with its limit 2 / w near the identity.
    scale = torch.where(small, 2.0 / w, 2.0 * torch.atan2(n, w) / safe_n)
    return scale * v


def matrix_to_rotvec(r: torch.Tensor) -> torch.Tensor:
    """Rotation vectors (..., 3) of rotation matrices (..., 3, 3)."""
    return quat_to_rotvec(matrix_to_quat(r))


def rotvec_to_matrix(rotvec: torch.Tensor) -> torch.Tensor:
    """Rotation matrices (..., 3, 3) of rotation vectors (..., 3)."""
    angle = rotvec.norm(dim=-1)
    safe = torch.where(angle < 1e-9, torch.ones_like(angle), angle)
    axis = torch.where((angle < 1e-9)[..., None], torch.zeros_like(rotvec), rotvec / safe[..., None])
    return axis_angle_to_matrix(axis, angle)
