"""Exploration noise correlated in time: the policy's own per-step law, its log-probability, its place."""
import math

import pytest
import torch
from tensordict import TensorDict
from tensordict.nn import ProbabilisticTensorDictModule
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.modules import TanhNormal

from unn_rl import keys
from unn_rl.envs.robot_config import load_robot_config
from unn_rl.envs.tasks.reacher import Reacher
from unn_rl.envs.unn_env import UNNEnv
from unn_rl.exploration import CorrelatedSample, noise_correlation
from unn_rl.modules.task_module import make_task_network
from unn_rl.pipeline import make_limb_modules, make_unn_pipeline
from unn_rl.ppo import collection_policy, loss_actor

STAGE = keys.TASK_STAGE
LOC, SCALE = keys.stage_key(STAGE, keys.LOC), keys.stage_key(STAGE, keys.SCALE)


def make_stage() -> ProbabilisticTensorDictModule:
    return ProbabilisticTensorDictModule(in_keys={"loc": LOC, "scale": SCALE}, out_keys=[keys.sample(STAGE)],
                                         distribution_class=TanhNormal, distribution_kwargs={"low": -1.0, "high": 1.0},
                                         return_log_prob=True, log_prob_key=keys.sample_log_prob(STAGE))


def inputs(n: int, dim: int = 3) -> TensorDict:
    loc = torch.linspace(-0.5, 0.5, n * dim).reshape(n, dim)
    return TensorDict({LOC: loc, SCALE: torch.full((n, dim), 0.3)}, batch_size=[n])


def test_noise_correlation_from_the_time_constant():
    assert noise_correlation(0.0, 50.0) == 0.0
    assert noise_correlation(0.5, 50.0) == pytest.approx(math.exp(-1 / 25))
    with pytest.raises(ValueError, match="time_constant_s"):
        noise_correlation(-1.0, 50.0)


def test_key_contract_and_it_runs_on_only_its_inputs():
    sampler = CorrelatedSample(make_stage(), 0.9)
    assert sampler.in_keys == [LOC, SCALE]
    assert sampler.out_keys == [keys.sample(STAGE), keys.sample_log_prob(STAGE)]
    with set_exploration_type(ExplorationType.RANDOM):
        out = sampler(inputs(4))
    assert set(out.keys(True, True)) == {LOC, SCALE, *sampler.out_keys}


def test_the_noise_keeps_the_per_step_law_and_is_correlated_in_time():
    # The noise behind each sample, (atanh(sample) - loc) / scale, is N(0, 1) at every step, with
    # the configured correlation between consecutive steps; without the sqrt(1 - rho^2) factor its
    # standard deviation would be 2.3.
    torch.manual_seed(0)
    rho, steps, n = 0.9, 400, 256
    sampler, td = CorrelatedSample(make_stage(), rho), inputs(n)
    noise = []
    with set_exploration_type(ExplorationType.RANDOM):
        for _ in range(steps):
            sample = sampler(td.clone())[keys.sample(STAGE)]
            noise.append((torch.atanh(sample.double()) - td[LOC]) / td[SCALE])
    noise = torch.stack(noise)
    assert noise.mean().abs() < 0.05
    assert noise.std().item() == pytest.approx(1.0, abs=0.03)
    lag1 = (noise[1:] * noise[:-1]).mean() / noise.var()
    assert lag1.item() == pytest.approx(rho, abs=0.02)


def test_the_log_probability_is_the_stages_own_of_the_new_sample():
    stage = make_stage()
    with set_exploration_type(ExplorationType.RANDOM):
        out = CorrelatedSample(stage, 0.5)(inputs(8))
    expected = stage.get_dist(out).log_prob(out[keys.sample(STAGE)])
    torch.testing.assert_close(out[keys.sample_log_prob(STAGE)], expected, rtol=0, atol=0)


def test_acting_deterministically_it_leaves_the_stage_alone():
    td = inputs(4)
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        out = CorrelatedSample(make_stage(), 0.9)(td.clone())
    assert set(out.keys(True, True)) == {LOC, SCALE}


def test_collection_policy_samples_it_right_after_the_trained_stage_and_the_loss_never_runs_it():
    kuka_env = UNNEnv(Reacher({"arm": load_robot_config("kuka")}), batch_size=4)
    limbs = [make_limb_modules(limb) for limb in kuka_env.limbs]
    actor = make_unn_pipeline(limbs, make_task_network(1, 7), trained="task", keep_intermediate=True)
    policy = collection_policy(actor, correlation=0.9)
    modules = list(policy.module)
    where = next(i for i, module in enumerate(modules) if isinstance(module, CorrelatedSample))
    assert isinstance(modules[where - 1], ProbabilisticTensorDictModule)
    assert not any(isinstance(module, CorrelatedSample) for module in loss_actor(actor).module)
    with torch.no_grad(), set_exploration_type(ExplorationType.RANDOM):
        data = kuka_env.rollout(20, policy, break_when_any_done=False)
    command = data[keys.command("arm")]
    torch.testing.assert_close(command, data[keys.sample(STAGE)])  # the router sends on the new sample
    assert torch.isfinite(data[keys.sample_log_prob(STAGE)]).all()
