"""Hydra entry point: every experiment of the paper is one run of this script.

    python train.py                                           # mode=primitive: Reacher on kuka
    python train.py mode=ppo task=tennis robot=kuka           # the vanilla PPO baseline
    python train.py mode=unn task=tennis robot=kuka           # a UNN with Kuka's pretrained modules
    python train.py mode=hcl task=tennis                      # a UNN on the HCL virtual paddle
    python train.py mode=unn_transfer task=tennis robot=berkeley_blue mode.task_module=PATH
    python train.py mode=unn task=tennis robot=kuka +robot@co_limbs.arm=generic3   # one UNN, two bodies
    python train.py hydra.run.dir=outputs/run1                # resumes outputs/run1 if it has a checkpoint

A run folder gets ``checkpoint.pt``, ``progress.csv``, ``learning_curve.png``, ``eval.json``
(and ``eval_zero_shot.json`` for transfers), ``rollout.gif`` (a deterministic rollout), ``wandb/``, the modules it trained under
``modules/`` and ``run_info.json`` (commit, package versions, command, wall time). See :mod:`unn_rl.modes` for what
each mode trains. A run folder whose ``run_info.json`` says it finished is skipped (with
``resume=true``), so a re-launched multirun only runs the jobs that did not finish;
``reevaluate=true`` evaluates finished runs again from their final checkpoints, training nothing
(``python train.py -m experiment=tennis_table1 reevaluate=true``), and notes it in ``run_info.json``.
"""
from __future__ import annotations

import dataclasses
import datetime
import functools
import importlib.metadata
import json
import logging
import os
import platform
import subprocess
import sys
import time

import hydra
import torch
from omegaconf import DictConfig, OmegaConf

from unn_rl.config import ConfigError
from unn_rl.curves import plot_learning_curve
from unn_rl.evaluation import evaluate
from unn_rl.experiment import Settings, check_config, make_env, make_test_env
from unn_rl.modes import ModePolicy, make_mode_policy
from unn_rl.ppo import CoBody, make_task_value_network, make_value_network, train
from unn_rl.run_logging import make_run_logger
from unn_rl.store import save_module
from unn_rl.video import record_rollout

log = logging.getLogger(__name__)
MODULES_DIR = "modules"
VERSIONED_PACKAGES = ("mujoco", "dm_control", "torch", "torchrl", "tensordict", "numpy")
CO_BODY_SEED_OFFSET = 104729  # the co-body's episodes are not the first body's (as the collector workers' 7919)


def run_evaluation(settings: Settings, policy: ModePolicy, path: str) -> dict:
    """Evaluates the policy on its own env (``eval.seed``) and writes the figures as JSON."""
    env = make_test_env(settings)
    try:
        evaluation = evaluate(env, policy.actor, settings.eval.episodes, deterministic=settings.eval.deterministic)
    finally:
        env.close()
    with open(path, "w") as f:
        json.dump(evaluation, f, indent=1)
    log.info("evaluation over %d episodes (%s): %s", evaluation["episodes"], os.path.basename(path),
             ", ".join(f"{k}={v:.4g}" for k, v in evaluation["mean"].items()))
    return evaluation


def _commit() -> str:
    try:
        here = os.path.dirname(os.path.abspath(__file__))
        out = subprocess.run(["git", "-C", here, "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10)
        dirty = subprocess.run(["git", "-C", here, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10).stdout.strip()
        return out.stdout.strip() + ("-dirty" if dirty else "") if out.returncode == 0 else "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def _versions() -> dict[str, str]:
    """The versions of Python and of the packages whose changes move a run's trajectory (MuJoCo's physics among them)."""
    versions = {"python": platform.python_version()}
    for package in VERSIONED_PACKAGES:
        try:
            versions[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            versions[package] = "missing"
    return versions


def _now() -> str:
    return datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")


@hydra.main(config_path="conf", config_name="config", version_base="1.3")
def main(cfg: DictConfig) -> None:
    """Trains, evaluates and stores one run; see the module docstring."""
    info_path = os.path.join(cfg.run_dir, "run_info.json")
    previous = {}  # the run's record, if it has one
    if os.path.isfile(info_path):
        with open(info_path) as f:
            previous = json.load(f)
    finished = "finished" in previous
    if cfg.resume and finished and not cfg.reevaluate:
        log.info("%s finished already; skipped (resume=false runs it again, reevaluate=true evaluates it again)",
                 cfg.run_dir)
        return
    if cfg.reevaluate and not finished:
        raise SystemExit(f"error: reevaluate=true: {cfg.run_dir} has not finished; run it without reevaluate first")
    # The code the run starts with: the tree may move on (a pull, another session's commit) while it runs.
    started, clock, commit = _now(), time.perf_counter(), _commit()
    try:
        settings = check_config(cfg)
        torch.set_num_threads(settings.run.torch_threads)
        torch.manual_seed(settings.env.seed)
        # Co-training splits the simulations between the two bodies (check_config: an even number).
        simulations = settings.env.batch_size // (2 if settings.co_robots else 1)
        env = make_env(settings, simulations, settings.env.seed, training=True)
        policy = make_mode_policy(settings.mode, env, settings.ppo.frames_per_batch)
        co_bodies = []
        if settings.co_robots:
            co_env = make_env(settings, simulations, settings.env.seed + CO_BODY_SEED_OFFSET, training=True,
                              robots=settings.co_robots)
            co_policy = make_mode_policy(settings.mode, co_env, settings.ppo.frames_per_batch,
                                         task_network=policy.stored[0].network)
            co_bodies.append(CoBody(co_env, co_policy.actor, co_policy.batch_transform))
    except (ConfigError, FileNotFoundError, ValueError) as exc:
        raise SystemExit(f"error: {exc}") from None  # the message, without a traceback
    run_dir = settings.run.run_dir
    os.makedirs(run_dir, exist_ok=True)
    config = OmegaConf.to_container(cfg, resolve=True)
    title = f"{settings.mode.name}: {settings.task_class.name} / {settings.robot_names}"

    if policy.zero_shot:
        run_evaluation(settings, policy, os.path.join(run_dir, "eval_zero_shot.json"))
    frames = settings.ppo.total_frames if policy.train_frames is None else policy.train_frames
    result = {"frames": 0}
    if frames > 0:
        ppo = dataclasses.replace(settings.ppo, total_frames=frames)
        if ppo.init_log_std is not None:  # before train() resumes a checkpoint, which then overrides it
            for stage in policy.stored:
                stage.network.log_std.data.fill_(ppo.init_log_std)
        critic = (make_task_value_network if co_bodies else make_value_network)(env, ppo.critic_hidden)
        logger = make_run_logger(run_dir, settings.logger, exp_name=os.path.basename(os.path.abspath(run_dir)),
                                 config=config)
        try:
            factories = [functools.partial(make_env, settings, settings.env.batch_size, settings.env.seed + 7919 * (i + 1),
                                           training=True)
                         for i in range(ppo.collector_workers)]
            result = train(env, policy.actor, critic, policy.stage, policy.trainable, ppo, run_dir, logger,
                           resume=settings.run.resume, batch_transform=policy.batch_transform,
                           env_factories=factories, co_bodies=co_bodies)
        finally:
            logger.close()
        if result["trained_frames"] == 0:  # the checkpoint had reached ppo.total_frames already
            log.info("training had finished: %d frames in %d batches, nothing left to train", result["frames"],
                     result["batches"])
        else:
            log.info("trained %d frames in %d batches (%.0f frames/s%s)", result["frames"], result["batches"],
                     result["frames_per_s"], f", resumed at {result['resumed_from']}" if result["resumed_from"] else "")
        plot_learning_curve(result["csv"], os.path.join(run_dir, "learning_curve.png"), title=title)
    env.close()
    for body in co_bodies:
        body.env.close()

    evaluation = run_evaluation(settings, policy, os.path.join(run_dir, "eval.json"))
    if settings.eval.video:
        video_env = make_test_env(settings, 1)
        try:
            log.info("video %s", record_rollout(video_env, policy.actor, os.path.join(run_dir, "rollout.gif"),
                                                settings.eval.video_steps))
        finally:
            video_env.close()
    figures = {"episodes": evaluation["episodes"], **evaluation["mean"]}
    for stage in policy.stored:
        path = save_module(os.path.join(run_dir, MODULES_DIR, stage.filename), stage.network, stage.contract,
                           owner_kind=stage.owner_kind, training_config={**config, "frames": result["frames"]},
                           evaluation=figures)
        log.info("stored %s", path)
    info = {"commit": commit, "versions": _versions(), "command": [os.path.basename(sys.argv[0]), *sys.argv[1:]],
            "started": started, "finished": _now(), "wall_s": round(time.perf_counter() - clock, 1),
            "frames": result["frames"]}
    if cfg.reevaluate:  # the training's record stays; the new evaluation is noted beside it
        info = {**previous, "reevaluated": info}
    with open(info_path, "w") as f:
        json.dump(info, f, indent=1)
    log.info("results in %s", os.path.abspath(run_dir))


if __name__ == "__main__":
    main()
