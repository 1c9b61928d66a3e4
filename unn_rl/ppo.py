"""PPO on TorchRL's own parts: critic, loss, advantage, a resumable training loop, logging, evaluation.

The actor is any pipeline of :mod:`unn_rl.pipeline` with one trained stage; PPO reads that stage's
sample and log-probability (:func:`~unn_rl.pipeline.ppo_keys`). The loop is TorchRL's
:class:`~torchrl.collectors.Collector` over the batched :class:`~unn_rl.envs.unn_env.UNNEnv`,
:class:`~torchrl.objectives.value.GAE` and :class:`~torchrl.objectives.ClipPPOLoss`, minibatches
from a TorchRL replay buffer, and Adam on the trainable parameters only.

A run lives in one folder (:mod:`unn_rl.checkpoint`, :mod:`unn_rl.run_logging`)::

    checkpoint.pt   actor, critic, optimiser, frame count, RNG states, logger state (atomic writes)
    progress.csv    one row per batch: frames, frames/s, episode return, every info mean, losses
    wandb/          the wandb run (offline unless the logger config says otherwise)

Started again on the same folder it resumes from the checkpoint; the CSV then holds every logged
batch exactly once. The simulations' states are not checkpointed: a resumed run starts new
episodes, so its first batches' episode means count only the episodes that end early (a dip in
the return curve at the resume that is not a loss of skill). A task module may train on several
bodies at once (:class:`CoBody`): one collector per body, each batch split evenly between them,
one critic on the task module's inputs.
"""
from __future__ import annotations

import collections
import contextlib
import dataclasses
import math
import os
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any

import torch
from tensordict import TensorDictBase
from tensordict.nn import (
    ProbabilisticTensorDictModule,
    ProbabilisticTensorDictSequential,
    TensorDictModule,
    TensorDictSequential,
)
from torchrl.collectors import Collector, MultiSyncCollector
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
from torchrl.data.replay_buffers.samplers import SamplerWithoutReplacement
from torchrl.envs import EnvBase
from torchrl.modules import MLP, ValueOperator
from torchrl.objectives import ClipPPOLoss
from torchrl.objectives.value import GAE

from unn_rl import keys
from unn_rl.atomic import remove_stale_temporaries
from unn_rl.checkpoint import (
    CHECKPOINT,
    CHECKPOINT_FORMAT,
    CHECKPOINT_VERSION,
    get_rng_states,
    load_latest_checkpoint,
    save_checkpoint,
    set_rng_states,
)
from unn_rl.config import ConfigError, PPOConfig
from unn_rl.envs.unn_env import INFO
from unn_rl.evaluation import mean_or_nan
from unn_rl.exploration import CorrelatedSample, noise_correlation
from unn_rl.modules.task_module import task_in_keys
from unn_rl.modules.vanilla import vanilla_in_keys
from unn_rl.pipeline import ppo_keys
from unn_rl.run_logging import RunLogger

LOSS_FIGURES = ("loss_objective", "loss_critic", "loss_entropy", "entropy", "kl_approx", "clip_fraction",
                "explained_variance")


def observation_keys(env: EnvBase) -> list:
    """The full observation, in order: every limb's joint_pos and joint_vel, then the task observation.

    The limbs are read from the env's action keys ``(limb, "action")``.
    """
    limbs = [key[0] for key in env.action_keys]
    return vanilla_in_keys(limbs)


def make_value_network(env: EnvBase, hidden: Sequence[int] = (64, 64)) -> ValueOperator:
    """The critic: a tanh MLP over the full observation, writing ``"state_value"``.

    Args:
        env: the env; the input size is read from its observation spec.
        hidden: hidden layer sizes.
    """
    in_keys = observation_keys(env)
    return _tanh_value_operator(in_keys, sum(env.observation_spec[key].shape[-1] for key in in_keys), hidden)


def _tanh_value_operator(in_keys: list, in_dim: int, hidden: Sequence[int]) -> ValueOperator:
    # torchrl's MLP concatenates its inputs along the last dimension.
    mlp = MLP(in_features=in_dim, out_features=1, num_cells=list(hidden), activation_class=torch.nn.Tanh)
    return ValueOperator(mlp, in_keys=in_keys)


def make_task_value_network(env: EnvBase, hidden: Sequence[int] = (64, 64)) -> ValueOperator:
    """A robot-agnostic critic: a tanh MLP over the task module's inputs, writing ``"state_value"``.

    It reads what every body gives the task module (each limb's effector state and the task
    observation), so one critic serves a task module trained on several bodies at once
    (:class:`CoBody`); joint states differ in size from robot to robot.

    Args:
        env: the env; its limbs are read from its action keys, the task observation's size from
            its observation spec.
        hidden: hidden layer sizes.
    """
    limbs = [key[0] for key in env.action_keys]
    in_dim = keys.EFFECTOR_STATE_DIM * len(limbs) + env.observation_spec[keys.TASK_OBS].shape[-1]
    return _tanh_value_operator(task_in_keys(limbs), in_dim, hidden)


@dataclasses.dataclass
class CoBody:
    """Another body the trained task module runs on while it trains (co-training).

    Each batch then holds an equal share of frames from the run's own env and from every co-body's;
    PPO updates the one task module on all of them.

    Attributes:
        env: the co-body's batched env (its robots on the task's limbs).
        actor: the pipeline over its robot modules, sharing the trained task network.
        batch_transform: applied to its batches as ``train``'s own is to the run's env's.
    """

    env: EnvBase
    actor: ProbabilisticTensorDictSequential
    batch_transform: Callable[[TensorDictBase], TensorDictBase] | None = None


def _distribution_index(modules: Sequence) -> int:
    """Where the trained stage's distribution (the pipeline's last probabilistic module) is."""
    return max(i for i, module in enumerate(modules) if isinstance(module, ProbabilisticTensorDictModule))


def _first_trained_index(modules: Sequence) -> int:
    """Where the first module with trainable parameters is."""
    return next(i for i, module in enumerate(modules) if any(p.requires_grad for p in module.parameters()))


def loss_actor(actor: ProbabilisticTensorDictSequential) -> ProbabilisticTensorDictSequential:
    """The span of the pipeline that PPO's loss runs, sharing its modules and parameters.

    It runs from the first module with trainable parameters to the trained stage's sample. The
    modules after the sample (its router, the frozen stages downstream) do not change the sample's
    distribution: left in, tensordict treats the pipeline as a composite distribution and runs all
    of it, the output modules' DLS prior included, on every minibatch. The frozen modules before
    it (the input modules' forward kinematics, a frozen task module) gave the same outputs when
    the batch was collected: :func:`collection_policy` keeps those outputs in the batch.
    """
    modules = list(actor.module)
    return ProbabilisticTensorDictSequential(*modules[_first_trained_index(modules): _distribution_index(modules) + 1])


def body_critic(actor: ProbabilisticTensorDictSequential, critic: TensorDictModule) -> TensorDictSequential:
    """``critic`` behind the actor's frozen modules before its trained stage, for GAE on one body.

    GAE values the next states too, whose effector states the collector never computed: this runs
    the body's own input modules on them first.

    Args:
        actor: the body's pipeline, with a trained stage.
        critic: a critic on the task module's inputs (:func:`make_task_value_network`).

    Returns:
        A module that values the body's joint states and task observation.
    """
    modules = list(actor.module)
    return TensorDictSequential(*modules[:_first_trained_index(modules)], critic)


def collection_policy(actor: ProbabilisticTensorDictSequential, correlation: float = 0.0
                      ) -> ProbabilisticTensorDictSequential:
    """The actor as the collector runs it.

    It also keeps in its output what :func:`loss_actor` reads from the frozen modules before the
    trained stage, and with ``correlation`` > 0 its trained stage samples noise correlated in
    time (:class:`~unn_rl.exploration.CorrelatedSample`, right after the stage's distribution).

    Args:
        actor: the pipeline with a trained stage.
        correlation: the AR(1) coefficient of the exploration noise between steps; 0: white.
    """
    modules = list(actor.module)
    written = [key for module in modules for key in module.out_keys]
    kept = [key for key in loss_actor(actor).in_keys if key in written and key not in actor.out_keys]
    if not kept and not correlation:
        return actor
    if correlation:
        last = _distribution_index(modules)
        modules.insert(last + 1, CorrelatedSample(modules[last], correlation))
    return ProbabilisticTensorDictSequential(*modules, selected_out_keys=[*actor.out_keys, *kept])


def make_loss(actor: ProbabilisticTensorDictSequential, critic: TensorDictModule, stage: str, cfg: PPOConfig
              ) -> tuple[ClipPPOLoss, GAE]:
    """ClipPPOLoss on the trained stage's sample and log-prob, and the GAE that feeds it.

    Args:
        actor: the pipeline with ``stage`` trained; the loss runs the span :func:`loss_actor`
            gives, on batches collected with :func:`collection_policy`.
        critic: the value network (:func:`make_value_network`).
        stage: the trained stage (its :func:`~unn_rl.pipeline.ppo_keys` are the action pair).
        cfg: clip, entropy and critic coefficients, gamma and lambda.

    Returns:
        The loss module and the advantage module.
    """
    loss = ClipPPOLoss(loss_actor(actor), critic, clip_epsilon=cfg.clip_epsilon, entropy_coeff=cfg.entropy_coef,
                       critic_coeff=cfg.critic_coef, loss_critic_type="l2",
                       normalize_advantage=cfg.normalize_advantage)
    action, log_prob = ppo_keys(stage)
    loss.set_keys(action=action, sample_log_prob=log_prob)
    return loss, make_advantage(critic, cfg)


def make_advantage(critic: TensorDictModule, cfg: PPOConfig) -> GAE:
    """TorchRL's GAE with ``cfg``'s gamma and lambda.

    Args:
        critic: the module that values the states (and the next states) of a batch.
        cfg: gamma and lambda.

    Returns:
        The advantage module, writing ``"advantage"`` and ``"value_target"``.
    """
    # vectorized=None would silently fall back to the Python-loop estimator in torchrl 0.15.
    return GAE(gamma=cfg.gamma, lmbda=cfg.lmbda, value_network=critic, vectorized=True)


@contextlib.contextmanager
def torch_threads(n: int) -> Iterator[None]:
    """Runs the block with ``n`` torch intra-op threads (0: unchanged), restoring the count after."""
    previous = torch.get_num_threads()
    if n:
        torch.set_num_threads(n)
    try:
        yield
    finally:
        torch.set_num_threads(previous)


def make_collector(env: EnvBase, policy: ProbabilisticTensorDictSequential, frames_per_batch: int, total_frames: int,
                   env_factories: Sequence[Callable[[], EnvBase]] | None = None,
                   compile_policy: dict | None = None) -> Collector | MultiSyncCollector:
    """The collector of a PPO run: TorchRL's ``Collector`` over ``env``, or with ``env_factories``
    a ``MultiSyncCollector`` with one worker process per factory.

    Args:
        env: the batched env (unused with ``env_factories``).
        policy: the collection policy (:func:`collection_policy`).
        frames_per_batch: frames per collected batch.
        total_frames: frames to collect in all.
        env_factories: one env constructor per worker; None collects in this process.
        compile_policy: ``torch.compile`` keyword arguments for the policy (the collectors'
            ``compile_policy``); None runs it eagerly.

    Returns:
        The collector; its batches are shaped (simulations, time).
    """
    # The pipelines are feed-forward: they need none of the env transforms (InitTracker, primers)
    # the collector would otherwise look for and warn about.
    common = dict(frames_per_batch=frames_per_batch, total_frames=total_frames, device="cpu", storing_device="cpu",
                  auto_register_policy_transforms=False, compile_policy=compile_policy)
    if env_factories:
        # Each worker's batch is concatenated along the simulations (cat_results=0): the batch
        # stays (simulations, time), as with one process.
        return MultiSyncCollector(list(env_factories), policy, cat_results=0, **common)
    return Collector(env, policy, **common)


class EpisodeTracker:
    """Sums rewards per simulation across batches and reports the episodes that end.

    Args:
        n: number of simulations.
    """

    def __init__(self, n: int):
        self.returns = torch.zeros(n)
        self.lengths = torch.zeros(n, dtype=torch.long)

    def update(self, data: TensorDictBase) -> tuple[list[float], list[int]]:
        """Consumes a batch shaped (simulations, time); returns the completed episodes' returns and lengths."""
        reward = data["next", "reward"].reshape(*data.batch_size)
        done = data["next", keys.DONE].reshape(*data.batch_size)
        returns, lengths = [], []
        for t in range(data.batch_size[-1]):
            self.returns += reward[:, t]
            self.lengths += 1
            ended = done[:, t]
            if ended.any():
                returns += self.returns[ended].tolist()
                lengths += self.lengths[ended].tolist()
                self.returns[ended] = 0.0
                self.lengths[ended] = 0
        return returns, lengths


def _update_keys(actor: ProbabilisticTensorDictSequential, critic: TensorDictModule, loss: ClipPPOLoss) -> list:
    """What one minibatch update reads: the loss span's and critic's inputs, the action pair, GAE's outputs."""
    tensor_keys = loss.tensor_keys
    return list(dict.fromkeys([*loss_actor(actor).in_keys, *critic.in_keys, tensor_keys.action,
                               tensor_keys.sample_log_prob, tensor_keys.advantage, tensor_keys.value_target]))


def _simulations(env: EnvBase) -> int:
    return env.batch_size[0] if len(env.batch_size) else 1


def train(
    env: EnvBase,
    actor: TensorDictModule,
    critic: TensorDictModule,
    stage: str,
    trainable_params: Iterable[torch.nn.Parameter],
    cfg: PPOConfig,
    run_dir: str,
    logger: RunLogger,
    *,
    resume: bool = True,
    batch_transform: Callable[[TensorDictBase], TensorDictBase] | None = None,
    env_factories: Sequence[Callable[[], EnvBase]] | None = None,
    co_bodies: Sequence[CoBody] = (),
) -> dict[str, Any]:
    """Trains ``actor`` with PPO, checkpointing to and resuming from ``run_dir/checkpoint.pt``.

    Args:
        env: the batched env (``cfg.frames_per_batch`` must be a multiple of its batch size). It
            stays open: the caller closes it.
        actor: the pipeline with ``stage`` trained.
        critic: the value network; with ``co_bodies``, one on the task module's inputs
            (:func:`make_task_value_network`).
        stage: the trained stage.
        trainable_params: the parameters to optimise (the trained stage's); the critic's are added.
        cfg: PPO settings.
        run_dir: the run folder.
        logger: where each batch's row goes (:func:`make_run_logger`).
        resume: continue from the checkpoint in ``run_dir`` if there is one.
        batch_transform: applied to each collected batch before anything else (e.g. a reward
            that replaces the env's, as residual recovery's).
        env_factories: one env constructor per collector worker (``cfg.collector_workers``
            of them), each with its own seed; unused when collecting in this process. The
            workers' env generators are not checkpointed: a resumed multi-worker run draws new
            episodes from their seeds.
        co_bodies: other bodies to collect on beside ``env``, each as many simulations as
            ``env``; each batch is then split evenly between the bodies, and the rows also log
            ``episode_return/body<i>`` (0: ``env``'s).

    Returns:
        ``frames``, ``batches``, ``resumed_from`` (frames, or None), ``trained_frames`` (frames
        trained by this call: 0 when the checkpoint had reached ``cfg.total_frames``),
        ``frames_per_s`` (this process's mean; NaN when nothing was trained) and the
        ``checkpoint`` and ``csv`` paths.
    """
    workers = cfg.collector_workers
    if workers and (env_factories is None or len(env_factories) != workers):
        raise ConfigError(f"invalid config ppo.collector_workers: {workers} workers need {workers} env factories")
    if workers and co_bodies:
        raise ConfigError(f"invalid config ppo.collector_workers: {workers}; co-training (co_limbs) collects in "
                          f"this process, set it to 0")
    bodies = [CoBody(env, actor, batch_transform), *co_bodies]
    if len({_simulations(body.env) for body in bodies}) > 1:
        raise ValueError(f"co-training needs as many simulations on every body, got "
                         f"{[_simulations(body.env) for body in bodies]}")
    if co_bodies and not set(critic.in_keys) <= set(loss_actor(actor).in_keys):
        raise ValueError(f"co-training needs a critic on the task module's inputs (make_task_value_network); "
                         f"this one reads {critic.in_keys}")
    n_sims = _simulations(env) * max(1, workers) * len(bodies)
    if cfg.frames_per_batch % n_sims:
        raise ConfigError(f"invalid config ppo.frames_per_batch: {cfg.frames_per_batch} is not a multiple of "
                          f"the env's batch size {n_sims} (env.batch_size)")
    os.makedirs(run_dir, exist_ok=True)
    ckpt_path = os.path.join(run_dir, CHECKPOINT)
    remove_stale_temporaries(run_dir, CHECKPOINT)

    trainable = list(trainable_params)
    params = trainable + list(critic.parameters())
    loss_module, advantage = make_loss(actor, critic, stage, cfg)
    # Each body values its states through its own input modules; the loss reads effector states.
    advantages = [make_advantage(body_critic(body.actor, critic), cfg) for body in bodies] if co_bodies else [advantage]
    update_keys = _update_keys(actor, critic, loss_module)
    optimizer = torch.optim.Adam([{"params": trainable}, {"params": list(critic.parameters())}], lr=cfg.lr, eps=1e-5)

    frames, batches, elapsed, resumed_from = 0, 0, 0.0, None
    state = load_latest_checkpoint(ckpt_path) if resume else None
    if state is not None:
        if state["stage"] != stage:
            raise ValueError(f"{ckpt_path}: the checkpoint trained stage {state['stage']!r}, this run trains {stage!r}")
        actor.load_state_dict(state["actor"])
        critic.load_state_dict(state["critic"])
        optimizer.load_state_dict(state["optimizer"])
        set_rng_states(state["rng"], env)
        for body, states in zip(co_bodies, state.get("co_body_rng", [])):
            if len(states) == _simulations(body.env):  # as set_rng_states: a resumed run may use another batch size
                body.env.set_generator_states(states)
        frames, batches, elapsed = state["frames"], state["batches"], state["elapsed_s"]
        resumed_from = frames
    logger.start(resumed_from, state["logger"] if state else None)

    def checkpoint() -> None:
        save_checkpoint(ckpt_path, {
            "format": CHECKPOINT_FORMAT, "version": CHECKPOINT_VERSION, "stage": stage,
            "frames": frames, "batches": batches, "elapsed_s": elapsed,
            "actor": actor.state_dict(), "critic": critic.state_dict(), "optimizer": optimizer.state_dict(),
            "rng": get_rng_states(env), "co_body_rng": [body.env.generator_states() for body in co_bodies],
            "logger": logger.state_dict(), "config": dataclasses.asdict(cfg),
        })

    remaining_batches = max(0, math.ceil((cfg.total_frames - frames) / cfg.frames_per_batch))
    if remaining_batches == 0:
        if state is None:
            checkpoint()
        return {"frames": frames, "batches": batches, "resumed_from": resumed_from, "trained_frames": 0,
                "frames_per_s": float("nan"), "checkpoint": ckpt_path, "csv": logger.csv_path}

    body_frames = cfg.frames_per_batch // len(bodies)
    correlation = noise_correlation(cfg.noise_time_constant_s, env.control_rate) if cfg.noise_time_constant_s else 0.0
    collectors = [make_collector(body.env, collection_policy(body.actor, correlation), body_frames,
                                 remaining_batches * body_frames, env_factories if workers else None)
                  for body in bodies]
    buffer = TensorDictReplayBuffer(storage=LazyTensorStorage(cfg.frames_per_batch),
                                    sampler=SamplerWithoutReplacement(), batch_size=cfg.minibatch_size)
    trackers = [EpisodeTracker(_simulations(body.env) * max(1, workers)) for body in bodies]
    last_return = float("nan")
    start_frames, t_process = frames, time.perf_counter()

    from tqdm.auto import tqdm

    bar = tqdm(total=cfg.total_frames, initial=frames, unit="frame", unit_scale=True, dynamic_ncols=True,
               disable=not logger.cfg.progress_bar, mininterval=1.0)
    try:
        t_batch = time.perf_counter()
        for parts in zip(*collectors):
            parts = list(parts)
            returns, lengths, body_returns = [], [], {}
            for i, (body, tracker) in enumerate(zip(bodies, trackers)):
                if body.batch_transform is not None:
                    parts[i] = body.batch_transform(parts[i])
                body_episodes = tracker.update(parts[i])
                returns += body_episodes[0]
                lengths += body_episodes[1]
                body_returns[f"episode_return/body{i}"] = mean_or_nan(body_episodes[0])
                if cfg.reward_scale != 1.0:
                    # After the episode figures, which stay in the env's units.
                    parts[i].set(keys.REWARD, parts[i].get(keys.REWARD) * cfg.reward_scale)
            lr = cfg.lr * (1.0 - frames / cfg.total_frames) if cfg.anneal_lr else cfg.lr
            for group in optimizer.param_groups:
                group["lr"] = lr
            figures = collections.defaultdict(list)
            with torch_threads(cfg.update_threads):
                for _ in range(cfg.epochs):
                    with torch.no_grad():
                        # Recomputed each epoch, as the critic moves.
                        parts = [body_advantage(part) for body_advantage, part in zip(advantages, parts)]
                    if co_bodies:  # the bodies' joint-level keys differ in size: only what the update reads
                        buffer.extend(torch.cat([part.reshape(-1).select(*update_keys) for part in parts]))
                    else:
                        buffer.extend(parts[0].reshape(-1))
                    for minibatch in buffer:
                        losses = loss_module(minibatch)
                        total = losses["loss_objective"] + losses["loss_critic"] + losses["loss_entropy"]
                        optimizer.zero_grad(set_to_none=True)
                        total.backward()
                        grad_norm = torch.nn.utils.clip_grad_norm_(params, cfg.max_grad_norm)
                        optimizer.step()
                        for name in LOSS_FIGURES:
                            if name in losses.keys():
                                figures[name].append(losses[name].detach().mean().item())
                        figures["grad_norm"].append(grad_norm.item())
            for collector in collectors:
                collector.update_policy_weights_()

            batch_frames = sum(part.numel() for part in parts)
            frames += batch_frames
            batches += 1
            now = time.perf_counter()
            elapsed += now - t_batch
            if returns:
                last_return = mean_or_nan(returns)
            # The batch's, not the env spec's: a batch transform may add its own (tracking).
            info_names = set.intersection(*(set(part["next"].get(INFO, {}).keys()) for part in parts))
            row = {
                "batch": batches, "frames": frames, "time_s": round(elapsed, 3),
                "frames_per_s": round(batch_frames / (now - t_batch), 2),
                "episode_return": mean_or_nan(returns), "episode_length": mean_or_nan(lengths), "episodes": len(returns),
                **(body_returns if co_bodies else {}),
                "lr": lr,
                **{f"info/{name}": torch.cat([part["next", INFO, name].float().reshape(-1) for part in parts]).mean().item()
                   for name in sorted(info_names)},
                **{f"loss/{name}": mean_or_nan(figures[name]) for name in (*LOSS_FIGURES, "grad_norm")},
            }
            logger.log(row)
            if batches % cfg.checkpoint_every == 0 or frames >= cfg.total_frames:
                checkpoint()
            bar.update(batch_frames)
            bar.set_postfix(fps=f"{row['frames_per_s']:.0f}", ret=f"{last_return:.3g}", refresh=False)
            t_batch = time.perf_counter()
    finally:
        bar.close()
        for collector in collectors:
            collector.shutdown(close_env=bool(workers))  # the workers' envs are the collector's own
    trained_frames = frames - start_frames
    return {"frames": frames, "batches": batches, "resumed_from": resumed_from, "trained_frames": trained_frames,
            "frames_per_s": trained_frames / max(time.perf_counter() - t_process, 1e-9), "checkpoint": ckpt_path,
            "csv": logger.csv_path}
