"""CPU time of one collection step (the policy, then the env's step and partial resets) of any task.

One command, from the repository root, with ``train.py`` overrides naming the run::

    python -m benchmarks.collection_step experiment=cooperative_plank_table5 +row=cooperative_plank/unn_original

It builds the training env (``env.batch_size`` simulations, physics on one thread) and the
collection policy as :func:`unn_rl.ppo.train` does, untrained, runs ``--warmup`` steps, then
prints the CPU time of the process per step over ``--steps`` more, in milliseconds. CPU time
rather than wall time: on a shared machine, another job's load stretches the wall clock more
than it does a process's own CPU time. To compare two versions of the code, run the same command
in a checkout of each, in turn, several times.
"""
from __future__ import annotations

import argparse
import time

import torch

from unn_rl.experiment import make_env, settings_from_overrides
from unn_rl.modes import make_mode_policy
from unn_rl.ppo import collection_policy


def collection_step_ms(overrides: list[str], steps: int, warmup: int) -> float:
    """CPU milliseconds per collection step of the run ``overrides`` describe.

    Args:
        overrides: ``train.py`` overrides.
        steps: steps timed.
        warmup: steps run first, not timed.
    """
    settings = settings_from_overrides([*overrides, "env.nthread=1"])
    torch.manual_seed(settings.env.seed)
    env = make_env(settings, settings.env.batch_size, settings.env.seed, training=True)
    policy = collection_policy(make_mode_policy(settings.mode, env, settings.ppo.frames_per_batch).actor)
    try:
        td = env.reset()
        with torch.no_grad():
            for step in range(warmup + steps):
                if step == warmup:
                    start = time.process_time()
                td = policy(td)
                _, td = env.step_and_maybe_reset(td)
        return (time.process_time() - start) / steps * 1e3
    finally:
        env.close()


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("overrides", nargs="*", help="train.py overrides")
    parser.add_argument("--steps", type=int, default=200, help="steps timed")
    parser.add_argument("--warmup", type=int, default=20, help="steps run before timing")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    print(f"{collection_step_ms(args.overrides, args.steps, args.warmup):.2f} ms per collection step")


if __name__ == "__main__":
    main()
