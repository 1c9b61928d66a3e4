"""Pipeline assembly: per-limb input modules, one task module, per-limb output modules, composed
into one TensorDictSequential (paper Eq. 4; Fig. 5 for several limbs).

Exactly one stage is trained (sampled) at a time, chosen by the training mode: ``"task"`` (UNN and
HCL training), ``"output"`` (the Reacher primitive, fine-tuning, module recovery) or ``None``
(evaluation: everything deterministic). PPO's action and log-prob keys are
:func:`ppo_keys` of that stage. Only the env's action keys (and the trained stage's sample and
log-prob) leave the pipeline unless ``keep_intermediate`` is set.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Sequence

from tensordict.nn import ProbabilisticTensorDictSequential, TensorDictModule, TensorDictSequential
from tensordict.utils import NestedKey

from unn_rl import keys
from unn_rl.envs.limb import Limb
from unn_rl.modules.analytic_output import make_analytic_output_module
from unn_rl.modules.input_module import make_input_module
from unn_rl.modules.networks import GaussianMLP
from unn_rl.modules.output_module import (
    ConcatenatedHeads,
    attach_output_prior,
    make_frozen_output_module,
    make_identity_output_module,
    make_output_network,
    output_in_keys,
)
from unn_rl.modules.task_module import command_space_of, task_in_keys
from unn_rl.modules.vanilla import vanilla_in_keys
from unn_rl.routing import network_stage

TRAINED_STAGES = (None, keys.TASK_STAGE, keys.OUTPUT_STAGE)


@dataclasses.dataclass
class LimbModules:
    """One limb's robot modules.

    Attributes:
        limb: the limb's name.
        input: its input module (FK).
        output: a learned output network (trainable) or a fixed module (analytic, identity).
    """

    limb: str
    input: TensorDictModule
    output: GaussianMLP | TensorDictModule


def ppo_keys(stage: str) -> tuple[NestedKey, NestedKey]:
    """PPO's (action, log-prob) keys when ``stage`` is the trained one."""
    return keys.sample(stage), keys.sample_log_prob(stage)


def make_limb_modules(
    limb: Limb,
    output: GaussianMLP | TensorDictModule | None = None,
    prior: str | None = None,
    posture: Sequence[float] | None = None,
) -> LimbModules:
    """A limb's robot modules.

    Args:
        limb: the env's limb.
        output: its output module; when None, a fresh learned network (the identity for the HCL
            virtual robot, the analytic module for a mobile base).
        prior: the fresh network's analytic prior (None or ``"dls"``); a given network's prior, if
            it has one, is attached from this limb's chain either way.
        posture: the task's posture for this limb, which a ``"dls_position"`` prior pulls towards.
    """
    if output is None and limb.is_virtual:
        output = make_identity_output_module(limb.name)
    elif output is None and limb.is_base:
        # A holonomic base's Jacobian is constant and well conditioned: DLS realises its planar
        # twist exactly, so there is nothing to learn.
        output = make_analytic_output_module(limb.chain, limb.robot.config, limb.name)
    elif output is None:
        output = make_output_network(limb.nq, limb.nv, limb.action_dim, prior=prior)
    if isinstance(output, GaussianMLP):
        attach_output_prior(output, limb.chain, limb.robot.config, posture)
    return LimbModules(limb=limb.name, input=make_input_module(limb.name, limb.chain), output=output)


def make_unn_pipeline(
    limbs: Sequence[LimbModules],
    task: GaussianMLP | TensorDictModule,
    trained: str | None,
    keep_intermediate: bool = False,
) -> TensorDictSequential:
    """Composes the three stages.

    Args:
        limbs: each limb's robot modules, in the order the task module expects them.
        task: the task network (trainable) or a fixed task module (the Reacher's transparent one).
        trained: which stage is sampled: ``"task"``, ``"output"`` or None. The networks of the
            other stages are frozen (``requires_grad`` off).
        keep_intermediate: keep effector states, commands and stage outputs in the result.

    Returns:
        A ProbabilisticTensorDictSequential when a stage is trained (PPO's actor), else a
        TensorDictSequential.
    """
    if trained not in TRAINED_STAGES:
        raise ValueError(f"trained stage must be one of {TRAINED_STAGES}, got {trained!r}")
    names = [m.limb for m in limbs]
    modules: list = [m.input for m in limbs]

    if isinstance(task, GaussianMLP):
        task.requires_grad_(trained == keys.TASK_STAGE)
        per_limb = keys.COMMAND_SPACES[command_space_of(task, len(names))]
        modules += network_stage(task, keys.TASK_STAGE, task_in_keys(names), [keys.command(n) for n in names],
                                 [per_limb] * len(names), trained=trained == keys.TASK_STAGE,
                                 pad_to=keys.COMMAND_DIM if per_limb < keys.COMMAND_DIM else None)
    elif trained == keys.TASK_STAGE:
        raise ValueError("the task stage is trained, but the task module given is a fixed module, not a network")
    else:
        modules.append(task)

    if trained == keys.OUTPUT_STAGE:
        # Every learned output module is trained together; fixed ones (a mobile base's) run as they are.
        learned = [m for m in limbs if isinstance(m.output, GaussianMLP)]
        if not learned:
            raise ValueError(f"the output stage is trained, but every limb of {names} has a fixed output module")
        modules += [m.output for m in limbs if m not in learned]
        networks = [m.output for m in learned]
        for net in networks:
            net.requires_grad_(True)
        modules += network_stage(ConcatenatedHeads(networks), keys.OUTPUT_STAGE,
                                 [k for m in learned for k in output_in_keys(m.limb)],
                                 [keys.action(m.limb) for m in learned], [net.out_dim for net in networks], trained=True)
    else:
        for m in limbs:
            if isinstance(m.output, GaussianMLP):
                m.output.requires_grad_(False)
                modules.append(make_frozen_output_module(m.limb, m.output))
            else:
                modules.append(m.output)

    return _compose(modules, [keys.action(n) for n in names], trained, keep_intermediate)


def make_vanilla_pipeline(
    limbs: Sequence[Limb], network: GaussianMLP, trained: bool, keep_intermediate: bool = False
) -> TensorDictSequential:
    """The vanilla PPO baseline as a pipeline: one network from the full observation to every action.

    Args:
        limbs: the env's limbs, in order.
        network: the baseline network (:func:`unn_rl.modules.vanilla.make_vanilla_network`).
        trained: sample its output (training) or run it deterministically (evaluation).
        keep_intermediate: keep the network's own output keys in the result.
    """
    names = [limb.name for limb in limbs]
    network.requires_grad_(trained)
    modules = network_stage(network, keys.VANILLA_STAGE, vanilla_in_keys(names), [keys.action(n) for n in names],
                            [limb.action_dim for limb in limbs], trained=trained)
    return _compose(modules, [keys.action(n) for n in names], keys.VANILLA_STAGE if trained else None,
                    keep_intermediate)


def _compose(modules: list, action_keys: list, trained: str | None, keep_intermediate: bool) -> TensorDictSequential:
    selected = None if keep_intermediate else action_keys + (list(ppo_keys(trained)) if trained else [])
    if trained:
        return ProbabilisticTensorDictSequential(*modules, selected_out_keys=selected)
    return TensorDictSequential(*modules, selected_out_keys=selected)
