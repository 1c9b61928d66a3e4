"""The vanilla PPO baseline: one MLP, three hidden layers of 128, tanh (paper section 4), from
the full observation (every limb's joint state and the task observation) to every limb's action.
"""
from __future__ import annotations

from collections.abc import Sequence

from unn_rl import keys
from unn_rl.modules.networks import GaussianMLP

VANILLA_HIDDEN = (128, 128, 128)


def vanilla_in_keys(limbs: Sequence[str]) -> list:
    """The baseline's inputs, in order."""
    return [k for limb in limbs for k in (keys.joint_pos(limb), keys.joint_vel(limb))] + [keys.TASK_OBS]


def make_vanilla_network(joint_dims: Sequence[tuple[int, int]], task_obs_dim: int, action_dim: int) -> GaussianMLP:
    """A fresh baseline network.

    Args:
        joint_dims: (nq, nv) of each limb, in limb order.
        task_obs_dim: size of the task observation.
        action_dim: total action size over all limbs.
    """
    in_dims = tuple(d for nq, nv in joint_dims for d in (nq, nv)) + (task_obs_dim,)
    return GaussianMLP(in_dims, action_dim, hidden=VANILLA_HIDDEN)
