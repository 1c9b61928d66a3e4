"""The task module m_u^T (the UNN): all limbs' effector states and the task observation to one
6-D effector command per limb (paper Fig. 1 and, for several limbs, Fig. 5).

A :class:`~unn_rl.modules.networks.GaussianMLP` with two hidden layers of 128 and 64, tanh (paper
section 4). It knows nothing of joints: its contract holds only effector states, the task
observation and commands, which is what lets it move between robots.
"""
from __future__ import annotations

from collections.abc import Sequence

from unn_rl import keys
from unn_rl.contract import StageContract
from unn_rl.modules.networks import GaussianMLP

TASK_HIDDEN = (128, 64)


def task_in_keys(limbs: Sequence[str]) -> list:
    """The task module's inputs, in order: each limb's effector state, then the task observation."""
    return [keys.effector_state(limb) for limb in limbs] + [keys.TASK_OBS]


def task_contract(limbs: Sequence[str], owner: str, task_obs_dim: int, control_rate: float) -> StageContract:
    """The contract of a task module for the given limbs."""
    return StageContract(
        stage=keys.TASK_STAGE, owner=owner,
        in_keys=tuple((key, (keys.EFFECTOR_STATE_DIM,)) for key in task_in_keys(limbs)[:-1])
        + ((keys.TASK_OBS, (task_obs_dim,)),),
        out_keys=tuple((keys.command(limb), (keys.COMMAND_DIM,)) for limb in limbs),
        control_rate=control_rate,
    )


def make_task_network(n_limbs: int, task_obs_dim: int, command_bound: float = 1.0,
                      command_space: str = "twist", observe_turn: bool = True) -> GaussianMLP:
    """A fresh task network.

    Args:
        n_limbs: effectors it commands.
        task_obs_dim: size of the task observation.
        command_bound: every command component lies in [-command_bound, command_bound] of the
            command encoding's range (:data:`unn_rl.keys.COMMAND_LINEAR_SCALE` m/s and
            :data:`unn_rl.keys.COMMAND_ANGULAR_SCALE` rad/s at 1).
        command_space: ``"twist"`` (the whole 6-D command) or ``"linear"`` (the linear velocity
            only, the angular part zero); see :data:`unn_rl.keys.COMMAND_SPACES`.
        observe_turn: whether it reads each effector state's orientation encoding; False leaves
            those inputs unread.

    Returns:
        The network, its outputs the limbs' commands (in that space) concatenated.
    """
    if command_space not in keys.COMMAND_SPACES:
        raise ValueError(f"unknown command space {command_space!r}; command spaces are {sorted(keys.COMMAND_SPACES)}")
    return GaussianMLP((keys.EFFECTOR_STATE_DIM,) * n_limbs + (task_obs_dim,),
                       keys.COMMAND_SPACES[command_space] * n_limbs, hidden=TASK_HIDDEN, output_bound=command_bound,
                       ignored_inputs=() if observe_turn else _turn_inputs(n_limbs))


def _turn_inputs(n_limbs: int) -> tuple[int, ...]:
    """Where each effector state's orientation encoding sits in a task network's input."""
    turn = range(keys.EFFECTOR_TURN.start, keys.EFFECTOR_TURN.stop)
    return tuple(limb * keys.EFFECTOR_STATE_DIM + k for limb in range(n_limbs) for k in turn)


def observes_turn(network: GaussianMLP, n_limbs: int) -> bool:
    """Whether a task network reads its effectors' orientation encodings (so a stored module keeps it).

    Raises:
        ValueError: it leaves some of them unread, or other inputs: no :func:`make_task_network` made it.
    """
    ignored, turns = network.ignored_inputs, _turn_inputs(n_limbs)
    if ignored not in ((), turns):
        raise ValueError(f"a task network of {n_limbs} effectors leaves inputs {list(ignored)} unread; "
                         f"a task network reads them all or all but the orientation encodings {list(turns)}")
    return not ignored


def command_space_of(network: GaussianMLP, n_limbs: int) -> str:
    """The command space of a task network, read from its output size (so a stored module keeps it).

    Raises:
        ValueError: its output size is no command space's size times ``n_limbs``.
    """
    for space, size in keys.COMMAND_SPACES.items():
        if network.out_dim == size * n_limbs:
            return space
    raise ValueError(
        f"a task network of {network.out_dim} outputs fits no command space for {n_limbs} effectors: it needs "
        + " or ".join(f"{size * n_limbs} ({space})" for space, size in keys.COMMAND_SPACES.items())
    )
