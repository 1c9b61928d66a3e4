"""A whole training run survives a simulation that diverges mid-run, and logs the count."""
import csv

import numpy as np
import torch

from unn_rl.config import LoggerConfig, PPOConfig, WandbConfig
from unn_rl.envs.robot_config import load_robot_config
from unn_rl.envs.tasks.tennis import Tennis
from unn_rl.envs.unn_env import UNNEnv
from unn_rl.modes import VanillaMode, make_mode_policy
from unn_rl.ppo import make_value_network, train
from unn_rl.run_logging import make_run_logger


def test_nan_state_in_one_env_is_reset_counted_and_the_run_finishes(tmp_path):
    env = UNNEnv(Tennis({"arm": load_robot_config("kuka")}), batch_size=8, nthread=1)
    step, calls = env.physics.step, {"n": 0}

    def step_with_a_fault(ctrl):
        sensordata = step(ctrl)
        calls["n"] += 1
        if calls["n"] == 20:  # one simulation blows up, once, mid-run
            env.physics.qvel[3, :] = np.nan
        return sensordata

    env.physics.step = step_with_a_fault
    cfg = PPOConfig(total_frames=4 * 64, frames_per_batch=64, minibatch_size=32, epochs=1)
    policy = make_mode_policy(VanillaMode(), env, cfg.frames_per_batch)
    logger = make_run_logger(str(tmp_path), LoggerConfig(progress_bar=False, wandb=WandbConfig(enabled=False)), "t")
    result = train(env, policy.actor, make_value_network(env), policy.stage, policy.trainable, cfg, str(tmp_path),
                   logger, resume=False)
    logger.close()
    env.close()
    assert result["frames"] == 4 * 64
    with open(tmp_path / "progress.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 4
    # info/diverged is the batch mean: one simulation of 8 in one of the 8 steps of a batch.
    diverged = sum(float(r["info/diverged"]) * 64 for r in rows)
    assert round(diverged) == 1
    assert all(torch.isfinite(torch.tensor(float(r["loss/loss_objective"]))) for r in rows)
