"""Config schemas checked before any work: an unknown key or a wrong value fails naming it.

Each config section is a dataclass whose ``__post_init__`` checks its values;
:func:`load_section` merges a Hydra/OmegaConf node onto it and turns every problem into a
:class:`ConfigError` naming the full key (``ppo.lrr``, ``ppo.lr``).
"""
from __future__ import annotations

import dataclasses
import math
import os
from typing import Any, TypeVar

from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException


class ConfigError(ValueError):
    """A config entry with an unknown key or a wrong value; the message names the entry."""


class _FieldError(ValueError):
    """Raised by a schema's checks; :func:`load_section` prefixes the section's name."""

    def __init__(self, field: str, text: str):
        super().__init__(f"{field}: {text}")
        self.field, self.text = field, text


def check_at_least_one(section: Any, names: tuple[str, ...]) -> None:
    """Raises the error of :func:`check_field` for the first of ``names`` below 1 in ``section``."""
    for name in names:
        value = getattr(section, name)
        check_field(value >= 1, name, f"must be >= 1, got {value}")


def check_field(ok: bool, field: str, text: str) -> None:
    """Raises the error :func:`load_section` reports as ``section.field: text`` unless ``ok``."""
    if not ok:
        raise _FieldError(field, text)


@dataclasses.dataclass
class PPOConfig:
    """PPO hyper-parameters and the loop's budget.

    Attributes:
        total_frames: env steps (summed over the batch of simulations) to train for.
        frames_per_batch: env steps per collected batch; a multiple of the env's batch size.
        epochs: passes over each batch.
        minibatch_size: samples per gradient step.
        lr: Adam learning rate (annealed linearly to 0 over the run when ``anneal_lr``).
        anneal_lr: anneal the learning rate.
        gamma: discount.
        lmbda: GAE lambda.
        clip_epsilon: PPO ratio clip.
        entropy_coef: entropy bonus weight.
        critic_coef: value loss weight.
        max_grad_norm: gradient-norm clip over all optimised parameters.
        normalize_advantage: standardise advantages per minibatch.
        critic_hidden: hidden layer sizes of the critic MLP (tanh).
        checkpoint_every: batches between checkpoints (one is also written at the end).
        collector_workers: 0 collects in this process; n >= 1 uses TorchRL's MultiSyncCollector
            with n worker processes, each stepping its own batched env (one large run on more
            cores). frames_per_batch must then be a multiple of n x env.batch_size.
        init_log_std: the log standard deviation the trained networks start from (their
            exploration noise); None keeps each network's own (-0.5 when fresh).
        noise_time_constant_s: the time constant (s) of the trained stage's exploration noise,
            an AR(1) process per simulation with the policy's own per-step distribution
            (:mod:`unn_rl.exploration`); 0 samples white noise, as PPO does by default.
        reward_scale: rewards are multiplied by this before the advantages are computed, so
            the critic learns returns of order one when a task's are in the hundreds (its
            gradient would otherwise dominate the shared gradient-norm clip); the logged
            returns stay in the task's units.
        update_threads: torch's intra-op threads while GAE and the minibatch updates run; the
            collection keeps ``torch_threads``, and 0 keeps it throughout. In a synchronous loop
            the cores that step the physics during collection are idle during the update, so the
            default config sets this to ``env.nthread``. Set it to 0 (or lower ``env.nthread``)
            where several runs share the cores: a thread that waits for a busy core slows the
            update down instead.
    """

    total_frames: int = 1_000_000
    frames_per_batch: int = 4096
    epochs: int = 5
    minibatch_size: int = 512
    lr: float = 3e-4
    anneal_lr: bool = True
    gamma: float = 0.99
    lmbda: float = 0.95
    clip_epsilon: float = 0.2
    entropy_coef: float = 1e-3
    critic_coef: float = 0.5
    max_grad_norm: float = 0.5
    normalize_advantage: bool = True
    critic_hidden: list[int] = dataclasses.field(default_factory=lambda: [64, 64])
    checkpoint_every: int = 10
    collector_workers: int = 0
    init_log_std: float | None = None
    noise_time_constant_s: float = 0.0
    reward_scale: float = 1.0
    update_threads: int = 0

    def __post_init__(self):
        check_at_least_one(self, ("total_frames", "frames_per_batch", "epochs", "minibatch_size", "checkpoint_every"))
        check_field(self.minibatch_size <= self.frames_per_batch, "minibatch_size",
                    f"{self.minibatch_size} is larger than frames_per_batch {self.frames_per_batch}")
        for name in ("lr", "clip_epsilon", "max_grad_norm", "reward_scale"):
            check_field(getattr(self, name) > 0, name, f"must be > 0, got {getattr(self, name)}")
        for name in ("gamma", "lmbda"):
            check_field(0 <= getattr(self, name) <= 1, name, f"must be in [0, 1], got {getattr(self, name)}")
        for name in ("entropy_coef", "critic_coef"):
            check_field(getattr(self, name) >= 0, name, f"must be >= 0, got {getattr(self, name)}")
        check_field(self.collector_workers >= 0, "collector_workers", f"must be >= 0, got {self.collector_workers}")
        check_field(self.noise_time_constant_s >= 0, "noise_time_constant_s",
                    f"must be >= 0 (0: white noise), got {self.noise_time_constant_s}")
        check_field(self.update_threads >= 0, "update_threads", f"must be >= 0, got {self.update_threads}")
        # GaussianMLP clamps its log-std to [-5, 1]: a start outside would not be the start.
        check_field(self.init_log_std is None or -5 <= self.init_log_std <= 1, "init_log_std",
                    f"must be in [-5, 1] or null, got {self.init_log_std}")
        check_field(len(self.critic_hidden) > 0 and all(h >= 1 for h in self.critic_hidden), "critic_hidden",
                    f"needs one or more positive layer sizes, got {list(self.critic_hidden)}")


WANDB_MODES = ("offline", "online", "disabled")


@dataclasses.dataclass
class WandbConfig:
    """Where the wandb run goes.

    Attributes:
        enabled: log to wandb at all.
        mode: ``"offline"`` (files under ``<run_dir>/wandb``, sync later), ``"online"`` or ``"disabled"``.
        project: wandb project.
        entity: wandb entity (team or user), None for the default.
        group: wandb group, e.g. a sweep's name.
        tags: wandb tags.
    """

    enabled: bool = True
    mode: str = "offline"
    project: str = "unn_rl"
    entity: str | None = None
    group: str | None = None
    tags: list[str] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class LoggerConfig:
    """How a run reports.

    Attributes:
        csv: name of the CSV file in the run folder (always written: it is the run's record).
        progress_bar: show a tqdm bar (frames, frames/s, mean return).
        wandb: the wandb settings.
    """

    csv: str = "progress.csv"
    progress_bar: bool = True
    wandb: WandbConfig = dataclasses.field(default_factory=WandbConfig)

    def __post_init__(self):
        check_field(bool(self.csv) and os.path.basename(self.csv) == self.csv, "csv",
                    f"must be a plain file name, got {self.csv!r}")
        # Checked here rather than in WandbConfig, so that the message names the full key.
        check_field(self.wandb.mode in WANDB_MODES, "wandb.mode",
                    f"must be one of {list(WANDB_MODES)}, got {self.wandb.mode!r}")


T = TypeVar("T")


def _non_finite_field(section: Any) -> tuple[str, float] | None:
    """The dotted name and value of the first float field that is NaN or infinite (nested sections included)."""
    for field in dataclasses.fields(section):
        value = getattr(section, field.name)
        if dataclasses.is_dataclass(value):
            inner = _non_finite_field(value)
            if inner is not None:
                return f"{field.name}.{inner[0]}", inner[1]
        elif isinstance(value, float) and not math.isfinite(value):
            return field.name, value
    return None


def load_section(name: str, node: Any, schema: type[T]) -> T:
    """Checks one config section against its dataclass schema and returns it as that dataclass.

    Args:
        name: the section's name in the config (used in error messages, e.g. ``"ppo"``; ``""``
            for top-level keys).
        node: the section (a DictConfig or mapping; None for all defaults).
        schema: a dataclass whose ``__post_init__`` checks the values.

    Raises:
        ConfigError: an unknown key, a value of the wrong type or out of range, naming
            ``name.key`` (e.g. ``ppo.lrr``, ``ppo.lr``).
    """
    try:
        if OmegaConf.is_config(node):  # resolve interpolations while the whole config is in reach
            node = OmegaConf.to_container(node, resolve=True)
        merged = OmegaConf.merge(OmegaConf.structured(schema), node if node is not None else {})
        section = OmegaConf.to_object(merged)
        bad = _non_finite_field(section)
        if bad is not None:
            raise _FieldError(bad[0], f"must be a finite number, got {bad[1]}")
        return section
    except OmegaConfBaseException as exc:
        key = ".".join(part for part in (name, getattr(exc, "full_key", None)) if part)
        raise ConfigError(f"invalid config {key}: {str(exc).splitlines()[0]}") from None
    except _FieldError as exc:
        key = ".".join(part for part in (name, exc.field) if part)
        raise ConfigError(f"invalid config {key}: {exc.text}") from None


@dataclasses.dataclass
class EnvConfig:
    """The ``env`` section: arguments of UNNEnv."""

    batch_size: int = 64
    substeps: int = 4
    nthread: int = 2
    seed: int = 0
    stagger_episodes: bool = True  # the training env's first episodes end at random steps (UNNEnv's stagger)
    actuator_gains: list[float] = dataclasses.field(default_factory=lambda: [1.0, 1.0])  # training env (UNNEnv)
    actuator_lock_probability: float = 0.0  # training env: chance an actuator is held for an episode (UNNEnv)
    body_mass_scales: list[float] = dataclasses.field(default_factory=lambda: [1.0, 1.0])  # training env (UNNEnv)

    def __post_init__(self):
        check_at_least_one(self, ("batch_size", "substeps", "nthread"))
        gains = list(self.actuator_gains)
        check_field(len(gains) == 2 and 0 <= gains[0] <= gains[1], "actuator_gains",
                    f"must be [low, high] with 0 <= low <= high, got {gains}")
        check_field(0 <= self.actuator_lock_probability <= 1, "actuator_lock_probability",
                    f"must be in [0, 1], got {self.actuator_lock_probability}")
        scales = list(self.body_mass_scales)
        check_field(len(scales) == 2 and 0 < scales[0] <= scales[1], "body_mass_scales",
                    f"must be [low, high] with 0 < low <= high, got {scales}")


@dataclasses.dataclass
class EvalConfig:
    """The ``eval`` section."""

    episodes: int = 100
    batch_size: int = 64
    seed: int = 1000
    deterministic: bool = True  # False: the trained stage samples its actions, as in training
    video: bool = True
    video_steps: int = 250
    time_limit: int | None = None  # test episodes' length; None: the task's own time_limit

    def __post_init__(self):
        check_at_least_one(self, ("episodes", "batch_size", "video_steps"))
        check_field(self.time_limit is None or self.time_limit >= 1, "time_limit",
                    f"must be >= 1 or null, got {self.time_limit}")


@dataclasses.dataclass
class RunConfig:
    """The top-level scalars.

    Attributes:
        torch_threads: torch's intra-op threads.
        resume: continue from ``run_dir/checkpoint.pt`` when there is one; a finished run is skipped.
        run_dir: the run folder.
        reevaluate: run a finished run's evaluation again from its final checkpoint, training
            nothing (after the evaluator or the metrics changed).
    """

    torch_threads: int = 1
    resume: bool = True
    run_dir: str = "outputs/run"
    reevaluate: bool = False

    def __post_init__(self):
        check_field(self.torch_threads >= 1, "torch_threads", f"must be >= 1, got {self.torch_threads}")
        check_field(self.resume or not self.reevaluate, "reevaluate", "needs resume=true: it reads the final checkpoint")
