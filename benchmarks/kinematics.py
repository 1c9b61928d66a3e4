"""Milliseconds per call of the torch forward kinematics, the cost every policy step and many rewards pay.

One command, from the repository root::

    python -m benchmarks.kinematics [--robot kuka] [--batch 256 8] [--calls 300]

For the robot's chain in the Tennis arena it times :meth:`KinematicChain.pose_and_jacobian` in
float32 (the input module's and the DLS output module's call) and ``forward`` in float64 (the
tasks' effector pose, :class:`~unn_rl.envs.limb.EffectorPose`), each the median of 5 rounds of
``--calls`` calls on one torch thread, at each batch size. To compare two versions of the code,
run it in a checkout of each, in turn.
"""
from __future__ import annotations

import argparse
import copy
import statistics
import time

import numpy as np
import torch

from benchmarks.ppo_runs import make_tennis_env


def ms_per_call(call, calls: int, rounds: int = 5) -> float:
    """Median over ``rounds`` of the mean milliseconds per call of ``call()``, after a warm-up."""
    for _ in range(20):
        call()
    times = []
    for _ in range(rounds):
        start = time.perf_counter()
        for _ in range(calls):
            call()
        times.append((time.perf_counter() - start) / calls * 1e3)
    return statistics.median(times)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="kuka", help="an arm or virtual robot of the Tennis task")
    parser.add_argument("--batch", type=int, nargs="+", default=[256, 8], help="batch sizes")
    parser.add_argument("--calls", type=int, default=300, help="calls per round")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    env = make_tennis_env(max(args.batch), args.robot, nthread=1)
    limb = env.limbs[0]
    chain32, chain64 = limb.chain, copy.deepcopy(limb.chain).double()
    qpos = np.random.default_rng(0).uniform(-1, 1, (max(args.batch), limb.nq))
    with torch.no_grad():
        for batch in args.batch:
            q64 = torch.from_numpy(qpos[:batch])
            q32 = q64.float()
            # A fresh tensor each call: the same one would hit pose_and_jacobian's stored result.
            jac = ms_per_call(lambda q=q32: chain32.pose_and_jacobian(q.clone()), args.calls)
            pose = ms_per_call(lambda q=q64: chain64(q), args.calls)
            print(f"{args.robot}, batch {batch}: pose_and_jacobian float32 {jac:.3f} ms, forward float64 {pose:.3f} ms")
    env.close()


if __name__ == "__main__":
    main()
