"""Wiring a network into a stage: frozen (deterministic) or trained (sampled), and the router
that splits the stage's flat output into per-limb keys.

A frozen stage writes ``tanh(loc)`` under ``(stage, "flat")`` (times the network's
``output_bound`` where it has one below 1; the TanhNormal spans the same range). The trained
stage writes its TanhNormal parameters under ``(stage, "loc")`` / ``(stage, "scale")``, samples ``(stage,
"sample")`` with its log-probability ``(stage, "sample_log_prob")`` (summed over dimensions, as
PPO needs), and the router copies slices of the flat vector to the per-limb keys (padded with
zeros where the network gives fewer values than the key holds: a linear-only task module).
"""
from __future__ import annotations

from collections.abc import Sequence

import torch
from tensordict.nn import ProbabilisticTensorDictModule, TensorDictModule
from tensordict.utils import NestedKey
from torchrl.modules import TanhNormal

from unn_rl import keys
from unn_rl.modules.networks import DeterministicHead


class Split(torch.nn.Module):
    """Splits the last dimension into consecutive pieces of the given sizes, each padded with
    trailing zeros to ``pad_to`` when given."""

    def __init__(self, sizes: Sequence[int], pad_to: int | None = None):
        super().__init__()
        self.sizes, self.pad_to = list(sizes), pad_to

    def forward(self, flat: torch.Tensor) -> tuple[torch.Tensor, ...]:
        pieces = torch.split(flat, self.sizes, dim=-1)
        if self.pad_to is None:
            return pieces
        return tuple(torch.nn.functional.pad(piece, (0, self.pad_to - piece.shape[-1])) for piece in pieces)


def network_stage(
    network: torch.nn.Module,
    stage: str,
    in_keys: Sequence[NestedKey],
    out_keys: Sequence[NestedKey],
    out_sizes: Sequence[int],
    trained: bool,
    pad_to: int | None = None,
) -> list[TensorDictModule | ProbabilisticTensorDictModule]:
    """The modules of one network stage.

    Args:
        network: a :class:`~unn_rl.modules.networks.GaussianMLP` (or anything returning loc, scale
            and exposing ``loc``).
        stage: the stage's name (first element of its own keys).
        in_keys: the network's inputs, in order.
        out_keys: the per-limb keys the flat output is split into.
        out_sizes: the size of each of those.
        trained: sample from a TanhNormal (the trained stage) or output its mode (frozen).
        pad_to: pad each piece with zeros to this size (None: the pieces as they are).

    Returns:
        The stage's modules, in order.
    """
    flat = keys.sample(stage) if trained else keys.stage_key(stage, keys.FLAT)
    bound = getattr(network, "output_bound", 1.0)
    if trained:
        head = [
            TensorDictModule(network, in_keys=list(in_keys),
                             out_keys=[keys.stage_key(stage, keys.LOC), keys.stage_key(stage, keys.SCALE)]),
            ProbabilisticTensorDictModule(
                in_keys={"loc": keys.stage_key(stage, keys.LOC), "scale": keys.stage_key(stage, keys.SCALE)},
                out_keys=[flat],
                distribution_class=TanhNormal,
                distribution_kwargs={"low": -bound, "high": bound},
                return_log_prob=True,
                log_prob_key=keys.sample_log_prob(stage),
            ),
        ]
    else:
        head = [TensorDictModule(DeterministicHead(network), in_keys=list(in_keys), out_keys=[flat])]
    router = TensorDictModule(Split(out_sizes, pad_to), in_keys=[flat], out_keys=list(out_keys))
    return [*head, router]
