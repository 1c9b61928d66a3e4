"""The do-nothing baseline: every limb's action zero, on a run's test episodes.

A learner's figures mean little without what doing nothing earns on the same episodes: on a
velocity-servoed robot a zero action asks each joint to stand still, which the servo yields
from under load; on an integrated-velocity servo it holds the joint's target, so the robot keeps
its start pose as well as its servos can. This builds
the env ``train.py`` would evaluate on from the same overrides (``eval.batch_size``,
``eval.seed``, ``eval.time_limit``, ``eval.episodes``), runs the zero action on it and prints the
mean return, episode length and each metric summed over an episode.

Usage::

    python -m unn_rl.zero_action experiment=biped_planar_gait +row=biped/unn_original [overrides...]
"""
from __future__ import annotations

import argparse

import torch
from tensordict.nn import TensorDictModule

from unn_rl import keys
from unn_rl.envs.unn_env import UNNEnv
from unn_rl.evaluation import evaluate
from unn_rl.experiment import make_test_env, settings_from_overrides


def make_zero_action_policy(env: UNNEnv) -> TensorDictModule:
    """A policy writing each limb's action as zeros.

    Args:
        env: the env whose limbs' action sizes it writes.

    Returns:
        A module reading the task observation (for its batch shape only) and writing every
        limb's action.
    """
    dims = [limb.action_dim for limb in env.limbs]
    return TensorDictModule(lambda obs: tuple(obs.new_zeros(*obs.shape[:-1], d) for d in dims),
                            in_keys=[keys.TASK_OBS], out_keys=[keys.action(limb.name) for limb in env.limbs])


def zero_action_evaluation(overrides: list[str]) -> dict[str, float]:
    """The mean figures of the zero action on the test episodes of ``train.py`` under ``overrides``.

    Args:
        overrides: ``train.py`` overrides; the mode's modules are not built, but a transfer mode
            still wants its stored files: give an original row.

    Returns:
        :func:`~unn_rl.evaluation.evaluate`'s ``mean``: ``return``, ``length``, ``sum/<metric>``
        and ``final/<metric>``.
    """
    settings = settings_from_overrides(overrides)
    env = make_test_env(settings)
    try:
        return evaluate(env, make_zero_action_policy(env), settings.eval.episodes)["mean"]
    finally:
        env.close()


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("overrides", nargs="*", help="train.py overrides that build the env")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    mean = zero_action_evaluation(args.overrides)
    print(", ".join(f"{name} {value:.4g}" for name, value in mean.items() if not name.startswith("final/")))


if __name__ == "__main__":
    main()
