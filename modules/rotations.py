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


# matrix_to_quat's tables: the flattened matrix times _PIVOT_AND_PAIRS gives the four pivots
# 1 +- m00 +- m11 +- m22 (less the constant 1) and the six sums/differences of off-diagonal pairs;
# _CANDIDATES arranges those ten numbers into the four unnormalised quaternion candidates.
_PIVOT_AND_PAIRS = torch.tensor([
    # t0  t1  t2  t3 m21-m12 m02-m20 m10-m01 m01+m10 m02+m20 m12+m21
    [1, 1, -1, -1, 0, 0, 0, 0, 0, 0],    # m00
    [0, 0, 0, 0, 0, 0, -1, 1, 0, 0],     # m01
    [0, 0, 0, 0, 0, 1, 0, 0, 1, 0],      # m02
    [0, 0, 0, 0, 0, 0, 1, 1, 0, 0],      # m10
    [1, -1, 1, -1, 0, 0, 0, 0, 0, 0],    # m11
    [0, 0, 0, 0, -1, 0, 0, 0, 0, 1],     # m12
    [0, 0, 0, 0, 0, -1, 0, 0, 1, 0],     # m20
    [0, 0, 0, 0, 1, 0, 0, 0, 0, 1],      # m21
    [1, -1, -1, 1, 0, 0, 0, 0, 0, 0],    # m22
], dtype=torch.float64)
_CANDIDATES = torch.tensor([[0, 4, 5, 6], [4, 1, 7, 8], [5, 7, 2, 9], [6, 8, 9, 3]])


def matrix_to_quat(r: torch.Tensor) -> torch.Tensor:
    """Unit quaternions (..., 4) with w >= 0 from rotation matrices (..., 3, 3).

    Each of the four candidate formulas is exact where its pivot is largest; picking that one per
    element (Shepperd's method) keeps the result accurate and differentiable everywhere.
    """
    terms = r.reshape(*r.shape[:-2], 9) @ _PIVOT_AND_PAIRS.to(r.dtype)
    terms = torch.cat([terms[..., :4] + 1, terms[..., 4:]], dim=-1)
    best = terms[..., :4].argmax(dim=-1, keepdim=True)
    rows = _CANDIDATES.to(r.device)[best.squeeze(-1)]  # (..., 4) indices of the chosen candidate
    q = torch.gather(terms, -1, rows)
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
