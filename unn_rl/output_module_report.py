"""How well each shipped output module tracks effector commands, next to the analytic module.

For every arm and leg robot with a shipped learned output module, that module and the analytic
(damped least squares) one each drive the Reacher under the transparent task module over the same
evaluation episodes (same seed, same batch, the Reacher settings the shipped module was trained
on: legs reach below the hip); the median final position error (m and % of reach) and orientation
error (degrees) of each are printed as a Markdown table and written into the shipped module's
store metadata (``evaluation``).

With ``--candidate ROBOT=PATH`` a stored output module that is not shipped (a new training of
``ROBOT``'s, say) is measured on the same episodes and printed beside them; its figures are not
written anywhere. ``--robots`` limits the table to some robots.

Usage: ``python -m unn_rl.output_module_report [--episodes 100] [--no-update] [--robots leg_type2]
[--candidate leg_type2=RUN/modules/leg_type2_output.unnmod]``.
"""
from __future__ import annotations

import argparse
import os

import numpy as np
import torch

from unn_rl.envs.robot_config import available_robots, load_robot_config
from unn_rl.envs.tasks.reacher import Reacher
from unn_rl.envs.unn_env import UNNEnv
from unn_rl.evaluation import evaluate
from unn_rl.modes import robot_output_contract
from unn_rl.modules.analytic_output import make_analytic_output_module
from unn_rl.modules.transparent import make_transparent_task_module
from unn_rl.pipeline import make_limb_modules, make_unn_pipeline
from unn_rl.store import PRETRAINED_DIR, load_module, read_module, update_evaluation

SEED = 1000
BATCH = 50


def track(robot: str, output, episodes: int) -> dict[str, float]:
    """Median final position and orientation errors of one output module on the Reacher."""
    config = load_robot_config(robot)
    task = dict(read_module(_shipped_path(robot)).provenance["training_config"]["task"])
    task.pop("name")
    env = UNNEnv(Reacher({"arm": config}, **task), batch_size=BATCH, seed=SEED)
    limb = env.limbs[0]
    module = output(env, limb)
    policy = make_unn_pipeline([make_limb_modules(limb, module)], make_transparent_task_module(limb.name), trained=None)
    result = evaluate(env, policy, episodes, ["position_error", "orientation_error"])
    env.close()
    position = float(np.median(result["final"]["position_error"]))
    return {"median_final_position_error_m": position,
            "median_final_position_error_pct_reach": 100 * position / config.reach,
            "median_final_orientation_error_deg": float(np.median(result["final"]["orientation_error"])),
            "episodes": result["episodes"]}


def _shipped_path(robot: str) -> str:
    return os.path.join(PRETRAINED_DIR, f"{robot}_output.unnmod")


def stored(robot: str, path: str):
    """A factory of the learned output module of ``robot`` stored at ``path``."""
    return lambda env, limb: load_module(path, robot_output_contract(limb, robot, env.control_rate))


def shipped(robot: str):
    """A factory of the shipped learned output module of ``robot``."""
    return stored(robot, _shipped_path(robot))


def analytic(env, limb):
    """The analytic output module of a limb."""
    return make_analytic_output_module(limb.chain, limb.robot.config, limb.name)


def main(argv: list[str] | None = None) -> None:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--no-update", action="store_true", help="do not write the figures into the store")
    parser.add_argument("--robots", nargs="+", help="only these robots (default: every one with a shipped module)")
    parser.add_argument("--candidate", action="append", default=[], metavar="ROBOT=PATH",
                        help="also measure the stored output module at PATH on ROBOT (repeatable)")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    robots = [r for r in available_robots() if load_robot_config(r).kind in ("arm", "leg")
              and os.path.isfile(_shipped_path(r))]
    candidates = {}
    for entry in args.candidate:
        robot, sep, path = entry.partition("=")
        if not sep or robot not in robots or not os.path.isfile(path):
            parser.error(f"--candidate {entry!r}: expected ROBOT=PATH with ROBOT one of {robots} "
                         f"and PATH a stored module file")
        candidates.setdefault(robot, []).append(path)
    unknown = sorted(set(args.robots or []) - set(robots))
    if unknown:
        parser.error(f"--robots: no shipped output module for {unknown}; robots with one: {robots}")
    robots = [r for r in robots if r in (args.robots or robots)]
    print("| robot | module | median final position error | median final orientation error |")
    print("|---|---|---|---|")
    for robot in robots:
        learned, reference = track(robot, shipped(robot), args.episodes), track(robot, analytic, args.episodes)
        rows = [("shipped (learned)", learned), ("analytic (DLS)", reference)]
        rows += [(f"candidate `{path}`", track(robot, stored(robot, path), args.episodes))
                 for path in candidates.get(robot, [])]
        for name, figures in rows:
            print(f"| {robot} | {name} | {100 * figures['median_final_position_error_m']:.1f} cm "
                  f"({figures['median_final_position_error_pct_reach']:.1f}% of reach) | "
                  f"{figures['median_final_orientation_error_deg']:.1f} deg |")
        if not args.no_update:
            path = _shipped_path(robot)
            evaluation = dict(read_module(path).provenance["evaluation"])
            evaluation["command_tracking"] = {"learned": learned, "analytic": reference, "seed": SEED,
                                              "command": "python -m unn_rl.output_module_report"}
            update_evaluation(path, evaluation)


if __name__ == "__main__":
    main()
