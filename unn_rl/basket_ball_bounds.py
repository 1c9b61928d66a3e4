"""What doing nothing and the hand-written catcher keep on Basket-Ball, for every hand pairing of Table 5.

On the Table 5 test episodes (``experiment=basket_ball_table5``: ``eval.seed``, ``eval.time_limit``
steps, one batch of ``eval.episodes`` simulations), two policies per pairing:

* doing nothing: zero action on every limb (the hands hold still, the base stays);
* the hand-written task module of :mod:`unn_rl.modules.basket_catcher`, through the pairing's robot
  modules: the HCL identities, or each arm's shipped learned output module, as the Table 5 transfer
  rows use them.

Prints a Markdown table of the ``kept`` metric (steps with the ball up) and the share of episodes
with a catch (the ball up for longer than the longest flight and half a second).

Usage: ``python -m unn_rl.basket_ball_bounds [--episodes 100]``.
"""
from __future__ import annotations

import argparse

import numpy as np
import torch
from tensordict.nn import TensorDictModule

from unn_rl.evaluation import evaluate
from unn_rl.experiment import make_test_env, settings_from_overrides
from unn_rl.modules.basket_catcher import make_basket_catcher
from unn_rl.output_module_report import shipped
from unn_rl.pipeline import make_limb_modules, make_unn_pipeline
from unn_rl.zero_action import make_zero_action_policy

PAIRINGS = ("hcl_mounted", "kuka", "generic3")
CATCH_MARGIN_S = 0.5  # s past the longest flight


def _catcher(env) -> TensorDictModule:
    limbs = [make_limb_modules(limb, None if limb.is_virtual or limb.is_base else shipped(limb.robot.config.name)(env, limb))
             for limb in env.limbs]
    return make_unn_pipeline(limbs, make_basket_catcher(env.task), trained=None)


def bounds(hands: str, episodes: int | None = None) -> dict[str, dict[str, float]]:
    """``kept`` (mean steps) and the catch share of each policy on one hand pairing.

    Args:
        hands: the robot on both mounts.
        episodes: test episodes; ``eval.episodes`` of the experiment when None.
    """
    settings = settings_from_overrides(["experiment=basket_ball_table5", "mode=ppo", f"robot={hands}"])
    episodes = episodes or settings.eval.episodes
    figures = {}
    for name, make_policy in (("doing nothing", make_zero_action_policy), ("hand-written catcher", _catcher)):
        env = make_test_env(settings, episodes)
        try:
            result = evaluate(env, make_policy(env), episodes, ["kept"])
            # A ball that nothing catches is down soon after its longest flight: up for longer, it was caught.
            caught_after = (env.task.flight_time[1] + CATCH_MARGIN_S) * env.control_rate
            figures[name] = {"kept": result["mean"]["sum/kept"],
                             "caught": float(np.mean(np.asarray(result["sum"]["kept"]) > caught_after))}
        finally:
            env.close()
    return figures


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--episodes", type=int, default=None, help="test episodes (default: eval.episodes)")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    lines = ["| hands | policy | kept (steps) | episodes with a catch |", "|---|---|---|---|"]
    for hands in PAIRINGS:
        for name, figure in bounds(hands, args.episodes).items():
            lines.append(f"| {hands} | {name} | {figure['kept']:.1f} | {100 * figure['caught']:.0f}% |")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
