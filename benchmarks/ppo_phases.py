"""Where a PPO batch's time goes: the Tennis UNN with the Table 1 settings, phase by phase.

One command, from the repository root (nothing else running)::

    python -m benchmarks.ppo_phases            # the Table 1 batch, 6 PPO batches, the first one not counted
    python -m benchmarks.ppo_phases --noise-time-constant 0.5   # correlated exploration noise
    python -m benchmarks.ppo_phases --collector-workers 2       # two collector processes, half the batch each

It builds the same parts :func:`unn_rl.ppo.train` uses (the collector over the batched env, GAE,
ClipPPOLoss on :func:`~unn_rl.ppo.loss_actor`, Adam) and times each phase of a batch: collection,
GAE, filling the minibatch buffer, the loss forward, backward, and clipping plus the optimiser
step, the update phases with ``ppo.update_threads`` torch threads as in training. It prints
milliseconds per 16,384-frame batch and the frame rate they add up to.
"""
from __future__ import annotations

import argparse
import collections
import functools
import json
import time

import torch
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
from torchrl.data.replay_buffers.samplers import SamplerWithoutReplacement

from benchmarks.ppo_runs import make_tennis_env, table1_batch, table1_ppo_settings
from unn_rl.exploration import noise_correlation
from unn_rl.modes import UNNMode, make_mode_policy
from unn_rl.ppo import collection_policy, make_collector, make_loss, make_value_network, torch_threads


def phase_times(batch: int, batches: int, update_threads: int | None = None, compile_policy: bool = False,
                compile_loss: bool = False, noise_time_constant_s: float = 0.0,
                collector_workers: int = 0) -> dict[str, float]:
    """Milliseconds per PPO batch of each phase, averaged over ``batches`` after a first uncounted one.

    Args:
        batch: simulations in the env's batch.
        batches: PPO batches counted.
        update_threads: ``ppo.update_threads``; None: the env's physics threads, as in training.
        compile_policy: let the collector ``torch.compile`` the collection policy (its
            ``compile_policy`` option); the first, uncounted batch pays for the compilation.
        compile_loss: ``torch.compile`` the loss module (the backward is compiled with it).
        noise_time_constant_s: ``ppo.noise_time_constant_s``, the exploration noise's time
            constant (0: white).
        collector_workers: ``ppo.collector_workers``: 0 collects in this process; n splits the
            ``batch`` simulations over n collector processes (TorchRL's MultiSyncCollector), each
            stepping its physics on one thread; the update then runs on n threads.
    """
    if collector_workers:
        worker_env = functools.partial(make_tennis_env, batch // collector_workers, nthread=1)
        env = worker_env()
        # The update gets the cores the workers step their physics on, as one process's gets its physics threads.
        threads = collector_workers if update_threads is None else update_threads
    else:
        env = make_tennis_env(batch)
        threads = env.physics.nthread if update_threads is None else update_threads
    frames_per_batch = table1_ppo_settings(1, threads).frames_per_batch
    cfg = table1_ppo_settings((batches + 1) * frames_per_batch, threads)
    policy = make_mode_policy(UNNMode(), env, cfg.frames_per_batch)
    critic = make_value_network(env, cfg.critic_hidden)
    loss_module, advantage = make_loss(policy.actor, critic, policy.stage, cfg)
    loss_forward = torch.compile(loss_module, dynamic=False) if compile_loss else loss_module
    params = list(policy.trainable) + list(critic.parameters())
    optimizer = torch.optim.Adam(params, lr=cfg.lr, eps=1e-5)
    correlation = noise_correlation(noise_time_constant_s, env.control_rate)
    collector = make_collector(env, collection_policy(policy.actor, correlation), cfg.frames_per_batch,
                               cfg.total_frames, [worker_env] * collector_workers if collector_workers else None,
                               compile_policy={"dynamic": False} if compile_policy else None)
    buffer = TensorDictReplayBuffer(storage=LazyTensorStorage(cfg.frames_per_batch),
                                    sampler=SamplerWithoutReplacement(), batch_size=cfg.minibatch_size)
    totals: dict[str, float] = collections.defaultdict(float)
    clock = time.perf_counter
    for index, data in enumerate(_timed(collector, totals, "collection")):
        with torch_threads(cfg.update_threads):
            for _ in range(cfg.epochs):
                start = clock()
                with torch.no_grad():
                    data = advantage(data)
                totals["gae"] += clock() - start
                start = clock()
                buffer.extend(data.reshape(-1))
                totals["buffer"] += clock() - start
                # Drawing a minibatch counts as part of the loss forward.
                for minibatch in _timed(buffer, totals, "loss_forward"):
                    start = clock()
                    losses = loss_forward(minibatch)
                    total = losses["loss_objective"] + losses["loss_critic"] + losses["loss_entropy"]
                    totals["loss_forward"] += clock() - start
                    start = clock()
                    optimizer.zero_grad(set_to_none=True)
                    total.backward()
                    totals["backward"] += clock() - start
                    start = clock()
                    torch.nn.utils.clip_grad_norm_(params, cfg.max_grad_norm)
                    optimizer.step()
                    totals["optimizer_step"] += clock() - start
        start = clock()
        collector.update_policy_weights_()
        totals["weight_sync"] += clock() - start
        if index == 0:
            totals.clear()  # the first batch, collection and update, pays for warm-up
    collector.shutdown()
    env.close()
    per_batch = {name: 1000 * seconds / batches for name, seconds in totals.items()}
    per_batch["frames_per_s"] = cfg.frames_per_batch / (sum(per_batch.values()) / 1000)
    return per_batch


def _timed(iterable, totals: dict[str, float], name: str):
    """Yields ``iterable``'s items, adding the time each took to produce to ``totals[name]``."""
    iterator = iter(iterable)
    while True:
        start = time.perf_counter()
        item = next(iterator, None)
        if item is None:
            return
        totals[name] += time.perf_counter() - start
        yield item


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", type=int, default=table1_batch(),
                        help="simulations in the env's batch (default: the Table 1 runs' env.batch_size)")
    parser.add_argument("--batches", type=int, default=5, help="PPO batches counted (after one warm-up batch)")
    parser.add_argument("--update-threads", type=int, default=None,
                        help="torch threads of the update phases (0: the collection's 1); default: the physics threads")
    parser.add_argument("--compile-policy", action="store_true", help="torch.compile the collection policy")
    parser.add_argument("--compile-loss", action="store_true", help="torch.compile the PPO loss")
    parser.add_argument("--collector-workers", type=int, default=0,
                        help="collector processes sharing the batch (ppo.collector_workers); 0: this process")
    parser.add_argument("--noise-time-constant", type=float, default=0.0,
                        help="s, exploration noise correlated in time (ppo.noise_time_constant_s); 0: white")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    figures = phase_times(args.batch, args.batches, args.update_threads, args.compile_policy, args.compile_loss,
                          args.noise_time_constant, args.collector_workers)
    print(json.dumps({name: round(value, 1) for name, value in figures.items()}))


if __name__ == "__main__":
    main()
