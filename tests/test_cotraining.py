"""Co-training: one task module trained on two bodies at once (``co_limbs``, :class:`unn_rl.ppo.CoBody`)."""
import csv

import pytest
import torch
from tensordict import TensorDict

from unn_rl import keys
from unn_rl.checkpoint import load_checkpoint
from unn_rl.config import ConfigError, LoggerConfig, PPOConfig, WandbConfig
from unn_rl.envs.robot_config import load_robot_config
from unn_rl.envs.tasks.tennis import Tennis
from unn_rl.envs.unn_env import UNNEnv
from unn_rl.experiment import settings_from_overrides
from unn_rl.modes import UNNMode, VanillaMode, make_mode_policy, task_module_contract
from unn_rl.modules.task_module import task_in_keys
from unn_rl.ppo import CoBody, body_critic, make_task_value_network, make_value_network, train
from unn_rl.run_logging import make_run_logger
from unn_rl.store import save_module

FRAMES_PER_BATCH = 64
ANALYTIC = UNNMode(output_modules="analytic")


def _env(robot: str, batch_size: int = 4, seed: int = 0) -> UNNEnv:
    return UNNEnv(Tennis({"arm": load_robot_config(robot)}, time_limit=10), batch_size=batch_size, nthread=1, seed=seed)


def _bodies(batch_sizes=(4, 4)):
    """Kuka (the run's own env) and Generic-3 (the co-body), one task network between them."""
    env, co_env = _env("kuka", batch_sizes[0]), _env("generic3", batch_sizes[1], seed=1)
    policy = make_mode_policy(ANALYTIC, env, FRAMES_PER_BATCH)
    co_policy = make_mode_policy(ANALYTIC, co_env, FRAMES_PER_BATCH, task_network=policy.stored[0].network)
    return env, policy, CoBody(co_env, co_policy.actor, co_policy.batch_transform), co_policy


def _train(tmp_path, env, policy, co_bodies, critic=None, batches=2, **cfg):
    cfg = PPOConfig(total_frames=batches * FRAMES_PER_BATCH, frames_per_batch=FRAMES_PER_BATCH, minibatch_size=32,
                    epochs=2, **cfg)
    logger = make_run_logger(str(tmp_path), LoggerConfig(progress_bar=False, wandb=WandbConfig(enabled=False)), "t")
    try:
        return train(env, policy.actor, critic or make_task_value_network(env), policy.stage, policy.trainable, cfg,
                     str(tmp_path), logger, co_bodies=co_bodies)
    finally:
        logger.close()


def test_task_value_network_reads_only_the_task_modules_inputs():
    env = _env("kuka")
    critic = make_task_value_network(env, hidden=(8,))
    assert critic.in_keys == task_in_keys(["arm"]) and critic.out_keys == ["state_value"]
    inputs = TensorDict({keys.effector_state("arm"): torch.zeros(3, keys.EFFECTOR_STATE_DIM),
                         keys.TASK_OBS: torch.zeros(3, env.task.task_obs_dim)}, [3])
    assert critic(inputs)["state_value"].shape == (3, 1)


def test_body_critic_values_joint_states_through_the_bodys_input_modules():
    env, policy, co_body, _ = _bodies()
    critic = make_task_value_network(env, hidden=(8,))
    for body_env, actor in ((env, policy.actor), (co_body.env, co_body.actor)):
        state = body_env.reset()
        joints = [key for key in body_critic(actor, critic).in_keys]
        assert keys.TASK_OBS in joints and keys.effector_state("arm") not in joints
        valued = body_critic(actor, critic)(state.select(*joints))
        assert valued["state_value"].shape == (4, 1)


def test_the_co_bodys_policy_trains_the_same_task_network():
    env, policy, co_body, co_policy = _bodies()
    assert [p.data_ptr() for p in co_policy.trainable] == [p.data_ptr() for p in policy.trainable]
    assert co_policy.stored[0].network is policy.stored[0].network
    with pytest.raises(ValueError, match="co-training"):
        make_mode_policy(VanillaMode(), env, FRAMES_PER_BATCH, task_network=policy.stored[0].network)


def test_a_stored_task_module_starts_the_shared_network(tmp_path):
    env = _env("kuka")
    trained = make_mode_policy(ANALYTIC, env, FRAMES_PER_BATCH).stored[0].network
    path = save_module(tmp_path / "tennis_task", trained, task_module_contract(env), owner_kind="task")
    policy = make_mode_policy(UNNMode(output_modules="analytic", init_task_module=path), env, FRAMES_PER_BATCH)
    started = policy.stored[0].network
    assert started is not trained and all(torch.equal(a, b) for a, b in zip(started.parameters(), trained.parameters()))
    assert all(p.requires_grad for p in policy.trainable)
    with pytest.raises(ValueError, match=r"command_bound 1.0, the mode asks for 0.5; set mode.command_bound=1.0"):
        make_mode_policy(UNNMode(output_modules="analytic", init_task_module=path, command_bound=0.5), env,
                         FRAMES_PER_BATCH)
    with pytest.raises(ValueError, match=r"observe_turn True, the mode asks for False; set mode.observe_turn=True"):
        make_mode_policy(UNNMode(output_modules="analytic", init_task_module=path, observe_turn=False), env,
                         FRAMES_PER_BATCH)
    with pytest.raises(ConfigError, match="mode.init_task_module: no such file"):
        settings_from_overrides([*TENNIS, f"mode.init_task_module={tmp_path / 'missing.unnmod'}"])


def test_a_batch_holds_both_bodies_and_the_run_resumes(tmp_path):
    env, policy, co_body, _ = _bodies()
    before = [p.detach().clone() for p in policy.trainable]
    result = _train(tmp_path, env, policy, [co_body], checkpoint_every=1)
    assert result["frames"] == 2 * FRAMES_PER_BATCH
    assert any(not torch.equal(a, b) for a, b in zip(before, policy.trainable))
    with open(result["csv"], newline="") as f:
        rows = list(csv.DictReader(f))
    assert [int(row["frames"]) for row in rows] == [FRAMES_PER_BATCH, 2 * FRAMES_PER_BATCH]
    assert {"episode_return/body0", "episode_return/body1"} <= set(rows[0])
    state = load_checkpoint(result["checkpoint"])
    assert len(state["co_body_rng"]) == 1 and len(state["co_body_rng"][0]) == 4
    env, policy, co_body, _ = _bodies()  # as a new process would, on the same folder
    resumed = _train(tmp_path, env, policy, [co_body], batches=3)
    assert resumed["resumed_from"] == 2 * FRAMES_PER_BATCH and resumed["frames"] == 3 * FRAMES_PER_BATCH
    assert resumed["trained_frames"] == FRAMES_PER_BATCH


def test_co_training_refuses_what_it_cannot_combine(tmp_path):
    env, policy, co_body, _ = _bodies()
    with pytest.raises(ValueError, match="critic on the task module's inputs"):
        _train(tmp_path, env, policy, [co_body], critic=make_value_network(env))
    with pytest.raises(ConfigError, match="ppo.collector_workers"):
        _train(tmp_path, env, policy, [co_body], collector_workers=1)
    env, policy, co_body, _ = _bodies(batch_sizes=(4, 8))
    with pytest.raises(ValueError, match=r"as many simulations on every body, got \[4, 8\]"):
        _train(tmp_path, env, policy, [co_body])


TENNIS = ["task=tennis", "mode=unn", "robot=kuka", "env.batch_size=4", "ppo.frames_per_batch=64", "ppo.minibatch_size=32"]


def test_co_limbs_config_gives_the_second_bodys_robots():
    settings = settings_from_overrides([*TENNIS, "+robot@co_limbs.arm=generic3"])
    assert settings.robots["arm"].name == "kuka" and settings.co_robots["arm"].name == "generic3"
    assert settings.robot_names == "kuka + generic3"
    assert settings_from_overrides(TENNIS).co_robots is None


@pytest.mark.parametrize("overrides, named", [
    (["+robot@co_limbs.hand=generic3"], "co_limbs.hand"),
    (["+robot@co_limbs.arm=leg_type1"], "invalid config co_limbs"),
    (["+robot@co_limbs.arm=generic3", "mode=ppo"], "mode=unn"),
    (["+robot@co_limbs.arm=generic3", "ppo.collector_workers=2"], "ppo.collector_workers: 2"),
    (["+robot@co_limbs.arm=generic3", "env.batch_size=3", "ppo.frames_per_batch=63", "ppo.minibatch_size=21"],
     "env.batch_size: 3"),
])
def test_wrong_co_limbs_fail_clearly(overrides, named):
    with pytest.raises(ConfigError, match=named):
        settings_from_overrides([*TENNIS, *overrides])
