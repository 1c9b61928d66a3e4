"""The training modes of the paper, each a config under ``conf/mode/`` and a policy built here.

=====================  =========================================================  ===============
mode                   what is trained                                            robot modules
=====================  =========================================================  ===============
``primitive``          a robot's output module, on the Reacher, under the         fresh, trained
                       transparent task module (paper 3.2)
``ppo``                the vanilla baseline, whole (3 x 128, tanh)                none
``ppo_transfer``       a trained baseline on a new robot: hidden layers frozen,   none
                       input and output layers re-learned
``unn``                a task module (fresh, or from ``init_task_module``), with  pretrained / analytic
                       a robot's frozen modules
``hcl``                a task module on the HCL virtual robot                     identities
``unn_transfer``       nothing at first (zero-shot evaluation), then optionally   pretrained / analytic
                       the robot modules for a fraction of the original budget,
                       the task module frozen
``recovery_classic``   a new robot's output module against a frozen task module,  fresh, trained
                       with the task reward
``recovery_residual``  the same, with the residual reward of Eq. 15               fresh, trained
=====================  =========================================================  ===============

Robot modules stored by a run, and the pretrained ones under ``modules/pretrained/``, are named
``<robot>_output.unnmod`` (``<robot>_<limb>_output.unnmod`` when a run trains the robot on several
limbs) and written with their limb as :data:`unn_rl.keys.ANY_LIMB`, so they load on any limb of
any task. Task modules are ``<task>_task.unnmod``; baselines
``<task>_vanilla.unnmod``.
"""
from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable

import torch
from tensordict import TensorDictBase

from unn_rl import keys
from unn_rl.config import check_field
from unn_rl.contract import StageContract
from unn_rl.envs.unn_env import UNNEnv
from unn_rl.modules.analytic_output import make_analytic_output_module, position_only_module
from unn_rl.modules.networks import GaussianMLP, build_network
from unn_rl.modules.output_module import make_output_correction, output_contract
from unn_rl.modules.task_module import command_space_of, make_task_network, observes_turn, task_contract
from unn_rl.modules.transparent import make_transparent_task_module
from unn_rl.modules.vanilla import make_vanilla_network, vanilla_in_keys
from unn_rl.pipeline import make_limb_modules, make_unn_pipeline, make_vanilla_pipeline
from unn_rl.recovery import make_residual_reward
from unn_rl.squeeze import make_squeeze_penalty
from unn_rl.store import PRETRAINED_DIR, load_module, read_module
from unn_rl.unrealised import make_unrealised_penalty

# analytic_position: DLS on the effector's position alone, its orientation free (round feet), a
# redundant limb's spare joints pulled towards the task's posture for the limb.
OUTPUT_SOURCES = ("pretrained", "analytic", "analytic_position")
# The prior of the learned correction that fine-tunes each analytic source (a transfer's finetune_fraction).
ANALYTIC_PRIORS = {"analytic": "dls", "analytic_position": "dls_position"}
# The priors of a fresh output module (primitive, recovery); dls_position needs a task's posture,
# so it only corrects an analytic_position module in a transfer.
FRESH_PRIORS = (None, "dls")


@dataclasses.dataclass
class PrimitiveMode:
    """``mode=primitive``: Reacher, transparent task module, the output stage trained and stored.

    Attributes:
        linear_gain: the transparent task module's gain on position error, 1/s.
        angular_gain: its gain on orientation error, 1/s.
        tracking_weight: weight of the command-tracking term (Eq. 15 against the transparent
            module's commands) added to the Reacher's reward; 0 trains on Eq. 6 alone.
        alpha: Eq. 15's normalisation, 1/m.
        angular_weight: metres per radian in Eq. 15's pose distance.
        output_prior: the learned output module's analytic prior: ``"dls"`` (it corrects the
            damped-least-squares module) or None (the paper's plain MLP).
    """

    name: str = "primitive"
    linear_gain: float = 3.0
    angular_gain: float = 3.0
    tracking_weight: float = 1.0
    alpha: float = 50.0
    angular_weight: float = 0.25
    output_prior: str | None = "dls"

    def __post_init__(self):
        _check_prior(self.output_prior)
        for name in ("linear_gain", "angular_gain", "alpha"):
            check_field(getattr(self, name) > 0, name, f"must be > 0, got {getattr(self, name)}")
        for name in ("tracking_weight", "angular_weight"):
            check_field(getattr(self, name) >= 0, name, f"must be >= 0, got {getattr(self, name)}")


@dataclasses.dataclass
class VanillaMode:
    """``mode=ppo``: the vanilla PPO baseline, trained whole."""

    name: str = "ppo"


def _check_prior(prior: str | None) -> None:
    check_field(prior in FRESH_PRIORS, "output_prior", f"must be one of {list(FRESH_PRIORS)}, got {prior!r}")


def _check_source(source: str) -> None:
    check_field(source in OUTPUT_SOURCES or os.path.isdir(source), "output_modules",
                f"must be one of {list(OUTPUT_SOURCES)} or a folder of stored modules, got {source!r}")


def _check_file(path: str | None, field: str) -> None:
    check_field(bool(path), field, "is required: the path of a stored module (.unnmod)")
    check_field(os.path.isfile(path), field, f"no such file {path!r}")


def _check_fraction(fraction: float, original_frames: int) -> None:
    check_field(0 <= fraction <= 10, "finetune_fraction", f"must be in [0, 10], got {fraction}")
    check_field(original_frames >= 1, "original_frames", f"must be >= 1, got {original_frames}")


@dataclasses.dataclass
class CommandTracking:
    """Eq. 15's tracking of a task module's own commands, added to the task reward while it trains.

    A robot carries out a command it can (its modules' business) and does something of its own
    with one it cannot: saturated joints, two effectors holding one object pulling it apart. A
    task module that learns to rely on the latter relies on that robot; tracking makes such
    commands cost, so that the module asks for motions, which any robot's modules can carry out.

    Attributes:
        tracking_weight: weight of the tracking term; 0 trains on the task reward alone.
        alpha: Eq. 15's normalisation, 1/m.
        angular_weight: metres per radian in Eq. 15's pose distance.
    """

    tracking_weight: float = 0.0
    alpha: float = 50.0
    angular_weight: float = 0.25

    def __post_init__(self):
        check_field(self.alpha > 0, "alpha", f"must be > 0, got {self.alpha}")
        for name in ("tracking_weight", "angular_weight"):
            check_field(getattr(self, name) >= 0, name, f"must be >= 0, got {getattr(self, name)}")


@dataclasses.dataclass
class FreshTaskModule(CommandTracking):
    """What a mode that trains a fresh task module sets: tracking, the penalties, the bound.

    Attributes:
        command_bound: each command component lies in [-command_bound, command_bound] of the
            command encoding's range (1: the whole range, 2 m/s and 2 rad/s), as the authors'
            code scaled its UNN's action by a per-task magnitude. The bound is stored with the
            module.
        command_space: ``"twist"`` (the whole 6-D command) or ``"linear"`` (each effector's linear
            velocity only, the angular part zero: for limbs whose output modules were trained to
            place the effector, not to turn it, the legs). Stored with the module.
        observe_turn: whether the task module reads each effector state's orientation encoding;
            false leaves it unread, for effectors whose turn the task does not depend on (round
            feet), where it reports only how a body reaches a point, which differs from body to
            body. Stored with the module.
        squeeze_weight: reward per m/s of two effectors' commanded stretch that they do not carry
            out (:mod:`unn_rl.squeeze`); 0 trains without it. Needs a task of two effectors.
        unrealised_weight: reward per m/s of command the effectors do not carry out, every
            component (:mod:`unn_rl.unrealised`); 0 trains without it.
        tracking_weight, alpha, angular_weight: see :class:`CommandTracking`.
    """

    command_bound: float = 1.0
    command_space: str = "twist"
    observe_turn: bool = True
    squeeze_weight: float = 0.0
    unrealised_weight: float = 0.0

    def __post_init__(self):
        super().__post_init__()
        check_field(0 < self.command_bound <= 1, "command_bound", f"must be in (0, 1], got {self.command_bound}")
        check_field(self.command_space in keys.COMMAND_SPACES, "command_space",
                    f"must be one of {sorted(keys.COMMAND_SPACES)}, got {self.command_space!r}")
        for name in ("squeeze_weight", "unrealised_weight"):
            check_field(getattr(self, name) >= 0, name, f"must be >= 0, got {getattr(self, name)}")


@dataclasses.dataclass
class UNNMode(FreshTaskModule):
    """``mode=unn``: a task module trained with the robot's frozen modules.

    Attributes:
        output_modules: ``"pretrained"`` (the shipped store), ``"analytic"`` (damped least
            squares), ``"analytic_position"`` (damped least squares on the effector's position
            only, spare joints pulled towards the task's posture; needs linear commands) or a
            folder holding ``<robot>_output.unnmod``.
        init_task_module: a stored task module to start from (a warm start, e.g. one trained on one
            body, co-trained on two with ``co_limbs``); None trains a fresh one. Its command bound
            and space, and whether it observes turns, must be the mode's.
        command_bound, command_space, squeeze_weight, unrealised_weight, tracking_weight, alpha,
            angular_weight: see :class:`FreshTaskModule`.
    """

    name: str = "unn"
    output_modules: str = "pretrained"
    init_task_module: str | None = None

    def __post_init__(self):
        super().__post_init__()
        _check_source(self.output_modules)
        check_field(self.output_modules != "analytic_position" or self.command_space == "linear", "command_space",
                    f"must be 'linear' with output_modules 'analytic_position', which places each effector and "
                    f"leaves its turn free; got {self.command_space!r}")
        if self.init_task_module is not None:
            _check_file(self.init_task_module, "init_task_module")


@dataclasses.dataclass
class HCLMode(FreshTaskModule):
    """``mode=hcl``: a fresh task module trained on the HCL virtual robot (identity robot modules).

    Attributes:
        robot: the virtual robot's config, put on every limb of the task.
        command_bound, command_space, squeeze_weight, unrealised_weight, tracking_weight, alpha,
            angular_weight: see :class:`FreshTaskModule`.
    """

    name: str = "hcl"
    robot: str = "hcl"


@dataclasses.dataclass
class UNNTransferMode:
    """``mode=unn_transfer``: a trained task module on another robot's modules.

    Attributes:
        task_module: the stored task module.
        output_modules: where the new robot's modules come from (see :class:`UNNMode`).
        finetune_fraction: fine-tune the robot modules for this fraction of ``original_frames``
            (0: zero-shot only). An analytic module is fine-tuned through a learned correction of
            it that starts at zero (a ``"dls"`` or ``"dls_position"`` prior), stored after.
        original_frames: the original run's training budget.
    """

    name: str = "unn_transfer"
    task_module: str | None = None
    output_modules: str = "pretrained"
    finetune_fraction: float = 0.0
    original_frames: int = 1_000_000

    def __post_init__(self):
        _check_file(self.task_module, "task_module")
        _check_source(self.output_modules)
        _check_fraction(self.finetune_fraction, self.original_frames)


@dataclasses.dataclass
class PPOTransferMode:
    """``mode=ppo_transfer``: a trained baseline on a new robot, hidden layers frozen.

    Attributes:
        vanilla_module: the stored baseline network.
        finetune_fraction: train its new input and output layers for this fraction of
            ``original_frames`` (0: the transferred hidden layers with untrained new layers).
        original_frames: the original run's training budget.
    """

    name: str = "ppo_transfer"
    vanilla_module: str | None = None
    finetune_fraction: float = 1.0
    original_frames: int = 1_000_000

    def __post_init__(self):
        _check_file(self.vanilla_module, "vanilla_module")
        _check_fraction(self.finetune_fraction, self.original_frames)


@dataclasses.dataclass
class RecoveryMode:
    """``mode=recovery_classic`` / ``recovery_residual``: a new robot's modules against a frozen task module.

    Attributes:
        task_module: the stored (original) task module.
        alpha: Eq. 15's normalisation, 1/m (residual only).
        angular_weight: metres per radian of orientation error in Eq. 15's pose distance.
        output_prior: the recovered output module's analytic prior (see :class:`PrimitiveMode`).
    """

    name: str = "recovery_classic"
    task_module: str | None = None
    alpha: float = 50.0
    angular_weight: float = 0.1
    output_prior: str | None = "dls"

    def __post_init__(self):
        _check_prior(self.output_prior)
        check_field(self.name in ("recovery_classic", "recovery_residual"), "name",
                    f"must be recovery_classic or recovery_residual, got {self.name!r}")
        _check_file(self.task_module, "task_module")
        check_field(self.alpha > 0, "alpha", f"must be > 0, got {self.alpha}")
        check_field(self.angular_weight >= 0, "angular_weight", f"must be >= 0, got {self.angular_weight}")


MODES = {
    "primitive": PrimitiveMode, "ppo": VanillaMode, "ppo_transfer": PPOTransferMode, "unn": UNNMode,
    "hcl": HCLMode, "unn_transfer": UNNTransferMode, "recovery_classic": RecoveryMode,
    "recovery_residual": RecoveryMode,
}


@dataclasses.dataclass
class StoredStage:
    """A network a run stores at its end: file name, network and contract."""

    filename: str
    network: torch.nn.Module
    contract: StageContract
    owner_kind: str


@dataclasses.dataclass
class ModePolicy:
    """What a mode runs and trains.

    Attributes:
        actor: the pipeline (trained stage sampled).
        stage: the trained stage.
        trainable: the parameters to optimise.
        stored: what to store at the end of the run.
        train_frames: the training budget when the mode sets it (transfer fractions), else None.
        zero_shot: evaluate before any training (transfer modes).
        batch_transform: applied to each collected batch before PPO (the residual reward).
    """

    actor: torch.nn.Module
    stage: str
    trainable: list[torch.nn.Parameter]
    stored: list[StoredStage]
    train_frames: int | None = None
    zero_shot: bool = False
    batch_transform: Callable[[TensorDictBase], TensorDictBase] | None = None


def robot_output_contract(limb, robot: str, control_rate: float) -> StageContract:
    """The store's contract of a robot's output module (limb-independent)."""
    return output_contract(keys.ANY_LIMB, robot, limb.nq, limb.nv, limb.action_dim, control_rate)


def task_module_contract(env: UNNEnv) -> StageContract:
    """The contract a task module must have to run on this env."""
    return task_contract([limb.name for limb in env.limbs], env.task.name, env.task.task_obs_dim, env.control_rate)


def vanilla_contract(env: UNNEnv) -> StageContract:
    """The contract of a vanilla baseline network on this env."""
    names = [limb.name for limb in env.limbs]
    return StageContract(
        stage=keys.VANILLA_STAGE, owner=env.task.name,
        in_keys=tuple((k, tuple(env.observation_spec[k].shape[-1:])) for k in vanilla_in_keys(names)),
        out_keys=tuple((keys.action(limb.name), (limb.action_dim,)) for limb in env.limbs),
        control_rate=env.control_rate,
    )


def _output_network(env: UNNEnv, limb, source: str, fine_tuned: bool = False):
    """A limb's output module from ``source``: a stored network, the analytic module or the HCL identity.

    With ``fine_tuned``, an analytic source gives a learned correction of it instead, starting at zero.
    """
    if limb.is_virtual or limb.is_base:
        return None  # make_limb_modules gives the HCL identity, or a base's analytic module
    robot = limb.robot.config
    if source in ANALYTIC_PRIORS and fine_tuned:
        return make_output_correction(limb.nq, limb.nv, limb.action_dim, ANALYTIC_PRIORS[source])
    if source == "analytic":
        return make_analytic_output_module(limb.chain, robot, limb.name)
    if source == "analytic_position":
        return make_analytic_output_module(limb.chain, robot, limb.name,
                                           module=position_only_module(limb.chain, robot, env.task.posture(limb.name)))
    folder = PRETRAINED_DIR if source == "pretrained" else source
    path = os.path.join(folder, f"{robot.name}_output.unnmod")
    if not os.path.isfile(path):
        raise FileNotFoundError(f"no stored output module for robot {robot.name!r}: {path} is missing; train one "
                                f"with `python train.py mode=primitive robot={robot.name}`, or use "
                                f"mode.output_modules=analytic")
    return load_module(path, robot_output_contract(limb, robot.name, env.control_rate))


def _robot_modules(env: UNNEnv, source: str, fine_tuned: bool = False) -> list:
    """Every limb's robot modules, the output module from ``source`` (see :func:`_output_network`),
    a learned one's prior attached with the task's posture for the limb."""
    return [make_limb_modules(limb, _output_network(env, limb, source, fine_tuned), posture=env.task.posture(limb.name))
            for limb in env.limbs]


def _stored_outputs(env: UNNEnv, limbs) -> list[StoredStage]:
    learned = [(limb, module) for limb, module in zip(env.limbs, limbs) if isinstance(module.output, GaussianMLP)]
    robots = [limb.robot.config.name for limb, _ in learned]
    stored = []
    for limb, module in learned:
        robot = limb.robot.config.name
        # A robot on several limbs is trained once per limb: name each file after its limb too.
        name = f"{robot}_output.unnmod" if robots.count(robot) == 1 else f"{robot}_{limb.name}_output.unnmod"
        stored.append(StoredStage(name, module.output, robot_output_contract(limb, robot, env.control_rate), "robot"))
    return stored


def _frames(fraction: float, original: int, frames_per_batch: int) -> int:
    return frames_per_batch * math.ceil(fraction * original / frames_per_batch) if fraction > 0 else 0


def make_mode_policy(mode, env: UNNEnv, frames_per_batch: int, keep_intermediate: bool = False,
                     task_network: GaussianMLP | None = None) -> ModePolicy:
    """The actor and what a mode trains and stores, over the env's limbs.

    Args:
        mode: one of the mode dataclasses of :data:`MODES`.
        env: the env the mode runs on.
        frames_per_batch: PPO's batch, to round a transfer's budget to whole batches.
        keep_intermediate: a three-stage pipeline keeps its effector states and commands in its
            output (diagnostics; the modes that need them keep them anyway).
        task_network: ``mode=unn``: the task network to train, shared with another body's policy
            (co-training); None makes a fresh one.
    """
    if task_network is not None and not isinstance(mode, UNNMode):
        raise ValueError(f"a shared task network is for mode 'unn' (co-training), not {mode.name!r}")
    task_file = f"{env.task.name}_task.unnmod"
    if isinstance(mode, PrimitiveMode):
        limbs = [make_limb_modules(limb, prior=mode.output_prior) for limb in env.limbs]
        (limb,) = limbs
        task = make_transparent_task_module(limb.limb, mode.linear_gain, mode.angular_gain)
        tracking = mode.tracking_weight > 0
        actor = make_unn_pipeline(limbs, task, trained=keys.OUTPUT_STAGE, keep_intermediate=tracking or keep_intermediate)
        transform = (make_residual_reward(env, mode.alpha, mode.angular_weight, weight=mode.tracking_weight,
                                          env_reward_weight=1.0) if tracking else None)
        return ModePolicy(actor, keys.OUTPUT_STAGE, list(limb.output.parameters()), _stored_outputs(env, limbs),
                          batch_transform=transform)

    if isinstance(mode, (VanillaMode, PPOTransferMode)):
        network = make_vanilla_network([(limb.nq, limb.nv) for limb in env.limbs], env.task.task_obs_dim,
                                       sum(limb.action_dim for limb in env.limbs))
        actor = make_vanilla_pipeline(env.limbs, network, trained=True)
        trainable = list(network.parameters())
        train_frames = None
        if isinstance(mode, PPOTransferMode):  # after the pipeline, which turns every gradient on
            trainable = _transfer_hidden_layers(read_module(mode.vanilla_module), network)
            train_frames = _frames(mode.finetune_fraction, mode.original_frames, frames_per_batch)
        stored = [StoredStage(f"{env.task.name}_vanilla.unnmod", network, vanilla_contract(env), "task")]
        return ModePolicy(actor, keys.VANILLA_STAGE, trainable, stored, train_frames=train_frames,
                          zero_shot=isinstance(mode, PPOTransferMode))

    if isinstance(mode, (UNNMode, HCLMode)):
        if isinstance(mode, HCLMode) != all(limb.is_virtual for limb in env.effectors):
            raise ValueError(f"mode {mode.name!r} needs {'only' if isinstance(mode, HCLMode) else 'no'} HCL virtual "
                             f"robots (robot=hcl); got {[limb.robot.config.name for limb in env.limbs]}")
        source = getattr(mode, "output_modules", "pretrained")
        limbs = _robot_modules(env, source)
        task = task_network if task_network is not None else _initial_task_network(mode, env)
        transforms = []
        if mode.tracking_weight > 0:
            transforms.append(make_residual_reward(env, mode.alpha, mode.angular_weight, weight=mode.tracking_weight,
                                                   env_reward_weight=1.0))
        if mode.squeeze_weight > 0:
            transforms.append(make_squeeze_penalty(env, mode.squeeze_weight))
        if mode.unrealised_weight > 0:
            transforms.append(make_unrealised_penalty(env, mode.unrealised_weight, mode.angular_weight))
        actor = make_unn_pipeline(limbs, task, trained=keys.TASK_STAGE,
                                  keep_intermediate=bool(transforms) or keep_intermediate)
        transform = _chained(transforms)
        stored = [StoredStage(task_file, task, task_module_contract(env), "task")]
        return ModePolicy(actor, keys.TASK_STAGE, list(task.parameters()), stored, batch_transform=transform)

    task = load_module(mode.task_module, task_module_contract(env))
    if isinstance(mode, UNNTransferMode):
        if mode.output_modules == "analytic_position" and command_space_of(task, len(env.limbs)) != "linear":
            # Known only once the module is read: its angular commands would be dropped unseen.
            raise ValueError(f"mode.task_module {mode.task_module!r} commands 6-D twists, and output_modules "
                             f"'analytic_position' leaves each effector's turn free; use mode.output_modules=analytic "
                             f"or pretrained, or a task module trained with mode.command_space=linear")
        trained = keys.OUTPUT_STAGE if mode.finetune_fraction > 0 else None
        limbs = _robot_modules(env, mode.output_modules, fine_tuned=bool(trained))
        if trained and any(limb.is_virtual for limb in env.limbs):
            raise ValueError("the HCL virtual robot's identity modules have nothing to fine-tune; use fraction 0")
        actor = make_unn_pipeline(limbs, task, trained=trained, keep_intermediate=keep_intermediate)
        trainable = [p for m in limbs if isinstance(m.output, GaussianMLP) for p in m.output.parameters()]
        return ModePolicy(actor, trained or keys.OUTPUT_STAGE, trainable if trained else [],
                          _stored_outputs(env, limbs) if trained else [],
                          train_frames=_frames(mode.finetune_fraction, mode.original_frames, frames_per_batch),
                          zero_shot=True)

    limbs = [make_limb_modules(limb, prior=mode.output_prior) for limb in env.limbs]  # recovery: fresh modules
    residual = mode.name == "recovery_residual"
    actor = make_unn_pipeline(limbs, task, trained=keys.OUTPUT_STAGE, keep_intermediate=residual or keep_intermediate)
    trainable = [p for m in limbs for p in m.output.parameters()]
    transform = make_residual_reward(env, mode.alpha, mode.angular_weight) if residual else None
    return ModePolicy(actor, keys.OUTPUT_STAGE, trainable, _stored_outputs(env, limbs), batch_transform=transform)


def _initial_task_network(mode: UNNMode | HCLMode, env: UNNEnv) -> GaussianMLP:
    """A fresh task network, or the stored one ``mode.init_task_module`` names, checked against the mode."""
    n_limbs = len(env.limbs)
    if getattr(mode, "init_task_module", None) is None:
        return make_task_network(n_limbs, env.task.task_obs_dim, mode.command_bound, mode.command_space,
                                 mode.observe_turn)
    task = load_module(mode.init_task_module, task_module_contract(env))
    stored = {"command_bound": task.output_bound, "command_space": command_space_of(task, n_limbs),
              "observe_turn": observes_turn(task, n_limbs)}
    for field, value in stored.items():
        if value != getattr(mode, field):
            raise ValueError(f"mode.init_task_module {mode.init_task_module!r} was trained with {field} {value!r}, "
                             f"the mode asks for {getattr(mode, field)!r}; set mode.{field}={value}")
    return task


def _chained(transforms: list[Callable[[TensorDictBase], TensorDictBase]]):
    """One batch transform applying ``transforms`` in order, or None for none."""
    if not transforms:
        return None

    def chained(data: TensorDictBase) -> TensorDictBase:
        for transform in transforms:
            data = transform(data)
        return data

    return chained


def _transfer_hidden_layers(stored, network: GaussianMLP) -> list[torch.nn.Parameter]:
    """Copies a stored baseline's hidden layers into ``network`` and freezes them (PPO transfer).

    Returns:
        The parameters left to train: the input and output layers and the log-std.
    """
    if stored.contract.stage != keys.VANILLA_STAGE:
        raise ValueError(f"{stored.path}: is a {stored.contract.stage!r} module, ppo_transfer needs a vanilla one")
    old = build_network(stored.architecture)
    old.load_state_dict(stored.state_dict)
    linear_old = [m for m in old.mlp if isinstance(m, torch.nn.Linear)]
    linear_new = [m for m in network.mlp if isinstance(m, torch.nn.Linear)]
    if [m.weight.shape for m in linear_old[1:-1]] != [m.weight.shape for m in linear_new[1:-1]]:
        raise ValueError(f"{stored.path}: hidden layers {[tuple(m.weight.shape) for m in linear_old[1:-1]]} do not "
                         f"fit the new network's {[tuple(m.weight.shape) for m in linear_new[1:-1]]}")
    for src, dst in zip(linear_old[1:-1], linear_new[1:-1]):
        dst.load_state_dict(src.state_dict())
        dst.requires_grad_(False)
    return [p for p in network.parameters() if p.requires_grad]
