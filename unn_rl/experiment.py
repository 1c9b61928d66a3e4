"""From a composed Hydra config to checked settings, the task and its env.

Everything is checked before any work: unknown sections, every section's keys and values (their
dataclasses in :mod:`unn_rl.config` and :mod:`unn_rl.modes`), the task's own arguments and the
robots' fit to the task's limbs. A problem raises :class:`~unn_rl.config.ConfigError` naming it.

Robots: ``robot`` is put on every limb of the task; ``limbs.<limb>`` (e.g.
``+robot@limbs.right=berkeley_blue``) overrides it for one limb; ``mode=hcl`` puts its virtual
robot (``mode.robot``) on every limb. ``co_limbs.<limb>`` (e.g. ``+robot@co_limbs.right=leg_type2``)
puts a robot on a second body, which a ``mode=unn`` task module trains on beside the first
(co-training: :class:`~unn_rl.ppo.CoBody`); its limbs not named keep the first body's robots.
"""
from __future__ import annotations

import dataclasses
import inspect
import tempfile
from collections.abc import Callable, Sequence
from typing import Any

from hydra import compose, initialize_config_dir
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf, open_dict

from unn_rl.conf import CONF_DIR
from unn_rl.config import ConfigError, EnvConfig, EvalConfig, LoggerConfig, PPOConfig, RunConfig, load_section
from unn_rl.envs.robot_config import RobotConfig, RobotConfigError, load_robot_config, parse_robot_config
from unn_rl.envs.tasks import TASKS
from unn_rl.envs.tasks.base import Task, TaskInterfaceError
from unn_rl.envs.unn_env import UNNEnv
from unn_rl.modes import MODES, HCLMode

# ``row`` is an experiment's table metadata (see unn_rl.report), read by the report, not here.
SECTIONS = {"task", "robot", "limbs", "co_limbs", "mode", "logger", "ppo", "env", "eval", "row",
            *(f.name for f in dataclasses.fields(RunConfig))}


@dataclasses.dataclass
class Settings:
    """The checked config."""

    run: RunConfig
    ppo: PPOConfig
    env: EnvConfig
    eval: EvalConfig
    logger: LoggerConfig
    mode: Any
    task_class: type[Task]
    task_kwargs: dict[str, Any]
    robots: dict[str, RobotConfig]
    co_robots: dict[str, RobotConfig] | None = None

    @property
    def robot_names(self) -> str:
        """The robots, limb by limb, for names and titles (``kuka`` or ``kuka-berkeley_blue``; a
        co-trained run's second body after a ``+``)."""
        names = "-".join(config.name for config in self.robots.values())
        if self.co_robots:
            names += " + " + "-".join(config.name for config in self.co_robots.values())
        return names


def _parse_robot(node: DictConfig, where: str) -> RobotConfig:
    try:
        return parse_robot_config(OmegaConf.to_container(node, resolve=True), source=f"config {where}")
    except RobotConfigError as exc:  # names the field: "config robot: reach: ..."
        raise ConfigError(f"invalid {exc}") from None


def _limb_robots(cfg: DictConfig, section: str, task_class: type[Task], task_name: str,
                 default: Callable[[str], RobotConfig]) -> dict[str, RobotConfig]:
    """The robot on each of the task's limbs: ``cfg.<section>.<limb>`` where given, else ``default(limb)``."""
    given = dict(cfg.get(section) or {})
    unknown = sorted(set(given) - set(task_class.default_limbs))
    if unknown:
        raise ConfigError(f"invalid config {section}.{unknown[0]}: task {task_name!r} has limbs "
                          f"{list(task_class.default_limbs)}")
    return {limb: _parse_robot(given[limb], f"{section}.{limb}") if limb in given else default(limb)
            for limb in task_class.default_limbs}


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
    task_class = TASKS[task_name]
    arguments = [p for p in inspect.signature(task_class.__init__).parameters if p not in ("self", "robots")]
    for key in task_kwargs:
        if key not in arguments:
            raise ConfigError(f"invalid config task.{key}: not an argument of {task_class.__name__} ({arguments})")
    robots = _limb_robots(cfg, "limbs", task_class, task_name, lambda limb: _parse_robot(cfg.robot, "robot"))
    co_robots = (_limb_robots(cfg, "co_limbs", task_class, task_name, robots.__getitem__)
                 if cfg.get("co_limbs") else None)
    if co_robots is not None and mode_name != "unn":
        raise ConfigError(f"invalid config co_limbs: co-training trains a task module (mode=unn), "
                          f"not mode {mode_name!r}; remove co_limbs")
    mode = load_section("mode", cfg.mode, MODES[mode_name])
    if isinstance(mode, HCLMode):
        try:
            robots = {limb: load_robot_config(mode.robot) for limb in robots}
        except RobotConfigError as exc:
            raise ConfigError(f"invalid config mode.robot: {exc}") from None
    top = {k: cfg[k] for k in (f.name for f in dataclasses.fields(RunConfig)) if k in cfg}
    settings = Settings(
        run=load_section("", top, RunConfig), ppo=load_section("ppo", cfg.get("ppo"), PPOConfig),
        env=load_section("env", cfg.get("env"), EnvConfig), eval=load_section("eval", cfg.get("eval"), EvalConfig),
        logger=load_section("logger", cfg.get("logger"), LoggerConfig),
        mode=mode, task_class=task_class, task_kwargs=task_kwargs,
        robots=robots, co_robots=co_robots,
    )
    if settings.ppo.frames_per_batch % settings.env.batch_size:
        raise ConfigError(f"invalid config ppo.frames_per_batch: {settings.ppo.frames_per_batch} is not a multiple "
                          f"of env.batch_size {settings.env.batch_size}")
    if mode_name == "primitive" and task_name != "reacher":
        raise ConfigError(f"invalid config task.name: mode primitive trains on the reacher task, not {task_name!r}")
    if co_robots is not None and settings.ppo.collector_workers:
        raise ConfigError(f"invalid config ppo.collector_workers: {settings.ppo.collector_workers}; co-training "
                          f"(co_limbs) collects in this process, set it to 0")
    if co_robots is not None and settings.env.batch_size % 2:
        raise ConfigError(f"invalid config env.batch_size: {settings.env.batch_size}; co-training splits the "
                          f"simulations evenly between the two bodies, give an even number")
    make_task(settings)  # the task checks its own arguments and the robots' fit
    if co_robots is not None:
        make_task(settings, co_robots)
    return settings


def compose_run_config(overrides: Sequence[str]) -> DictConfig:
    """The config ``train.py`` composes under these overrides, outside a Hydra run.

    ``${hydra:...}`` interpolations (the transfer rows name their sweep folder) resolve as in a
    run; ``run_dir``, which Hydra sets once a job starts, is left for the caller to set.

    Args:
        overrides: ``train.py`` command-line overrides.

    Returns:
        The config, without its ``hydra`` section.
    """
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=list(overrides), return_hydra_config=True)
    HydraConfig.instance().set_config(cfg)
    with open_dict(cfg):
        cfg.pop("hydra")
    return cfg


def settings_from_overrides(overrides: Sequence[str]) -> Settings:
    """The checked settings ``train.py`` runs with under these overrides, for tools that build its parts.

    Composed by :func:`compose_run_config`; no run folder is made.

    Args:
        overrides: ``train.py`` command-line overrides.

    Returns:
        The settings.
    """
    cfg = compose_run_config(overrides)
    with open_dict(cfg), tempfile.TemporaryDirectory() as run_dir:
        cfg.run_dir = run_dir
        return check_config(cfg)


def make_task(settings: Settings, robots: dict[str, RobotConfig] | None = None) -> Task:
    """The task with the configured robot on each of its limbs, or with ``robots`` (a co-body's)."""
    try:
        return settings.task_class(dict(settings.robots if robots is None else robots), **settings.task_kwargs)
    except TaskInterfaceError as exc:
        raise ConfigError(f"invalid config {'robot' if robots is None else 'co_limbs'}: {exc}") from None
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"invalid config task: {exc}") from None


def make_env(settings: Settings, batch_size: int, seed: int, time_limit: int | None = None,
             training: bool = False, robots: dict[str, RobotConfig] | None = None) -> UNNEnv:
    """A batched env of the configured task.

    Args:
        settings: the checked config.
        batch_size: number of simulations.
        seed: the env's base seed.
        time_limit: episode length in policy steps; the task's own (``task.time_limit``) when None.
        training: a training env, whose first episodes are staggered when ``env.stagger_episodes``
            is set, whose actuators and robot masses are randomised as ``env.actuator_gains``,
            ``env.actuator_lock_probability`` and ``env.body_mass_scales`` say and whose task may
            start episodes in a later phase (:attr:`~unn_rl.envs.tasks.base.Task.training`); test
            envs run whole episodes from the start on the robots as built.
        robots: the robot on each limb; the configured ones when None (a co-body's:
            ``settings.co_robots``).

    Returns:
        The env.
    """
    env = settings.env
    task = make_task(settings, robots)
    if time_limit is not None:
        task.time_limit = int(time_limit)
    task.training = training
    randomization = dict(actuator_gains=tuple(env.actuator_gains),
                         actuator_lock_probability=env.actuator_lock_probability,
                         body_mass_scales=tuple(env.body_mass_scales)) if training else {}
    return UNNEnv(task, batch_size=batch_size, substeps=env.substeps, nthread=env.nthread, seed=seed,
                  stagger=training and env.stagger_episodes, **randomization)


def make_test_env(settings: Settings, batch_size: int | None = None) -> UNNEnv:
    """The env of the run's test episodes: ``eval.seed``, ``eval.time_limit``, the robots as built.

    Args:
        settings: the checked config.
        batch_size: number of simulations; ``eval.batch_size`` when None.

    Returns:
        The env.
    """
    size = settings.eval.batch_size if batch_size is None else batch_size
    return make_env(settings, size, settings.eval.seed, settings.eval.time_limit)
