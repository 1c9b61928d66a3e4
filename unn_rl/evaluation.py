"""Evaluation: a policy's task metrics over N episodes, deterministic actions by default."""
from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import torch
from tensordict.nn import TensorDictModule
from torchrl.envs import EnvBase, ExplorationType, set_exploration_type

from unn_rl import keys
from unn_rl.envs.unn_env import INFO


def mean_or_nan(values: Sequence[float]) -> float:
    """The mean of ``values``, NaN when there are none (a batch in which no episode ended)."""
    return float(np.mean(values)) if len(values) else float("nan")


def evaluate(env: EnvBase, policy: TensorDictModule, episodes: int, metric_names: Sequence[str] | None = None,
             deterministic: bool = True) -> dict[str, Any]:
    """Runs ``policy`` for ``episodes`` episodes spread evenly over the batch.

    Each simulation contributes its first ``ceil(episodes / batch)`` episodes, taken round by round
    (every simulation's first, then every one's second...) in simulation order up to
    ``episodes``. Taking the first episodes to end instead would favour short ones: a simulation
    that fails fast would end several before one that succeeds ends its first.

    Args:
        env: the batched env (reset here).
        policy: the pipeline (``deterministic`` says how its trained stage, if any, acts).
        episodes: how many episodes to collect.
        metric_names: ``("info", name)`` entries to sum per episode; all of the env's when None.
        deterministic: the trained stage acts at its distribution's mode; False: it samples, as
            in training.

    Returns:
        ``episodes`` and ``deterministic``; per episode ``return``, ``length``, ``sum`` (each
        metric summed over the episode) and ``final`` (each metric at the episode's last step);
        and ``mean``, the mean of each of those (``return``, ``length``, ``sum/<metric>``,
        ``final/<metric>``).
    """
    names = list(metric_names) if metric_names is not None else list(env.observation_spec[INFO].keys())
    n = env.batch_size[0]
    rounds = math.ceil(episodes / n)
    # Episodes each simulation contributes: the last round stops at simulation ``episodes`` mod n.
    wanted = [rounds if i < episodes - (rounds - 1) * n else rounds - 1 for i in range(n)]
    ret, length = torch.zeros(n), torch.zeros(n, dtype=torch.long)
    sums = {name: torch.zeros(n) for name in names}
    finished: list[list[dict]] = [[] for _ in range(n)]  # each simulation's episodes, in order
    exploration = ExplorationType.DETERMINISTIC if deterministic else ExplorationType.RANDOM
    with torch.no_grad(), set_exploration_type(exploration):
        td = env.reset()
        while any(len(f) < w for f, w in zip(finished, wanted)):
            td, root = env.step_and_maybe_reset(policy(td))
            nxt = td["next"]
            ret += nxt["reward"].reshape(n)
            length += 1
            for name in names:
                sums[name] += nxt[INFO, name].reshape(n)
            done = nxt[keys.DONE].reshape(n)
            for i in done.nonzero().flatten().tolist():
                if len(finished[i]) < wanted[i]:
                    finished[i].append({"return": ret[i].item(), "length": int(length[i]),
                                        "sum": {name: sums[name][i].item() for name in names},
                                        "final": {name: nxt[INFO, name][i].item() for name in names}})
            ret[done], length[done] = 0.0, 0
            for name in names:
                sums[name][done] = 0.0
            td = root
    taken = [finished[i][r] for r in range(rounds) for i in range(n) if r < wanted[i]]
    out = {"return": [e["return"] for e in taken], "length": [e["length"] for e in taken],
           "sum": {name: [e["sum"][name] for e in taken] for name in names},
           "final": {name: [e["final"][name] for e in taken] for name in names}}
    mean = {"return": mean_or_nan(out["return"]), "length": mean_or_nan(out["length"])}
    for kind in ("sum", "final"):
        mean.update({f"{kind}/{name}": mean_or_nan(values) for name, values in out[kind].items()})
    return {"episodes": len(taken), "deterministic": deterministic, **out, "mean": mean}
