"""Exploration noise correlated in time for the trained stage's samples.

PPO's trained stage samples a TanhNormal afresh every step: white noise. Where an effect needs a
push held for many steps (Basket-Ball's base driving under a thrown ball for a second, 50 steps),
white noise averages out before it does anything, and the policy gradient towards the push is
lost among the returns' other variance (``results/basket_ball/README.md``). This module replaces
the sample with one whose standard-normal noise follows an AR(1) (discretised Ornstein-Uhlenbeck)
process per simulation: each step's noise keeps the same N(0, 1) marginal, so the sample keeps the
policy's own per-step distribution TanhNormal(loc, scale), and its log-probability is computed
under that distribution, as PPO's loss computes it. Like gSDE (Raffin et al., 2021) and coloured
noise exploration (Eberhard et al., 2023), PPO then treats the correlated steps as independent.

TorchRL's :class:`~torchrl.modules.OrnsteinUhlenbeckProcessModule` adds OU noise to a
deterministic action (DDPG's exploration); it does not keep a stochastic policy's own
distribution or its log-probability, which PPO's ratio needs, hence this module.

It acts only while sampling (``ExplorationType.RANDOM``, as TorchRL's collectors sample); the
trained stage's mode is unchanged, and PPO's loss never runs it (:func:`unn_rl.ppo.loss_actor`
stops at the trained stage's distribution).
"""
from __future__ import annotations

import math

import torch
from tensordict import TensorDictBase
from tensordict.nn import InteractionType, ProbabilisticTensorDictModule, TensorDictModuleBase, interaction_type


def noise_correlation(time_constant_s: float, control_rate: float) -> float:
    """The AR(1) coefficient of noise with the given time constant (s) at ``control_rate`` (Hz); 0 is white."""
    if time_constant_s < 0 or control_rate <= 0:
        raise ValueError(f"need time_constant_s >= 0 and control_rate > 0, got {time_constant_s}, {control_rate}")
    return math.exp(-1.0 / (time_constant_s * control_rate)) if time_constant_s > 0 else 0.0


class CorrelatedSample(TensorDictModuleBase):
    """Resamples a trained stage's distribution with AR(1) noise and rewrites its log-probability.

    Args:
        stage: the trained stage's ProbabilisticTensorDictModule, of a loc-scale distribution over
            a Normal (the pipelines' TanhNormal); this module reads its inputs and rewrites its
            sample and log-probability.
        correlation: the AR(1) coefficient in [0, 1) between consecutive steps' noise
            (:func:`noise_correlation`); 0 gives white noise.
    """

    def __init__(self, stage: ProbabilisticTensorDictModule, correlation: float):
        super().__init__()
        if not 0 <= correlation < 1:
            raise ValueError(f"correlation must be in [0, 1), got {correlation}")
        if tuple(stage.dist_keys) != ("loc", "scale"):
            raise ValueError(f"correlated noise needs a loc-scale distribution, the stage reads {stage.dist_keys}")
        self.correlation = float(correlation)
        self.stage = stage
        self.in_keys = list(stage.in_keys)
        self.out_keys = list(stage.out_keys)
        self.noise: torch.Tensor | None = None  # one N(0, 1) state per simulation and dimension

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        if interaction_type() is not InteractionType.RANDOM:
            return tensordict
        stage = self.stage
        distribution = stage.get_dist(tensordict)
        normal = distribution.base_dist.base_dist
        fresh = torch.randn_like(normal.loc)
        if self.noise is None or self.noise.shape != fresh.shape:
            self.noise = fresh  # a new batch starts from the stationary distribution
        else:
            rho = self.correlation
            self.noise = rho * self.noise + math.sqrt(1.0 - rho * rho) * fresh
        sample = normal.loc + normal.scale * self.noise
        for transform in distribution.transforms:
            sample = transform(sample)
        tensordict.set(stage.out_keys[0], sample)
        tensordict.set(stage.log_prob_key, distribution.log_prob(sample))
        return tensordict
