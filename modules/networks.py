"""The learnable networks of the stages: MLPs with a squashed-Gaussian head.

Every learned stage (task module, learned output module, vanilla PPO baseline) is a
:class:`GaussianMLP`: an MLP over its concatenated inputs giving the pre-tanh mean ``loc`` of its
output, and a state-independent ``log_std`` parameter. When the stage is trained, a TanhNormal of
(loc, std) is sampled; when it runs frozen, its output is ``tanh(loc)`` (TanhNormal's deterministic
sample), so one set of weights serves both. A network is rebuilt from its ``architecture`` dict.

A network's outputs may be bounded tighter than [-1, 1] (``output_bound``): the TanhNormal then
spans [-bound, bound] and the frozen output is ``bound * tanh(loc)``. The bound is part of the
architecture, so a task module keeps it on every robot it is loaded on.

A network may have an analytic *prior* (residual policy learning): a module of the same inputs
whose action, in [-1, 1], the network corrects: ``loc = atanh(PRIOR_SHRINK * prior(x)) + mlp(x)``.
The prior is named in the architecture (``prior: "dls"``, or ``"dls_position"`` for damped least
squares on the effector's position alone) but not stored: it depends on where the robot stands
in the task's arena, so whoever loads the network attaches it (:meth:`GaussianMLP.attach_prior`).
"""
from __future__ import annotations

from typing import Any

import torch
from torch import nn

_ACTIVATIONS = {"tanh": nn.Tanh, "relu": nn.ReLU, "elu": nn.ELU}
PRIORS = (None, "dls", "dls_position")
# Keeps atanh of a saturated prior finite; the network's own output can still reach +-1.
PRIOR_SHRINK = 0.95


def make_mlp(in_dim: int, out_dim: int, hidden: tuple[int, ...], activation: str = "tanh") -> nn.Sequential:
    """A plain MLP: Linear layers with ``activation`` between them and none after the last."""
    layers, width = [], in_dim
    for size in hidden:
        layers += [nn.Linear(width, size), _ACTIVATIONS[activation]()]
        width = size
    layers.append(nn.Linear(width, out_dim))
    return nn.Sequential(*layers)


class GaussianMLP(nn.Module):
    """MLP over concatenated inputs with a squashed-Gaussian output head.

    Args:
        in_dims: sizes of the inputs, concatenated in this order.
        out_dim: size of the output.
        hidden: hidden layer sizes.
        activation: hidden activation, ``"tanh"`` as in the paper.
        init_log_std: initial log standard deviation of the Gaussian head.
        prior: the kind of analytic prior the network corrects (one of :data:`PRIORS`); attach
            the prior module with :meth:`attach_prior` before use.
        output_bound: every output lies in [-output_bound, output_bound], in (0, 1].
        ignored_inputs: positions in the concatenated input that the network does not read (they
            are zeroed before the first layer).
    """

    def __init__(
        self,
        in_dims: tuple[int, ...],
        out_dim: int,
        hidden: tuple[int, ...] = (128, 64),
        activation: str = "tanh",
        init_log_std: float = -0.5,
        prior: str | None = None,
        output_bound: float = 1.0,
        ignored_inputs: tuple[int, ...] = (),
    ):
        super().__init__()
        if prior not in PRIORS:
            raise ValueError(f"unknown prior {prior!r}; priors are {PRIORS}")
        if not 0 < output_bound <= 1:
            raise ValueError(f"output_bound must be in (0, 1], got {output_bound}")
        if prior is not None and output_bound != 1:
            raise ValueError("a network with a prior corrects actions in [-1, 1]; it takes no output_bound")
        self.output_bound = float(output_bound)
        self.in_dims, self.out_dim, self.hidden, self.activation = tuple(in_dims), out_dim, tuple(hidden), activation
        self.prior_kind = prior
        self.prior: nn.Module | None = None
        n_in = sum(self.in_dims)
        self.mlp = make_mlp(n_in, out_dim, self.hidden, activation)
        self.ignored_inputs = tuple(sorted(int(i) for i in ignored_inputs))
        if any(not 0 <= i < n_in for i in self.ignored_inputs):
            raise ValueError(f"ignored_inputs {self.ignored_inputs} must lie in [0, {n_in})")
        read = torch.ones(n_in)
        read[list(self.ignored_inputs)] = 0.0
        # Not in the state dict: the architecture holds it, so stored networks keep loading.
        self.register_buffer("_read", read, persistent=False)
        self.log_std = nn.Parameter(torch.full((out_dim,), float(init_log_std)))
        # A small last layer starts every policy near the centre of its output range.
        with torch.no_grad():
            self.mlp[-1].weight.mul_(0.1)
            self.mlp[-1].bias.zero_()

    @property
    def architecture(self) -> dict[str, Any]:
        """What :func:`build_network` needs to rebuild this network."""
        return {"class": "GaussianMLP", "in_dims": list(self.in_dims), "out_dim": self.out_dim,
                "hidden": list(self.hidden), "activation": self.activation, "prior": self.prior_kind,
                "output_bound": self.output_bound, "ignored_inputs": list(self.ignored_inputs)}

    def attach_prior(self, prior: nn.Module) -> GaussianMLP:
        """Gives the network its prior module (taking the network's inputs, returning actions in [-1, 1])."""
        if self.prior_kind is None:
            raise ValueError("this network was built without a prior")
        # Kept out of the module tree: the prior is analytic, rebuilt by whoever loads the network.
        self.__dict__["prior"] = prior
        return self

    def loc(self, *inputs: torch.Tensor) -> torch.Tensor:
        """Pre-tanh mean of the output."""
        x = torch.cat(inputs, dim=-1)
        loc = self.mlp(x * self._read if self.ignored_inputs else x)
        if self.prior_kind is not None:
            if self.prior is None:
                raise RuntimeError(f"network with a {self.prior_kind!r} prior used before attach_prior()")
            with torch.no_grad():
                prior = self.prior(*inputs)
            loc = loc + torch.atanh(PRIOR_SHRINK * prior.clamp(-1.0, 1.0))
        return loc

    def forward(self, *inputs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Pre-tanh mean and standard deviation, for a TanhNormal."""
        loc = self.loc(*inputs)
        return loc, self.log_std.clamp(-5.0, 1.0).exp().expand_as(loc)


class DeterministicHead(nn.Module):
    """Runs a :class:`GaussianMLP` frozen: its output is ``output_bound * tanh(loc)``."""

    def __init__(self, network: GaussianMLP):
        super().__init__()
        self.network = network

    def forward(self, *inputs: torch.Tensor) -> torch.Tensor:
        out = torch.tanh(self.network.loc(*inputs))
        return out if self.network.output_bound == 1.0 else self.network.output_bound * out


def build_network(architecture: dict[str, Any]) -> nn.Module:
    """Rebuilds a network from its ``architecture`` dict (as stored by the module store)."""
    arch = dict(architecture)
    cls = arch.pop("class")
    if cls != "GaussianMLP":
        raise ValueError(f"unknown network class {cls!r} in architecture {architecture}")
    # Modules stored before bounds existed have none: their outputs span [-1, 1].
    return GaussianMLP(tuple(arch["in_dims"]), arch["out_dim"], tuple(arch["hidden"]), arch["activation"],
                       prior=arch.get("prior"), output_bound=arch.get("output_bound", 1.0),
                       ignored_inputs=tuple(arch.get("ignored_inputs", ())))
