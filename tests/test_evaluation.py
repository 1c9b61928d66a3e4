"""The evaluator: every simulation's first episodes count, not the first episodes to end."""
import pytest
import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictModule
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase, ExplorationType
from torchrl.envs.utils import exploration_type

from unn_rl import keys
from unn_rl.envs.unn_env import INFO
from unn_rl.evaluation import evaluate


class FixedLengthEpisodes(EnvBase):
    """Simulation ``i``'s episodes last ``lengths[i]`` steps, 1 reward and 1 ``steps`` a step."""

    def __init__(self, lengths):
        super().__init__(batch_size=torch.Size([len(lengths)]))
        self.lengths = torch.tensor(lengths)
        n = self.batch_size
        self.observation_spec = Composite(obs=Unbounded((*n, 1)), info=Composite(steps=Unbounded((*n, 1)), shape=n),
                                          shape=n)
        self.action_spec = Bounded(-1.0, 1.0, (*n, 1))
        self.reward_spec = Unbounded((*n, 1))
        flag = Categorical(2, (*n, 1), dtype=torch.bool)
        self.done_spec = Composite({keys.DONE: flag, keys.TERMINATED: flag.clone(), keys.TRUNCATED: flag.clone()},
                                   shape=n)
        self.count = torch.zeros(len(lengths), dtype=torch.long)

    def _observation(self):
        return {"obs": self.count[:, None].float(), INFO: {"steps": torch.ones(*self.batch_size, 1)}}

    def _reset(self, tensordict=None, **kwargs):
        ids = tensordict["_reset"].reshape(-1) if tensordict is not None and "_reset" in tensordict.keys() else None
        self.count[ids if ids is not None else slice(None)] = 0
        return TensorDict(self._observation(), batch_size=self.batch_size)

    def _step(self, tensordict):
        self.count += 1
        done = (self.count >= self.lengths)[:, None]
        return TensorDict({**self._observation(), "reward": torch.ones(*self.batch_size, 1), keys.DONE: done,
                           keys.TERMINATED: done.clone(), keys.TRUNCATED: torch.zeros_like(done)},
                          batch_size=self.batch_size)

    def _set_seed(self, seed):
        pass


def _still(td_obs):
    return torch.zeros(*td_obs.shape[:-1], 1)


def test_every_simulation_contributes_its_first_episodes():
    env = FixedLengthEpisodes([2, 10, 2, 10])
    policy = TensorDictModule(_still, in_keys=["obs"], out_keys=["action"])
    # One round: each simulation's first episode, though the short ones end four times meanwhile.
    result = evaluate(env, policy, episodes=4)
    assert result["length"] == [2, 10, 2, 10]
    assert result["mean"]["return"] == 6.0 and result["mean"]["sum/steps"] == 6.0
    # Two rounds, the second cut short in simulation order.
    result = evaluate(env, policy, episodes=6)
    assert result["length"] == [2, 10, 2, 10, 2, 10]
    assert result["episodes"] == 6


@pytest.mark.parametrize("deterministic, expected", [(True, ExplorationType.DETERMINISTIC),
                                                     (False, ExplorationType.RANDOM)])
def test_the_policy_acts_at_its_mode_or_samples(deterministic, expected):
    seen = []

    def record(td_obs):
        seen.append(exploration_type())
        return _still(td_obs)

    result = evaluate(FixedLengthEpisodes([2, 2]), TensorDictModule(record, in_keys=["obs"], out_keys=["action"]),
                      episodes=2, deterministic=deterministic)
    assert set(seen) == {expected} and result["deterministic"] is deterministic
