"""ppo.update_threads: the update runs with its own torch thread count, the collection keeps the process's."""
import pytest
import torch

from unn_rl.config import LoggerConfig, PPOConfig, WandbConfig
from unn_rl.envs.robot_config import load_robot_config
from unn_rl.envs.tasks.tennis import Tennis
from unn_rl.envs.unn_env import UNNEnv
from unn_rl.modes import VanillaMode, make_mode_policy
from unn_rl.ppo import make_value_network, torch_threads, train
from unn_rl.run_logging import make_run_logger


def test_torch_threads_sets_the_count_in_the_block_and_restores_it():
    before = torch.get_num_threads()
    with torch_threads(before + 1):
        assert torch.get_num_threads() == before + 1
    assert torch.get_num_threads() == before
    with pytest.raises(RuntimeError), torch_threads(before + 1):
        raise RuntimeError("the count comes back after an error too")
    assert torch.get_num_threads() == before
    with torch_threads(0):
        assert torch.get_num_threads() == before


def test_update_runs_with_update_threads_and_collection_with_the_process_count(tmp_path):
    torch.set_num_threads(1)
    env = UNNEnv(Tennis({"arm": load_robot_config("kuka")}), batch_size=8, nthread=1)
    seen = {"collection": set(), "update": set()}
    step = env.physics.step

    def counting_step(ctrl):
        seen["collection"].add(torch.get_num_threads())
        return step(ctrl)

    env.physics.step = counting_step
    cfg = PPOConfig(total_frames=2 * 64, frames_per_batch=64, minibatch_size=32, epochs=1, update_threads=2)
    policy = make_mode_policy(VanillaMode(), env, cfg.frames_per_batch)
    critic = make_value_network(env)
    # The critic runs in GAE and the loss only, never in collection.
    critic.register_forward_hook(lambda *_: seen["update"].add(torch.get_num_threads()))
    logger = make_run_logger(str(tmp_path), LoggerConfig(progress_bar=False, wandb=WandbConfig(enabled=False)), "t")
    train(env, policy.actor, critic, policy.stage, policy.trainable, cfg, str(tmp_path), logger, resume=False)
    logger.close()
    env.close()
    assert seen == {"collection": {1}, "update": {2}}
    assert torch.get_num_threads() == 1
