"""Equal learning: the Tennis UNN trained with the fast path (the Table 1 batch) and with a batch of 1.

Trains the Table 1 "UNN original" row (``experiment=tennis_table1 +row=tennis/unn_original``:
mode unn, Kuka's pretrained modules, the Table 1 PPO settings) through ``train.py``, once per
seed for each env batch size (the fast path: the experiment's own ``env.batch_size``, or
``--batch``), with a smaller frame budget, one torch thread and one physics
thread; then compares, at equal frames, the mean training episode return of every logged batch
and the evaluation bounces (100 deterministic episodes per seed, ``eval.seed``).

Agreement criterion, per figure: the two batch sizes' seed means differ by at most two standard
errors of that difference, ``|m_1 - m_B| <= 2 * sqrt(s_1^2 / n + s_B^2 / n)`` (B: the fast path's batch), with ``s``
the sample standard deviation over the ``n`` seeds. The verdict is on the final batch's return
and on the evaluation bounces.

Usage (from the repository root): ``python -m benchmarks.equal_learning [--frames N]
[--seeds 0 1 2] [--batch B] [--jobs N] [--out outputs/equal_learning]``. Finished runs are skipped when it is run
again (``train.py`` resumes), so a re-run only reports. Writes ``summary_batch<B>.json`` in ``--out``
(B: the fast path's batch; the batch-1 runs serve every B).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from benchmarks.ppo_runs import table1_batch
from unn_rl.report import load_rows, performance

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROW = "tennis/unn_original"


def train_run(run_dir: str, batch: int, seed: int, frames: int) -> None:
    """One ``train.py`` run of the row on one core; its output goes to ``run_dir/train.log``."""
    os.makedirs(run_dir, exist_ok=True)
    command = [sys.executable, os.path.join(REPO, "train.py"), "experiment=tennis_table1", f"+row={ROW}",
               f"env.batch_size={batch}", f"env.seed={seed}", f"ppo.total_frames={frames}",
               "env.nthread=1", "torch_threads=1", "logger=csv", "logger.progress_bar=false", "eval.video=false",
               f"hydra.run.dir={run_dir}"]
    with open(os.path.join(run_dir, "train.log"), "a") as log:
        subprocess.run(command, cwd=REPO, stdout=log, stderr=subprocess.STDOUT, check=True)


def agree(a: np.ndarray, b: np.ndarray) -> tuple[float, float, bool]:
    """(difference of the means, two standard errors of it, whether it is within them)."""
    diff = float(np.mean(b) - np.mean(a))
    bound = 2.0 * math.sqrt(np.var(a, ddof=1) / len(a) + np.var(b, ddof=1) / len(b))
    return diff, bound, abs(diff) <= bound


def _spread(values: np.ndarray) -> str:
    return f"{np.mean(values):.3f} ± {np.std(values, ddof=1):.3f}"


def main(argv: list[str] | None = None) -> None:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=163_840, help="training frames per run (10 Table 1 batches)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--batch", type=int, default=table1_batch(),
                        help="the fast path's env.batch_size (default: the Table 1 runs')")
    parser.add_argument("--jobs", type=int, default=1,
                        help="runs at once, each on one core (the batch-1 runs take minutes each)")
    parser.add_argument("--out", default=os.path.join("outputs", "equal_learning"))
    args = parser.parse_args(argv)
    batches = {"fast path": args.batch, "batch 1": 1}  # the fast one first: its runs take seconds
    jobs, runs = {}, {}
    for name, batch in batches.items():
        folder = os.path.join(args.out, f"batch{batch}")
        dirs = [os.path.abspath(os.path.join(folder, f"unn_original_seed{seed}")) for seed in args.seeds]
        with ThreadPoolExecutor(args.jobs) as pool:
            # list(): a failed run raises here.
            list(pool.map(train_run, dirs, [batch] * len(dirs), args.seeds, [args.frames] * len(dirs)))
        (row,) = load_rows(folder)
        jobs[name] = row["jobs"]
        runs[name] = [json.load(open(os.path.join(job["folder"], "run_info.json"))) for job in jobs[name]]
        # train.py skips a finished run folder, so a folder of an earlier budget would be reported as is.
        for job, info in zip(jobs[name], runs[name]):
            if info["frames"] != args.frames:
                raise SystemExit(f"{job['folder']} trained {info['frames']} frames, not {args.frames}: "
                                 "use another --out")
    fast, slow = batches
    # Every logged batch's frame count, the same for both (frames_per_batch is a multiple of both batches).
    frames = jobs[slow][0]["curve"][0]
    curves = {name: np.stack([job["curve"][1] for job in jobs[name]]) for name in batches}
    print(f"| frames | {slow}: return (mean ± sd over seeds) | {fast} | {fast} - {slow} | 2 SE | within |")
    print("|---|---|---|---|---|---|")
    for i, f in enumerate(frames):
        diff, bound, ok = agree(curves[slow][:, i], curves[fast][:, i])
        print(f"| {f:,} | {_spread(curves[slow][:, i])} | {_spread(curves[fast][:, i])} | {diff:+.3f} | {bound:.3f} | "
              f"{'yes' if ok else 'no'} |")
    bounces = {name: np.array([job["episodes"].mean() for job in jobs[name]]) for name in batches}
    final = {name: curves[name][:, -1] for name in batches}
    summary = {"frames": int(frames[-1]), "seeds": args.seeds, "fast_path_batch": args.batch,
               "criterion": "|difference| <= 2 SE over seeds"}
    for label, figure in (("final training return", final), ("eval bounces per episode", bounces)):
        diff, bound, ok = agree(figure[slow], figure[fast])
        summary[label] = {**{name: figure[name].tolist() for name in batches},
                          "difference": diff, "two_se": bound, "agree": ok}
        print(f"{label} at {frames[-1]:,} frames: {slow} {_spread(figure[slow])}, {fast} {_spread(figure[fast])}; "
              f"{fast} - {slow} {diff:+.3f}, 2 SE {bound:.3f}: {'agree' if ok else 'DIFFER'}")
    for name in batches:
        mean, low, high = performance(jobs[name])
        wall = [info["wall_s"] for info in runs[name]]
        summary[name] = {"bounces_ci95": [mean, low, high], "wall_s": wall}
        print(f"{name}: eval bounces {mean:.3f} [95% CI {low:.3f}, {high:.3f}] over seeds x 100 episodes; "
              f"wall {np.mean(wall):.0f} s a run (training, evaluation and start-up)")
    summary["verdict"] = "agree" if all(summary[k]["agree"] for k in ("final training return",
                                                                      "eval bounces per episode")) else "differ"
    print(f"verdict: {summary['verdict']} within seed noise")
    with open(os.path.join(args.out, f"summary_batch{args.batch}.json"), "w") as f:
        json.dump(summary, f, indent=1)


if __name__ == "__main__":
    main()
