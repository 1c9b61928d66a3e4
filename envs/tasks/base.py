"""The task interface: an arena, episode start, task observation, reward terms and termination.

As in dm_control's suite, the physics (here a :class:`~unn_rl.envs.physics.BatchedPhysics`) holds
the state and its named queries, and a task holds what makes an episode: how it starts, what the
task part of the observation is, the reward and when it ends. Everything works on the whole batch
at once; reward terms are named and weighted by config (MuJoCo Playground's style), and every term
is reported so it can be logged.
"""
from __future__ import annotations

import abc
import math
from collections.abc import Mapping

import mujoco
import numpy as np
import torch

from unn_rl.envs.arena import AttachedRobot
from unn_rl.envs.limb import Limb
from unn_rl.envs.physics import BatchedPhysics
from unn_rl.envs.robot_config import RobotConfig


class TaskInterfaceError(ValueError):
    """A robot that does not fit a task's interface (e.g. a leg on an arm task)."""


class Task(abc.ABC):
    """Base class of every task.

    Args:
        robots: limb name to robot config, one per limb the task needs (see ``limb_kinds``).
        reward_weights: weight of each named reward term; the reward is their weighted sum.
        time_limit: episode length in policy steps.
    """

    name: str = "task"
    #: limb name -> robot kinds that fit there.
    limb_kinds: Mapping[str, tuple[str, ...]] = {}
    #: the limbs a config fills when it names no limbs of its own.
    default_limbs: tuple[str, ...] = ()
    #: size of the task observation s^T.
    task_obs_dim: int = 0
    #: names of the reward terms, in order.
    reward_term_names: tuple[str, ...] = ()
    #: names of the per-step evaluation metrics (summed over an episode).
    metric_names: tuple[str, ...] = ()
    #: the body a rollout video's camera follows, for robots that travel; a fixed camera when None.
    camera_body: str | None = None
    #: the training env's staggered first episodes are cut short by a multiple of this many steps,
    #: so simulations whose episodes end at the time limit reset together, in groups: for tasks
    #: whose resets cost about the same whatever the number of simulations reset.
    stagger_step: int = 1
    #: whether the env's episodes are training episodes (:func:`unn_rl.experiment.make_env` sets it):
    #: a task may start some of those in a later phase of the task, to practise it; test episodes
    #: always start from the beginning.
    training: bool = False

    def __init__(self, robots: Mapping[str, RobotConfig], reward_weights: Mapping[str, float], time_limit: int):
        if set(robots) != set(self.limb_kinds):
            raise TaskInterfaceError(
                f"task {self.name!r} needs limbs {sorted(self.limb_kinds)}, got {sorted(robots)}"
            )
        for limb, config in robots.items():
            if config.kind not in self.limb_kinds[limb]:
                raise TaskInterfaceError(
                    f"task {self.name!r}: robot {config.name!r} is a {config.kind}, but limb {limb!r} takes "
                    f"{' or '.join(self.limb_kinds[limb])} robots"
                )
        unknown = set(reward_weights) - set(self.reward_term_names)
        if unknown:
            raise TaskInterfaceError(
                f"task {self.name!r}: unknown reward term(s) {sorted(unknown)}; terms are {self.reward_term_names}"
            )
        weights = {k: float(reward_weights.get(k, 0.0)) for k in self.reward_term_names}
        bad = [k for k, w in weights.items() if not math.isfinite(w)]
        if bad:
            raise ValueError(f"reward_weights.{bad[0]} must be a finite number, got {weights[bad[0]]}")
        whole = isinstance(time_limit, int) or (isinstance(time_limit, float) and time_limit.is_integer())
        if isinstance(time_limit, bool) or not whole or time_limit < 1:
            raise ValueError(f"time_limit must be a whole number of policy steps >= 1, got {time_limit!r}")
        self.robots = dict(robots)
        self.reward_weights = weights
        self.time_limit = int(time_limit)
        self.limbs: list[Limb] = []
        # Limb name to the joint positions its robot modules lean towards; filled by the tasks that have them.
        self.postures: dict[str, np.ndarray] = {}

    @abc.abstractmethod
    def build_arena(self) -> tuple[mujoco.MjSpec, dict[str, AttachedRobot]]:
        """The arena with the task's objects and every limb's robot attached."""

    def effector_home(self, limb: str) -> np.ndarray | None:
        """The joint positions of ``limb`` at which its effector's orientation encoding is zero.

        None (the default) keeps the robot's built posture, ``qpos0``. A task whose effectors meet
        it in another posture names that one, so that robots of different bodies report the same
        physical orientation alike (a leg's stance, where its sole lies level).

        Args:
            limb: the limb's name.

        Returns:
            One position per joint coordinate of the limb's robot, or None.
        """
        return None

    def posture(self, limb: str) -> np.ndarray | None:
        """The joint positions the robot modules of ``limb`` lean towards in this task, or None.

        Args:
            limb: the limb's name.

        Returns:
            One position per joint of the limb's robot (a leg's knee-back fold), from
            ``postures``, or None where the task gives the limb none.
        """
        return self.postures.get(limb)

    def bind(self, model: mujoco.MjModel, limbs: list[Limb], batch_size: int) -> None:
        """Called once the arena is compiled: look up names, allocate per-batch buffers."""
        self.model, self.limbs, self.batch_size = model, limbs, batch_size

    @abc.abstractmethod
    def initialize_episodes(self, physics: BatchedPhysics, ids: np.ndarray, rngs: list[np.random.Generator]) -> None:
        """Starts new episodes in simulations ``ids``, drawing from their own generators ``rngs``."""

    def after_step(self, physics: BatchedPhysics, sensordata: np.ndarray) -> None:  # noqa: B027 (optional hook)
        """Updates the task's own state from a step's sensor readings (e.g. grasps), before anything is read.

        Args:
            physics: the batch, after the step.
            sensordata: sensor readings of every substep, (batch, substeps, nsensordata).
        """

    @abc.abstractmethod
    def task_observation(self, physics: BatchedPhysics) -> torch.Tensor:
        """The task observation s^T of every simulation, (batch, task_obs_dim)."""

    @abc.abstractmethod
    def reward_terms(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        """Every reward term of every simulation after a step, each (batch,)."""

    def metrics(self, physics: BatchedPhysics, sensordata: np.ndarray) -> dict[str, torch.Tensor]:
        """Per-step evaluation metrics, each (batch,)."""
        return {}

    def terminated(self, physics: BatchedPhysics) -> np.ndarray:
        """Which simulations reached a terminal state, (batch,) bool."""
        return np.zeros(physics.batch_size, dtype=bool)

    def reward(self, terms: dict[str, torch.Tensor]) -> torch.Tensor:
        """The weighted sum of the reward terms."""
        return sum(self.reward_weights[name] * value for name, value in terms.items())
