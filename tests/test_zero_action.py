"""The do-nothing baseline: zero actions for every limb, evaluated on a run's test episodes."""
import torch
from tensordict import TensorDict

from unn_rl import keys
from unn_rl.experiment import make_env, settings_from_overrides
from unn_rl.zero_action import make_zero_action_policy, zero_action_evaluation

BIPED = ["task=biped_walk", "robot=leg_type1", "+robot@limbs.right=leg_type2", "mode=unn", "env.nthread=1"]


def test_the_policy_writes_a_zero_action_of_each_limbs_size_and_reads_only_the_task_observation():
    env = make_env(settings_from_overrides(BIPED), batch_size=3, seed=0)
    policy = make_zero_action_policy(env)
    assert policy.in_keys == [keys.TASK_OBS]
    obs = TensorDict({keys.TASK_OBS: torch.randn(3, env.task.task_obs_dim)}, [3])
    out = policy(obs)
    for limb, size in zip(env.limbs, (3, 4)):
        action = out[keys.action(limb.name)]
        assert action.shape == (3, size) and limb.action_dim == size and not action.any()
    env.close()


def test_doing_nothing_on_the_biped_lets_it_sink_before_the_time_limit():
    # Velocity servos at zero velocity yield under the biped's weight (results/biped/README.md):
    # the pelvis sinks below the fall height before the episode's 1,000 steps run out.
    mean = zero_action_evaluation(BIPED + ["eval.episodes=2", "eval.batch_size=2"])
    assert 0 < mean["length"] < 1000
    assert mean["return"] > 0 and "sum/distance" in mean
