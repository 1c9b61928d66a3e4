"""Evaluation: a policy's task metrics over N episodes, deterministic actions."""
from __future__ import annotations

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


def evaluate(env: EnvBase, policy: TensorDictModule, episodes: int, metric_names: Sequence[str] | None = None
             ) -> dict[str, Any]:
    """Runs ``policy`` deterministically until ``episodes`` episodes have ended across the batch.

    Episodes ending on the same step are taken in simulation order; any beyond ``episodes`` are
    dropped.

    Args:
        env: the batched env (reset here).
        policy: the pipeline (its trained stage, if any, runs at its deterministic sample).
        episodes: how many episodes to collect.
        metric_names: ``("info", name)`` entries to sum per episode; all of the env's when None.

    Returns:
        ``episodes``; per episode ``return``, ``length``, ``sum`` (each metric summed over the
        episode) and ``final`` (each metric at the episode's last step); and ``mean``, the mean of
        each of those (``return``, ``length``, ``sum/<metric>``, ``final/<metric>``).
    """
    names = list(metric_names) if metric_names is not None else list(env.observation_spec[INFO].keys())
    n = env.batch_size[0]
    ret, length = torch.zeros(n), torch.zeros(n, dtype=torch.long)
    sums = {name: torch.zeros(n) for name in names}
    out = {"return": [], "length": [], "sum": {name: [] for name in names}, "final": {name: [] for name in names}}
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        td = env.reset()
        while len(out["return"]) < episodes:
            td, root = env.step_and_maybe_reset(policy(td))
            nxt = td["next"]
            ret += nxt["reward"].reshape(n)
            length += 1
            for name in names:
                sums[name] += nxt[INFO, name].reshape(n)
            done = nxt[keys.DONE].reshape(n)
            for i in done.nonzero().flatten().tolist()[: episodes - len(out["return"])]:
                out["return"].append(ret[i].item())
                out["length"].append(int(length[i]))
                for name in names:
                    out["sum"][name].append(sums[name][i].item())
                    out["final"][name].append(nxt[INFO, name][i].item())
            ret[done], length[done] = 0.0, 0
            for name in names:
                sums[name][done] = 0.0
            td = root
    mean = {"return": mean_or_nan(out["return"]), "length": mean_or_nan(out["length"])}
    for kind in ("sum", "final"):
        mean.update({f"{kind}/{name}": mean_or_nan(values) for name, values in out[kind].items()})
    return {"episodes": len(out["return"]), **out, "mean": mean}
