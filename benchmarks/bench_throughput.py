"""Throughput of the Tennis stack on this machine, every figure measured in this one run.

Prints frames/s of: raw MuJoCo stepping of the Tennis model (a plain ``mj_step`` loop over a
batch, and ``mujoco.rollout``), our TorchRL env stepping with random actions, our end-to-end PPO
training of the Tennis UNN (collection plus optimisation, the Table 1 PPO settings), and TorchRL's
stock DMControlEnv-based PPO on ``reacher`` (the fixed baseline) twice: as shipped (torch's
default threads, as the issue's anchor ran it) and with one torch thread (our setting), with the
ratios between them and the peak memory of each training run.

Usage (from the repository root): ``python -m benchmarks.bench_throughput [--frames N]
[--baseline-frames N] [--batch B]``.
One JSON line per measurement goes to stdout, then a summary table.
"""
from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import resource
import time

import mujoco
import numpy as np
import torch
from mujoco import rollout

from benchmarks.ppo_runs import make_tennis_env, stock_torchrl_ppo, table1_batch, tennis_unn_ppo


def raw_loop(model: mujoco.MjModel, batch: int, steps: int) -> float:
    """Physics steps/s of a plain ``mj_step`` loop over ``batch`` MjData, random controls."""
    datas = [mujoco.MjData(model) for _ in range(batch)]
    rng = np.random.default_rng(0)
    ctrl = rng.uniform(-1, 1, (batch, model.nu))
    start = time.perf_counter()
    for _ in range(steps):
        for data, c in zip(datas, ctrl):
            data.ctrl[:] = c
            mujoco.mj_step(model, data)
    return batch * steps / (time.perf_counter() - start)


def raw_rollout(model: mujoco.MjModel, batch: int, calls: int, substeps: int, nthread: int) -> float:
    """Physics steps/s of ``mujoco.rollout``: ``substeps`` steps of the whole batch per call."""
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, mujoco.MjData(model), state0, spec)
    state = np.tile(state0, (batch, 1))
    ctrl = np.random.default_rng(0).uniform(-1, 1, (batch, substeps, model.nu))
    out = np.empty((batch, substeps, state.shape[1]))
    sensors = np.empty((batch, substeps, model.nsensordata))
    datas = [mujoco.MjData(model) for _ in range(max(1, nthread))]
    with rollout.Rollout(nthread=nthread) as pool:
        pool.rollout([model] * batch, datas, state, ctrl, nstep=substeps, state=out, sensordata=sensors)
        start = time.perf_counter()
        for _ in range(calls):
            pool.rollout([model] * batch, datas, state, ctrl, nstep=substeps, state=out, sensordata=sensors,
                         skip_checks=True)
            state[:] = out[:, -1]
    return batch * calls * substeps / (time.perf_counter() - start)


def env_random(batch: int, steps: int) -> tuple[float, float]:
    """(frames/s, physics steps/s) of our env stepped with random actions, resets included."""
    env = make_tennis_env(batch)
    td = env.reset()
    for _ in range(10):
        td = env.rand_action(td)
        _, td = env.step_and_maybe_reset(td)
    start = time.perf_counter()
    for _ in range(steps):
        td = env.rand_action(td)
        _, td = env.step_and_maybe_reset(td)
    frames = batch * steps / (time.perf_counter() - start)
    env.close()
    return frames, frames * env.physics.substeps


def _peak_rss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _in_child(target, queue, threads, *args):
    # Each training run in its own process, so its peak memory is its own.
    if threads is not None:
        torch.set_num_threads(threads)
    try:
        queue.put({**target(*args), "peak_rss_mib": _peak_rss_mib()})
    except BaseException as exc:  # the parent must not wait for a result that never comes
        queue.put({"error": f"{type(exc).__name__}: {exc}"})
        raise


def run_isolated(target, *args, threads: int | None = 1) -> dict:
    """Runs ``target(*args)`` in a fresh process; returns its result dict with its peak memory.

    Args:
        target: the benchmark function.
        *args: its arguments.
        threads: torch threads in that process; None leaves torch's default (one per core).
    """
    ctx = mp.get_context("spawn")
    queue = ctx.Queue()
    proc = ctx.Process(target=_in_child, args=(target, queue, threads, *args))
    proc.start()
    result = queue.get()
    proc.join()
    if "error" in result:
        raise RuntimeError(f"{target.__name__} failed: {result['error']}")
    return result


def main(argv: list[str] | None = None) -> None:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", type=int, default=table1_batch(),
                        help="simulations per env (default: the Table 1 runs' env.batch_size)")
    parser.add_argument("--steps", type=int, default=300, help="policy steps for the stepping benchmarks")
    parser.add_argument("--frames", type=int, default=200_000, help="frames of our PPO training run")
    parser.add_argument("--baseline-frames", type=int, default=20_480, help="frames of the stock TorchRL PPO run")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    model = make_tennis_env(1, nthread=0).model
    results = {
        "mujoco_loop": raw_loop(model, args.batch, args.steps * 4),
        "mujoco_rollout": raw_rollout(model, args.batch, args.steps, 4, nthread=2),
    }
    results["env_frames"], results["env_physics"] = env_random(args.batch, args.steps)
    ours = run_isolated(tennis_unn_ppo, args.frames, args.batch)
    stock = run_isolated(stock_torchrl_ppo, args.baseline_frames)
    # The recipe as shipped leaves torch's threads at their default, as the anchor run did.
    shipped = run_isolated(stock_torchrl_ppo, args.baseline_frames, threads=None)
    rows = [
        ("raw mj_step loop (physics steps/s)", results["mujoco_loop"], ""),
        ("raw mujoco.rollout, 2 threads (physics steps/s)", results["mujoco_rollout"], ""),
        ("our env, random actions (frames/s)", results["env_frames"], ""),
        ("our env, random actions (physics steps/s)", results["env_physics"],
         f"{results['env_physics'] / results['mujoco_rollout']:.0%} of raw rollout"),
        ("our PPO, Tennis UNN end to end (frames/s)", ours["frames_per_s"],
         f"{ours['frames_per_s'] / shipped['frames_per_s']:.1f}x stock TorchRL as shipped, "
         f"{ours['frames_per_s'] / stock['frames_per_s']:.1f}x with 1 torch thread; peak {ours['peak_rss_mib']:.0f} MiB"),
        ("stock TorchRL PPO, DMControl reacher, as shipped (frames/s)", shipped["frames_per_s"],
         f"torch's default {os.cpu_count()} threads; peak {shipped['peak_rss_mib']:.0f} MiB"),
        ("stock TorchRL PPO, DMControl reacher, 1 torch thread (frames/s)", stock["frames_per_s"],
         f"peak {stock['peak_rss_mib']:.0f} MiB"),
    ]
    for name, value, note in rows:
        print(json.dumps({"measure": name, "value": round(value, 1), "note": note}))
    print("\n| measure | value | note |\n|---|---|---|")
    for name, value, note in rows:
        print(f"| {name} | {value:,.0f} | {note} |")
    print(f"\nmachine: {os.cpu_count()} cores, torch threads 1 (but the as-shipped stock run and our PPO's update, "
          f"which has ppo.update_threads 2 as in training), batch {args.batch}, our PPO {args.frames} frames, "
          f"stock PPO {args.baseline_frames} frames")


if __name__ == "__main__":
    main()
