"""The two PPO runs of the throughput benchmark, each a function returning its frames/s.

``tennis_unn_ppo``: our stack, the Tennis UNN on Kuka's pretrained modules with the Table 1 PPO
settings (``conf/experiment/tennis_table1.yaml``), through :func:`unn_rl.ppo.train`.

``stock_torchrl_ppo``: the fixed baseline, TorchRL's stock PPO in the manner of its
``sota-implementations/ppo/ppo_mujoco.py`` recipe on ``DMControlEnv("reacher", "easy")``:
frames_per_batch 2048, 10 epochs, minibatch 64, 2 x 64 tanh actor and critic, TanhNormal, and
GAE as the recipe builds it (``vectorized`` left at its default, which torchrl 0.15 runs as the
Python-loop estimator).
"""
from __future__ import annotations

import os
import tempfile
import time

import torch
from omegaconf import OmegaConf
from tensordict.nn import AddStateIndependentNormalScale, TensorDictModule
from torchrl.collectors import Collector
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
from torchrl.data.replay_buffers.samplers import SamplerWithoutReplacement
from torchrl.envs import CatTensors, Compose, DMControlEnv, DoubleToFloat, StepCounter, TransformedEnv
from torchrl.modules import MLP, ProbabilisticActor, TanhNormal, ValueOperator
from torchrl.objectives import ClipPPOLoss
from torchrl.objectives.value import GAE

from unn_rl.conf import CONF_DIR
from unn_rl.config import LoggerConfig, PPOConfig, WandbConfig, load_section
from unn_rl.envs.robot_config import load_robot_config
from unn_rl.envs.tasks.tennis import Tennis
from unn_rl.envs.unn_env import UNNEnv
from unn_rl.modes import UNNMode, make_mode_policy
from unn_rl.ppo import make_value_network, train
from unn_rl.run_logging import make_run_logger

TABLE1_CONFIG = os.path.join(CONF_DIR, "experiment", "tennis_table1.yaml")


def table1_ppo_settings(frames: int, update_threads: int) -> PPOConfig:
    """The Table 1 experiment's PPO section, with another frame budget.

    Args:
        frames: the frame budget.
        update_threads: torch threads of the update; in training, ``conf/config.yaml`` gives it
            the env's physics threads (``ppo.update_threads: ${env.nthread}``).
    """
    section = OmegaConf.to_container(OmegaConf.load(TABLE1_CONFIG)["ppo"])
    return load_section("ppo", {**section, "total_frames": frames, "update_threads": update_threads}, PPOConfig)


def table1_batch() -> int:
    """The Table 1 experiment's ``env.batch_size``: the simulations its runs step together."""
    return int(OmegaConf.load(TABLE1_CONFIG)["env"]["batch_size"])


def make_tennis_env(batch: int, robot: str = "kuka", nthread: int = 2) -> UNNEnv:
    """The Tennis env of the Table 1 runs."""
    return UNNEnv(Tennis({"arm": load_robot_config(robot)}), batch_size=batch, substeps=4, nthread=nthread)


def tennis_unn_ppo(frames: int, batch: int) -> dict:
    """Trains the Tennis UNN for ``frames`` frames; returns frames/s (collection plus optimisation)."""
    env = make_tennis_env(batch)
    ppo = table1_ppo_settings(frames, env.physics.nthread)
    policy = make_mode_policy(UNNMode(), env, ppo.frames_per_batch)
    critic = make_value_network(env, ppo.critic_hidden)
    with tempfile.TemporaryDirectory() as run_dir:
        logger = make_run_logger(run_dir, LoggerConfig(progress_bar=False, wandb=WandbConfig(enabled=False)), "bench")
        start = time.perf_counter()
        result = train(env, policy.actor, critic, policy.stage, policy.trainable, ppo, run_dir, logger, resume=False)
        seconds = time.perf_counter() - start
        logger.close()
    env.close()
    return {"frames": result["frames"], "seconds": seconds, "frames_per_s": result["frames"] / seconds}


def _stock_env():
    return TransformedEnv(DMControlEnv("reacher", "easy"), Compose(
        CatTensors(in_keys=["position", "velocity", "to_target"], out_key="observation"),
        DoubleToFloat(), StepCounter()))


def stock_torchrl_ppo(frames: int) -> dict:
    """TorchRL's stock PPO recipe on dm_control's reacher; returns frames/s."""
    torch.manual_seed(0)
    probe = _stock_env()
    obs_dim = probe.observation_spec["observation"].shape[-1]
    action_spec = probe.action_spec_unbatched
    actor_net = torch.nn.Sequential(
        MLP(in_features=obs_dim, out_features=action_spec.shape[-1], num_cells=[64, 64], activation_class=torch.nn.Tanh),
        AddStateIndependentNormalScale(action_spec.shape[-1]),
    )
    actor = ProbabilisticActor(
        TensorDictModule(actor_net, in_keys=["observation"], out_keys=["loc", "scale"]), in_keys=["loc", "scale"],
        spec=probe.full_action_spec_unbatched, distribution_class=TanhNormal,
        distribution_kwargs={"low": action_spec.space.low, "high": action_spec.space.high}, return_log_prob=True)
    critic = ValueOperator(MLP(in_features=obs_dim, out_features=1, num_cells=[64, 64],
                               activation_class=torch.nn.Tanh), in_keys=["observation"])
    probe.close()
    frames_per_batch, epochs, minibatch = 2048, 10, 64
    collector = Collector(_stock_env, actor, frames_per_batch=frames_per_batch, total_frames=frames)
    buffer = TensorDictReplayBuffer(storage=LazyTensorStorage(frames_per_batch), sampler=SamplerWithoutReplacement(),
                                    batch_size=minibatch)
    advantage = GAE(gamma=0.99, lmbda=0.95, value_network=critic)
    loss_module = ClipPPOLoss(actor, critic, clip_epsilon=0.2, loss_critic_type="l2", entropy_coeff=0.0,
                              critic_coeff=0.25, normalize_advantage=True)
    optimizer = torch.optim.Adam(loss_module.parameters(), lr=3e-4, eps=1e-5)
    start, done = time.perf_counter(), 0
    for data in collector:
        for _ in range(epochs):
            with torch.no_grad():
                advantage(data)
            buffer.extend(data.reshape(-1))
            for minibatch_data in buffer:
                losses = loss_module(minibatch_data)
                optimizer.zero_grad()
                (losses["loss_objective"] + losses["loss_critic"] + losses["loss_entropy"]).backward()
                optimizer.step()
        collector.update_policy_weights_()
        done += data.numel()
    seconds = time.perf_counter() - start
    collector.shutdown()
    return {"frames": done, "seconds": seconds, "frames_per_s": done / seconds}
