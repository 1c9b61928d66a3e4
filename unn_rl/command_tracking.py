"""How much of a UNN policy's effector commands its robot carries out, window by window of an episode.

A task module that works on one robot and not on another often asks for motions the first robot
carried out and the second does not (or the other way round: commands the first could ignore).
This runs a run's policy, as ``train.py`` would build it from the same overrides (a transfer row
with ``mode.task_module=...`` runs a stored task module zero-shot), for ``--steps`` steps of a
batch of test episodes at the mode, and prints one Markdown row per window of steps: the mean
commanded linear effector speed, the speed the effector reached at the next step, the norm of
their difference, the same three for the angular speed (a limb with fewer than six joints cannot
turn its effector as every twist asks; a task module that learned on such a limb was never
held to its angular commands), Eq. 15's tracking value (:mod:`unn_rl.recovery`, with the defaults of
:class:`~unn_rl.modes.CommandTracking`), for a task of two effectors their relative speed along
the line between them, commanded and reached (the *stretch*: holding one object, a commanded
stretch is a squeeze or a pull on it), and the mean of each of the task's reward terms and metrics;
with ``--per-limb``, the six speed figures of each effector alone after them; with
``--states``, each effector's mean state as the task module reads it (its position and
orientation encoding, components along the limb base's axes) and its mean commanded linear
velocity, before the joint columns (a task module that reads a body-specific part of a state,
such as how a leg turns its foot to put it somewhere, commands another body otherwise); with
``--limits``, last, for each limited joint the share of simulations in which it ends the step
within :data:`~unn_rl.modules.analytic_output.LIMIT_MARGIN` (the margin inside which the analytic output
module holds a joint) of an end of its range: a joint at a limit cannot carry out a command that
moves it further, and a stance one robot holds can drive another's joints to their ends.

Usage::

    python -m unn_rl.command_tracking experiment=dual_arm_table3 +row=dual_arm/hcl_bb_0 robot=berkeley_blue \\
        mode.task_module=RUN/modules/dual_arm_raise_plank_task.unnmod [--steps 500 --batch 20 --windows 0,50,150,300]
        [--per-limb] [--states] [--limits]
"""
from __future__ import annotations

import argparse

import torch
from torchrl.envs import ExplorationType, set_exploration_type

from unn_rl import keys
from unn_rl.envs.limb import Limb
from unn_rl.envs.unn_env import INFO, UNNEnv
from unn_rl.experiment import make_env, settings_from_overrides
from unn_rl.modes import CommandTracking, make_mode_policy
from unn_rl.modules.analytic_output import LIMIT_MARGIN
from unn_rl.modules.rotations import matrix_to_rotvec
from unn_rl.recovery import TRACKING, effector_poses, make_residual_reward
from unn_rl.squeeze import effector_motion, stretch


def effector_turn(limb, data, dt: float, poses) -> tuple[torch.Tensor, torch.Tensor]:
    """A limb's commanded and reached angular effector velocity over one step (rad/s, (..., 3)).

    Reached is the rotation from the effector's orientation now to the next one, by forward
    kinematics (``poses``, the limb's :func:`~unn_rl.recovery.effector_poses` of ``data``), as
    Eq. 15 measures it, divided by ``dt``.
    """
    (_, rot), (_, next_rot) = poses
    reached = matrix_to_rotvec(next_rot @ rot.transpose(-1, -2)) / dt
    return data[keys.command(limb.name)][..., 3:].to(rot.dtype) * keys.COMMAND_ANGULAR_SCALE, reached


def _limb_motion(limb, data, dt: float) -> tuple[torch.Tensor, ...]:
    """A limb's position, commanded and reached linear velocity, commanded and reached angular velocity."""
    poses = effector_poses(limb, data)  # one forward-kinematics pair for the linear and angular figures
    return (*effector_motion(limb, data, dt, poses), *effector_turn(limb, data, dt, poses))


def _speed_figures(motions: list[tuple[torch.Tensor, ...]], prefix: str = "") -> dict[str, torch.Tensor]:
    """The linear and angular speed figures of one step, averaged over the given limbs' motions."""
    _, commanded, reached, turn_commanded, turn_reached = (torch.stack(part) for part in zip(*motions))
    figures = {"command (m/s)": commanded.norm(dim=-1).mean(), "reached (m/s)": reached.norm(dim=-1).mean(),
               "difference (m/s)": (commanded - reached).norm(dim=-1).mean(),
               "angular command (rad/s)": turn_commanded.norm(dim=-1).mean(),
               "angular reached (rad/s)": turn_reached.norm(dim=-1).mean(),
               "angular difference (rad/s)": (turn_commanded - turn_reached).norm(dim=-1).mean()}
    return {prefix + name: value for name, value in figures.items()}


def state_figures(limb: Limb, data, motion: tuple[torch.Tensor, ...]) -> dict[str, torch.Tensor]:
    """A limb's mean effector position (m), orientation encoding (rad) and commanded linear velocity (m/s).

    Args:
        limb: the limb.
        data: a policy's output holding the limb's effector state.
        motion: the limb's :func:`_limb_motion` of ``data`` (its position and commanded velocity).

    Returns:
        ``"<limb>: position x"`` and so on, per component, in that order.
    """
    position, commanded, *_ = motion
    parts = {"position": position, "turn": data[keys.effector_state(limb.name)][..., keys.EFFECTOR_TURN],
             "command (m/s)": commanded}
    return {f"{limb.name}: {part} {axis}": values[..., i].mean()
            for part, values in parts.items() for i, axis in enumerate("xyz")}


def limited_joints(env: UNNEnv, limb: Limb) -> list[tuple[str, int, float, float]]:
    """A limb's joints that have a range.

    Args:
        env: the env whose compiled model holds the limb.
        limb: one of ``env.limbs``.

    Returns:
        Per limited joint, in chain order: its compiled name, its index in the limb's joint
        positions (``keys.joint_pos(limb.name)``), and the lower and upper end of its range.
    """
    model = env.model
    positions = list(limb.qpos_indices)
    joints = []
    for name in limb.chain.joint_names:
        joint = model.joint(name)
        if model.jnt_limited[joint.id] and joint.qposadr[0] in positions:
            lower, upper = model.jnt_range[joint.id]
            joints.append((name, positions.index(joint.qposadr[0]), float(lower), float(upper)))
    return joints


def limit_shares(limb: Limb, joints: list[tuple[str, int, float, float]], data) -> dict[str, torch.Tensor]:
    """The share of simulations in which each joint ends a step within :data:`LIMIT_MARGIN` of an end.

    Args:
        limb: the joints' limb.
        joints: its :func:`limited_joints`.
        data: a stepped tensordict (the joint positions are read from ``"next"``).

    Returns:
        ``"<joint> at a limit"`` to a scalar share in [0, 1], per joint.
    """
    q = data["next", keys.joint_pos(limb.name)]
    return {f"{name} at a limit": ((q[..., i] <= lower + LIMIT_MARGIN) | (q[..., i] >= upper - LIMIT_MARGIN)).float().mean()
            for name, i, lower, upper in joints}


def command_tracking(overrides: list[str], steps: int, batch: int, windows: list[int], seed: int = 1000,
                     per_limb: bool = False, states: bool = False, limits: bool = False) -> str:
    """The Markdown table described in the module docstring.

    Args:
        overrides: ``train.py`` overrides that build the policy.
        steps: policy steps to run (episodes restart where they end).
        batch: simulations.
        windows: first step of each window; the last window runs to ``steps``.
        seed: the env's seed (``eval.seed``'s default: the test episodes).
        per_limb: also give the six speed figures of each effector alone (columns ``"<limb>: ..."``,
            after the task's terms).
        states: also give, before the joints' columns, each effector's :func:`state_figures`.
        limits: also give, last, each limited joint's share of simulations at a limit (columns
            ``"<joint> at a limit"``, the joint's compiled name, which begins with its limb's).

    Returns:
        The table, one row per window.
    """
    settings = settings_from_overrides(overrides)
    env = make_env(settings, batch, seed, time_limit=steps)
    policy = make_mode_policy(settings.mode, env, settings.ppo.frames_per_batch, keep_intermediate=True)
    defaults = CommandTracking()
    tracking = make_residual_reward(env, defaults.alpha, defaults.angular_weight, weight=1.0)
    effectors = env.effectors
    joints = [(limb, limited_joints(env, limb)) for limb in env.limbs] if limits else []
    dt = 1.0 / env.control_rate
    per_step = []
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        td = env.reset()
        for _ in range(steps):
            td = policy.actor(td)
            stepped, td = env.step_and_maybe_reset(td)
            motions = [_limb_motion(limb, stepped, dt) for limb in effectors]  # once a step, for every column
            figures = _speed_figures(motions)
            figures["Eq. 15 tracking"] = tracking(stepped.clone())["next", INFO, TRACKING].mean()
            if len(effectors) == 2:
                (first, first_commanded, first_reached, *_), (second, second_commanded, second_reached, *_) = motions
                figures.update({
                    "commanded stretch (m/s)": stretch(first, second, first_commanded, second_commanded).abs().mean(),
                    "reached stretch (m/s)": stretch(first, second, first_reached, second_reached).abs().mean()})
            figures.update({name: value.float().mean() for name, value in stepped["next", INFO].items()})
            for limb, motion in zip(effectors, motions) if per_limb else ():
                figures.update(_speed_figures([motion], prefix=f"{limb.name}: "))
            for limb, motion in zip(effectors, motions) if states else ():
                figures.update(state_figures(limb, stepped, motion))
            for limb, limb_joints in joints:
                figures.update(limit_shares(limb, limb_joints, stepped))
            per_step.append(figures)
    env.close()
    names = list(per_step[0])
    bounds = [w for w in windows if w < steps] + [steps]
    lines = ["| steps | " + " | ".join(names) + " |", "|---" * (len(names) + 1) + "|"]
    for start, end in zip(bounds[:-1], bounds[1:]):
        means = [torch.stack([row[n] for row in per_step[start:end]]).mean().item() for n in names]
        lines.append(f"| {start}-{end} | " + " | ".join(f"{m:.3f}" for m in means) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("overrides", nargs="+", help="train.py overrides that build the policy")
    parser.add_argument("--steps", type=int, default=500)
    parser.add_argument("--batch", type=int, default=20)
    parser.add_argument("--windows", default="0,50,150,300", help="first step of each window")
    parser.add_argument("--per-limb", action="store_true", help="also each effector's speed figures alone")
    parser.add_argument("--states", action="store_true", help="also each effector's mean state and linear command")
    parser.add_argument("--limits", action="store_true", help="also each limited joint's share of simulations at a limit")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    windows = [int(w) for w in args.windows.split(",")]
    print(command_tracking(args.overrides, args.steps, args.batch, windows, per_limb=args.per_limb, states=args.states,
                           limits=args.limits))


if __name__ == "__main__":
    main()
