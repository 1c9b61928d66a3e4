"""Hydra entry point: train one mode with PPO, evaluate it and store what it trained.

    python train.py                                    # mode=primitive: Reacher on kuka
    python train.py mode=ppo robot=generic3            # the vanilla PPO baseline
    python train.py hydra.run.dir=outputs/run1         # resumes outputs/run1 if it has a checkpoint

A run folder gets ``checkpoint.pt``, ``progress.csv``, ``learning_curve.png``, ``eval.json``,
``wandb/`` and, for mode primitive, the trained output module under ``modules/``.
"""
from __future__ import annotations

import dataclasses
import inspect
import json
import logging
import os
from typing import Any

import hydra
import torch
from omegaconf import DictConfig, OmegaConf

from unn_rl import keys
from unn_rl.envs.robot_config import RobotConfig, parse_robot_config
from unn_rl.envs.tasks.base import Task
from unn_rl.envs.tasks.reacher import LIMB as REACHER_LIMB
from unn_rl.envs.tasks.reacher import Reacher
from unn_rl.envs.unn_env import INFO, UNNEnv
from unn_rl.modules.output_module import output_contract
from unn_rl.modules.transparent import make_transparent_task_module
from unn_rl.modules.vanilla import make_vanilla_network
from unn_rl.pipeline import make_limb_modules, make_unn_pipeline, make_vanilla_pipeline
from unn_rl.config import ConfigError, LoggerConfig, PPOConfig, check_field, load_section
from unn_rl.curves import plot_learning_curve
from unn_rl.evaluation import evaluate
from unn_rl.ppo import make_value_network, train
from unn_rl.run_logging import make_run_logger
from unn_rl.store import save_module

log = logging.getLogger(__name__)

# Task name -> (class, the limbs train.py puts the configured robot on).
TASKS: dict[str, tuple[type[Task], tuple[str, ...]]] = {"reacher": (Reacher, (REACHER_LIMB,))}


@dataclasses.dataclass
class EnvConfig:
    """The ``env`` section: arguments of UNNEnv."""

    batch_size: int = 64
    substeps: int = 4
    nthread: int = 2
    seed: int = 0

    def __post_init__(self):
        for name in ("batch_size", "substeps", "nthread"):
            check_field(getattr(self, name) >= 1, name, f"must be >= 1, got {getattr(self, name)}")


@dataclasses.dataclass
class EvalConfig:
    """The ``eval`` section."""

    episodes: int = 100
    batch_size: int = 64
    seed: int = 1000

    def __post_init__(self):
        for name in ("episodes", "batch_size"):
            check_field(getattr(self, name) >= 1, name, f"must be >= 1, got {getattr(self, name)}")


@dataclasses.dataclass
class RunConfig:
    """The top-level scalars."""

    torch_threads: int = 1
    resume: bool = True
    run_dir: str = "outputs/run"

    def __post_init__(self):
        check_field(self.torch_threads >= 1, "torch_threads", f"must be >= 1, got {self.torch_threads}")


@dataclasses.dataclass
class PrimitiveMode:
    """``mode=primitive``: Reacher, transparent task module, the output stage trained and stored."""

    name: str = "primitive"
    linear_gain: float = 3.0
    angular_gain: float = 3.0
    store_dir: str = "modules"

    def __post_init__(self):
        for name in ("linear_gain", "angular_gain"):
            check_field(getattr(self, name) > 0, name, f"must be > 0, got {getattr(self, name)}")


@dataclasses.dataclass
class VanillaMode:
    """``mode=ppo``: the vanilla PPO baseline, trained whole."""

    name: str = "ppo"


MODES = {"primitive": PrimitiveMode, "ppo": VanillaMode}
SECTIONS = {"task", "robot", "mode", "logger", "ppo", "env", "eval", *(f.name for f in dataclasses.fields(RunConfig))}


@dataclasses.dataclass
class Settings:
    """The checked config."""

    run: RunConfig
    ppo: PPOConfig
    env: EnvConfig
    eval: EvalConfig
    logger: LoggerConfig
    mode: PrimitiveMode | VanillaMode
    task_class: type[Task]
    task_limbs: tuple[str, ...]
    task_kwargs: dict[str, Any]
    robot: RobotConfig


def _parse_robot(node: DictConfig) -> RobotConfig:
    try:
        return parse_robot_config(OmegaConf.to_container(node, resolve=True), source="config robot")
    except ValueError as exc:  # RobotConfigError names the field: "config robot: reach: ..."
        raise ConfigError(f"invalid {exc}") from None


def check_config(cfg: DictConfig) -> Settings:
    """Checks every section; raises ConfigError naming the first wrong key or value."""
    unknown = sorted(set(cfg.keys()) - SECTIONS)
    if unknown:
        raise ConfigError(f"invalid config: unknown top-level key(s) {unknown}; known: {sorted(SECTIONS)}")
    mode_name = cfg.mode.get("name") if isinstance(cfg.mode, DictConfig) else None
    if mode_name not in MODES:
        raise ConfigError(f"invalid config mode.name: {mode_name!r}, modes are {sorted(MODES)}")
    task_kwargs = OmegaConf.to_container(cfg.task, resolve=True)
    task_name = task_kwargs.pop("name", None)
    if task_name not in TASKS:
        raise ConfigError(f"invalid config task.name: {task_name!r}, tasks are {sorted(TASKS)}")
    task_class, task_limbs = TASKS[task_name]
    arguments = [p for p in inspect.signature(task_class.__init__).parameters if p not in ("self", "robots")]
    for key in task_kwargs:
        if key not in arguments:
            raise ConfigError(f"invalid config task.{key}: not an argument of {task_class.__name__} ({arguments})")
    top = {k: cfg[k] for k in (f.name for f in dataclasses.fields(RunConfig)) if k in cfg}
    settings = Settings(
        run=load_section("", top, RunConfig), ppo=load_section("ppo", cfg.get("ppo"), PPOConfig),
        env=load_section("env", cfg.get("env"), EnvConfig), eval=load_section("eval", cfg.get("eval"), EvalConfig),
        logger=load_section("logger", cfg.get("logger"), LoggerConfig),
        mode=load_section("mode", cfg.mode, MODES[mode_name]), task_class=task_class, task_limbs=task_limbs,
        task_kwargs=task_kwargs,
        robot=_parse_robot(cfg.robot),
    )
    if settings.ppo.frames_per_batch % settings.env.batch_size:
        raise ConfigError(f"invalid config ppo.frames_per_batch: {settings.ppo.frames_per_batch} is not a multiple "
                          f"of env.batch_size {settings.env.batch_size}")
    if mode_name == "primitive" and task_class is not Reacher:
        raise ConfigError(f"invalid config task.name: mode primitive trains on the reacher task, not {task_name!r}")
    make_task(settings)  # the task checks its own arguments (e.g. a posture's length)
    return settings


def make_task(settings: Settings) -> Task:
    """The task with the configured robot on each of its limbs."""
    try:
        return settings.task_class({limb: settings.robot for limb in settings.task_limbs}, **settings.task_kwargs)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"invalid config task: {exc}") from None


def make_env(settings: Settings, batch_size: int, seed: int) -> UNNEnv:
    """A batched env of the configured task."""
    env = settings.env
    return UNNEnv(make_task(settings), batch_size=batch_size, substeps=env.substeps, nthread=env.nthread, seed=seed)


@dataclasses.dataclass
class ModePolicy:
    """What a mode trains: the actor, its trained stage and parameters, and the output modules to store."""

    actor: torch.nn.Module
    stage: str
    trainable: list[torch.nn.Parameter]
    outputs: dict[str, torch.nn.Module]


def make_policy(mode: PrimitiveMode | VanillaMode, env: UNNEnv) -> ModePolicy:
    """The actor of a mode over the env's limbs."""
    if isinstance(mode, PrimitiveMode):
        limbs = [make_limb_modules(limb) for limb in env.limbs]  # fresh learned output networks
        (limb,) = limbs  # Reacher has one limb
        task_module = make_transparent_task_module(limb.limb, mode.linear_gain, mode.angular_gain)
        actor = make_unn_pipeline(limbs, task_module, trained=keys.OUTPUT_STAGE)
        return ModePolicy(actor, keys.OUTPUT_STAGE, list(limb.output.parameters()), {limb.limb: limb.output})
    task_obs_dim = env.observation_spec[keys.TASK_OBS].shape[-1]
    network = make_vanilla_network([(limb.nq, limb.nv) for limb in env.limbs], task_obs_dim,
                                   sum(limb.action_dim for limb in env.limbs))
    actor = make_vanilla_pipeline(env.limbs, network, trained=True)
    return ModePolicy(actor, keys.VANILLA_STAGE, list(network.parameters()), {})


def store_outputs(policy: ModePolicy, env: UNNEnv, folder: str, robot: RobotConfig, training_config: dict,
                  evaluation: dict) -> list[str]:
    """Saves each trained output network to ``folder`` with its contract; returns the paths."""
    paths = []
    for limb in env.limbs:
        contract = output_contract(limb.name, owner=robot.name, nq=limb.nq, nv=limb.nv, action_dim=limb.action_dim,
                                   control_rate=env.control_rate)
        path = os.path.join(folder, f"{robot.name}_output.unnmod")
        paths.append(save_module(path, policy.outputs[limb.name], contract, owner_kind="robot",
                                 training_config=training_config, evaluation=evaluation))
    return paths


@hydra.main(config_path="conf", config_name="config", version_base="1.3")
def main(cfg: DictConfig) -> None:
    """Trains, evaluates and stores one run; see the module docstring."""
    try:
        settings = check_config(cfg)
    except ConfigError as exc:
        raise SystemExit(f"error: {exc}") from None  # the message, without a traceback
    torch.set_num_threads(settings.run.torch_threads)
    torch.manual_seed(settings.env.seed)
    run_dir = settings.run.run_dir
    config = OmegaConf.to_container(cfg, resolve=True)

    env = make_env(settings, settings.env.batch_size, settings.env.seed)
    policy = make_policy(settings.mode, env)
    critic = make_value_network(env, settings.ppo.critic_hidden)
    logger = make_run_logger(run_dir, settings.logger, exp_name=os.path.basename(os.path.abspath(run_dir)),
                             config=config)
    try:
        result = train(env, policy.actor, critic, policy.stage, policy.trainable, settings.ppo, run_dir, logger,
                       resume=settings.run.resume)
    finally:
        logger.close()
        env.close()
    log.info("trained %d frames in %d batches (%.0f frames/s%s)", result["frames"], result["batches"],
             result["frames_per_s"], f", resumed at {result['resumed_from']}" if result["resumed_from"] else "")
    plot_learning_curve(result["csv"], os.path.join(run_dir, "learning_curve.png"),
                        title=f"{settings.mode.name}: {settings.task_class.name} / {settings.robot.name}")

    eval_env = make_env(settings, settings.eval.batch_size, settings.eval.seed)
    try:
        metric_names = list(eval_env.observation_spec[INFO].keys())
        evaluation = evaluate(eval_env, policy.actor, settings.eval.episodes, metric_names)
    finally:
        eval_env.close()
    with open(os.path.join(run_dir, "eval.json"), "w") as f:
        json.dump(evaluation, f, indent=1)
    log.info("evaluation over %d episodes: %s", evaluation["episodes"],
             ", ".join(f"{k}={v:.4g}" for k, v in evaluation["mean"].items()))

    if isinstance(settings.mode, PrimitiveMode):
        figures = {"episodes": evaluation["episodes"], **evaluation["mean"]}
        training = {**config, "frames": result["frames"]}
        for path in store_outputs(policy, env, os.path.join(run_dir, settings.mode.store_dir), settings.robot,
                                  training, figures):
            log.info("stored %s", path)


if __name__ == "__main__":
    main()
