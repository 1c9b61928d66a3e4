"""The TorchRL env of every task: a batch of simulations stepped, observed and rewarded together.

Observation keys follow :mod:`unn_rl.keys`: each limb's ``joint_pos`` / ``joint_vel`` and the
task's ``task_obs``; each limb's ``action`` is an action key. Reward terms and metrics of the step
are reported under ``("info", name)``. Finished simulations are reset alone (TorchRL's partial
``_reset``), each from its own random generator seeded by (seed, index), so simulation ``i``
follows the same trajectory whatever the batch size. A simulation whose state diverges (NaN or
infinite values) is reset and its episode marked truncated; ``("info", "diverged")`` counts it.

With ``stagger=True`` (training), a full reset gives each simulation's first episode a random
share of the time limit, so that later episodes too reach it in different steps: where episodes
end only at the time limit, a batch of a few dozen steps would otherwise hold one and the same
phase of the episode (the approach, the grasp, the lift, ...) for every simulation, and PPO's
critic and policy would be fit to each phase in turn.

Actuator randomisation (training): each episode, every actuator's control is multiplied by a gain
drawn uniformly from ``actuator_gains``, or is zero with probability ``actuator_lock_probability``
(every robot here is velocity-servoed, so a zero control holds the joint). A task module trained so
meets a robot that carries out its commands faster, slower or with fewer joints in every batch, and
cannot rely on one robot's exact response to them. Mass randomisation (training): each episode,
every robot body's mass and rotational inertia is the built robot's times a factor drawn uniformly
from ``body_mass_scales``, so that the same commands move the rest of the system otherwise; a
task's own model-based observations (the biped's centre of mass) keep the built masses, as an
estimator on a real robot would. The draws come after the task's (gains, then masses) from the
same per-simulation generator, so they do not depend on the batch either.

Actions are checked before they reach MuJoCo: a missing key, a wrong shape, a non-floating dtype,
another device or a NaN / infinite value raises :class:`ActionError` naming the key and the
problem; values outside [-1, 1] are clipped and ``("info", "clipped_actions")`` counts them.
"""
from __future__ import annotations

import numpy as np
import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from unn_rl import keys
from unn_rl.envs.limb import Limb
from unn_rl.envs.physics import BatchedPhysics
from unn_rl.envs.tasks.base import Task

INFO = "info"
DIVERGED = "diverged"
CLIPPED = "clipped_actions"


class ActionError(ValueError):
    """An action the env refuses (wrong key, shape, dtype, device, or non-finite values)."""


class UNNEnv(EnvBase):
    """A batched MuJoCo env for one task.

    Args:
        task: the task (with its robots).
        batch_size: number of simulations.
        substeps: physics steps per policy step (control period = substeps * timestep).
        nthread: threads stepping the physics.
        seed: base seed; simulation ``i`` draws from ``numpy.random.default_rng([seed, i])``.
        stagger: on a full reset, start simulation ``i``'s step count at a multiple of the task's
            ``stagger_step`` drawn uniformly from [0, time_limit) by
            ``numpy.random.default_rng([seed, i, 1])``, so its first episode is cut short by that
            many steps (its initial state is unchanged).
        actuator_gains: (low, high): each episode's gain on each actuator's control is drawn
            uniformly from it; (1, 1) leaves the controls as the modules set them.
        actuator_lock_probability: the chance that an actuator's control is zero for an episode.
        body_mass_scales: (low, high): each episode's factor on each robot body's mass and inertia
            is drawn uniformly from it; (1, 1) leaves the robots as built.
    """

    def __init__(self, task: Task, batch_size: int = 16, substeps: int = 4, nthread: int = 2, seed: int = 0,
                 stagger: bool = False, actuator_gains: tuple[float, float] = (1.0, 1.0),
                 actuator_lock_probability: float = 0.0, body_mass_scales: tuple[float, float] = (1.0, 1.0)):
        low, high = actuator_gains
        if not 0 <= low <= high:
            raise ValueError(f"actuator_gains must be (low, high) with 0 <= low <= high, got {tuple(actuator_gains)}")
        if not 0 <= actuator_lock_probability <= 1:
            raise ValueError(f"actuator_lock_probability must be in [0, 1], got {actuator_lock_probability}")
        if not 0 < body_mass_scales[0] <= body_mass_scales[1]:
            raise ValueError(f"body_mass_scales must be (low, high) with 0 < low <= high, got {tuple(body_mass_scales)}")
        super().__init__(batch_size=torch.Size([batch_size]), device="cpu")
        self.task = task
        arena, robots = task.build_arena()
        self.model = arena.compile()
        self.limbs = [Limb.from_model(name, robot, self.model, home_qpos=task.effector_home(name))
                      for name, robot in robots.items()]
        self.physics = BatchedPhysics(self.model, batch_size, substeps=substeps, nthread=nthread)
        task.bind(self.model, self.limbs, batch_size)
        self.control_rate = 1.0 / (substeps * self.model.opt.timestep)
        self.stagger = stagger
        self._step_count = np.zeros(batch_size, dtype=np.int64)
        self._ctrl = np.zeros((batch_size, self.model.nu))
        self.actuator_gains, self.actuator_lock_probability = (float(low), float(high)), float(actuator_lock_probability)
        self.actuator_gain = np.ones((batch_size, self.model.nu))  # this episode's gain of each simulation's actuators
        self.body_mass_scales = tuple(float(v) for v in body_mass_scales)
        self.robot_bodies = np.array([b for b in range(self.model.nbody) if self.model.body_mass[b] > 0 and any(
            self.model.body(b).name.startswith(limb.robot.prefix) for limb in self.limbs)], dtype=np.int64)
        self._make_specs()
        self._set_seed(seed)

    def _make_specs(self) -> None:
        n = self.batch_size
        observation = {}
        action = {}
        for limb in self.limbs:
            observation[limb.name] = Composite(
                {keys.JOINT_POS: Unbounded((*n, limb.nq)), keys.JOINT_VEL: Unbounded((*n, limb.nv))}, shape=n
            )
            action[limb.name] = Composite({keys.ACTION: Bounded(-1.0, 1.0, (*n, limb.action_dim))}, shape=n)
        observation[keys.TASK_OBS] = Unbounded((*n, self.task.task_obs_dim))
        info_names = [*self.task.reward_term_names, *self.task.metric_names, DIVERGED, CLIPPED]
        observation[INFO] = Composite({name: Unbounded((*n, 1)) for name in info_names}, shape=n)
        self.observation_spec = Composite(observation, shape=n)
        self.action_spec = Composite(action, shape=n)
        self.reward_spec = Unbounded((*n, 1))
        flag = Categorical(2, (*n, 1), dtype=torch.bool)
        self.done_spec = Composite({keys.DONE: flag, keys.TERMINATED: flag.clone(), keys.TRUNCATED: flag.clone()}, shape=n)

    @property
    def effectors(self) -> list[Limb]:
        """The limbs that carry an effector: every limb but a mobile base."""
        return [limb for limb in self.limbs if not limb.is_base]

    @property
    def policy_observation_keys(self) -> list:
        """The observation keys a policy reads: every observation but the ``info`` reports."""
        return [k for k in self.observation_spec.keys(True, True) if not (isinstance(k, tuple) and k[0] == INFO)]

    def generator_states(self) -> list[dict]:
        """The state of each simulation's random generator (for checkpoints)."""
        return [rng.bit_generator.state for rng in self._rngs]

    def set_generator_states(self, states: list[dict]) -> None:
        """Restores :meth:`generator_states`, so a resumed run draws new episodes, not the first ones again."""
        if len(states) != len(self._rngs):
            raise ValueError(f"{len(states)} generator states for a batch of {len(self._rngs)} simulations")
        for rng, state in zip(self._rngs, states):
            rng.bit_generator.state = state

    def _set_seed(self, seed: int | None) -> None:
        self._seed = 0 if seed is None else int(seed)
        self._rngs = [np.random.default_rng([self._seed, i]) for i in range(self.batch_size[0])]

    def _observe(self) -> dict:
        qpos, qvel = self.physics.qpos, self.physics.qvel
        out = {
            limb.name: {
                keys.JOINT_POS: torch.tensor(qpos[:, limb.qpos_indices], dtype=torch.float32),
                keys.JOINT_VEL: torch.tensor(qvel[:, limb.dof_indices], dtype=torch.float32),
            }
            for limb in self.limbs
        }
        out[keys.TASK_OBS] = self.task.task_observation(self.physics).to(torch.float32)
        return out

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        partial = tensordict is not None and "_reset" in tensordict.keys()
        ids = np.flatnonzero(tensordict["_reset"].reshape(-1).numpy()) if partial else np.arange(self.batch_size[0])
        self._start_episodes(ids)
        if self.stagger and not partial:
            step = self.task.stagger_step
            slots = max(1, self.task.time_limit // step)
            self._step_count[:] = [np.random.default_rng([self._seed, i, 1]).integers(slots) * step for i in ids]
        out = self._observe()
        zeros = torch.zeros((*self.batch_size, 1))
        out[INFO] = {name: zeros.clone() for name in self.observation_spec[INFO].keys()}
        return TensorDict(out, batch_size=self.batch_size)

    def _start_episodes(self, ids: np.ndarray) -> None:
        if len(ids):
            self.physics.reset(ids)
            self.task.initialize_episodes(self.physics, ids, [self._rngs[i] for i in ids])
            self._step_count[ids] = 0
            if self.randomizes_actuators:
                self._draw_actuator_gains(ids)
            if self.randomizes_masses:
                self._draw_body_masses(ids)

    @property
    def randomizes_actuators(self) -> bool:
        """Whether episodes draw actuator gains (see the module docstring)."""
        return self.actuator_gains != (1.0, 1.0) or self.actuator_lock_probability > 0

    @property
    def randomizes_masses(self) -> bool:
        """Whether episodes draw the robots' body masses (see the module docstring)."""
        return self.body_mass_scales != (1.0, 1.0)

    def _draw_actuator_gains(self, ids: np.ndarray) -> None:
        nu = self.model.nu
        for i in ids:
            rng = self._rngs[i]
            gain = rng.uniform(*self.actuator_gains, nu)
            gain[rng.random(nu) < self.actuator_lock_probability] = 0.0
            self.actuator_gain[i] = gain

    def _draw_body_masses(self, ids: np.ndarray) -> None:
        for i in ids:
            scale = self._rngs[i].uniform(*self.body_mass_scales, len(self.robot_bodies))
            self.physics.scale_body_masses(i, self.robot_bodies, scale)

    def _checked_action(self, tensordict: TensorDictBase, limb: Limb) -> np.ndarray:
        key = keys.action(limb.name)
        where = f"action {'/'.join(key)!r} of env {self.task.name!r}"
        action = tensordict.get(key, None)
        if action is None:
            raise ActionError(f"{where} is missing; the env's action keys are {self.action_keys}")
        if not isinstance(action, torch.Tensor):
            raise ActionError(f"{where} must be a torch.Tensor, got {type(action).__name__}")
        expected = (*self.batch_size, limb.action_dim)
        if tuple(action.shape) != expected:
            raise ActionError(f"{where} has shape {list(action.shape)}, expected {list(expected)}")
        if not action.dtype.is_floating_point:
            raise ActionError(f"{where} has dtype {action.dtype}, expected a floating dtype")
        if action.device != self.device:
            raise ActionError(f"{where} is on {action.device}, the env runs on {self.device}")
        action = action.detach().numpy().astype(np.float64)
        if not np.isfinite(action).all():
            bad = np.argwhere(~np.isfinite(action))[0]
            raise ActionError(f"{where} holds a non-finite value at simulation {bad[0]}, entry {bad[1]}")
        return action

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        qpos = self.physics.qpos
        clipped = np.zeros(self.batch_size[0])
        for limb in self.limbs:
            action = self._checked_action(tensordict, limb)
            clipped += (np.abs(action) > 1.0).sum(axis=1)
            self._ctrl[:, limb.actuator_indices] = limb.ctrl(np.clip(action, -1.0, 1.0), qpos[:, limb.qpos_indices])
        if self.randomizes_actuators:
            self._ctrl *= self.actuator_gain
        sensordata = self.physics.step(self._ctrl)
        self._step_count += 1
        self.task.after_step(self.physics, sensordata)
        diverged = self.physics.diverged()
        if diverged.any():
            # Keep the batch going: observe a fresh start where a simulation blew up.
            self._start_episodes(np.flatnonzero(diverged))
        terms = self.task.reward_terms(self.physics, sensordata)
        metrics = self.task.metrics(self.physics, sensordata)
        reward = self.task.reward(terms)
        terminated = self.task.terminated(self.physics) & ~diverged
        truncated = (self._step_count >= self.task.time_limit) | diverged
        reward = torch.where(torch.from_numpy(diverged), torch.zeros_like(reward), reward)
        out = self._observe()
        out[INFO] = {name: value.reshape(-1, 1).to(torch.float32) for name, value in {**terms, **metrics}.items()}
        out[INFO][DIVERGED] = torch.from_numpy(diverged).reshape(-1, 1).to(torch.float32)
        out[INFO][CLIPPED] = torch.from_numpy(clipped).reshape(-1, 1).to(torch.float32)
        out["reward"] = reward.reshape(-1, 1).to(torch.float32)
        out[keys.TERMINATED] = torch.from_numpy(terminated).reshape(-1, 1)
        out[keys.TRUNCATED] = torch.from_numpy(truncated).reshape(-1, 1)
        out[keys.DONE] = out[keys.TERMINATED] | out[keys.TRUNCATED]
        return TensorDict(out, batch_size=self.batch_size)

    def close(self, *, raise_if_closed: bool = True) -> None:
        """Stops the physics thread pool."""
        self.physics.close()
        super().close(raise_if_closed=raise_if_closed)
