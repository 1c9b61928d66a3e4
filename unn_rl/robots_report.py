"""Builds every shipped robot, prints a summary of each and writes a picture of each.

Usage: ``python -m unn_rl.robots_report [--out results/robots]``.
"""
from __future__ import annotations

import argparse
import math
import os

import mujoco
import numpy as np

from unn_rl.envs.arena import attach_robot, make_arena_spec
from unn_rl.envs.robot_builder import EFFECTOR_SITE
from unn_rl.envs.robot_config import RobotConfig, available_robots, load_robot_config
from unn_rl.rendering import render_still

# Legs hang from the hip and the virtual effector floats: lift them clear of the floor.
_DISPLAY_HEIGHT = {"leg": 0.65, "virtual": 0.6}


def display_pose(model: mujoco.MjModel, fraction: float = 0.3) -> np.ndarray:
    """A pose that shows the joints: each limited joint at ``fraction`` of its way to its upper limit."""
    q = model.qpos0.copy()
    for j in range(model.njnt):
        if model.jnt_limited[j]:
            lo, hi = model.jnt_range[j]
            q[model.jnt_qposadr[j]] = max(lo, min(hi, fraction * hi))
    return q


def summarize(config: RobotConfig, model: mujoco.MjModel, data: mujoco.MjData, prefix: str) -> str:
    """A few lines describing a compiled robot."""
    joints = [model.joint(j) for j in range(model.njnt) if model.joint(j).name.startswith(prefix)]
    lines = [f"{config.name} ({config.kind}, {config.dof} DoF): {config.description}"]
    if config.reach is not None:
        lines.append(f"  reach {config.reach:.2f} m, effector {config.effector.type}")
    mass = sum(model.body_mass[b] for b in range(model.nbody) if model.body(b).name.startswith(prefix))
    lines.append(f"  mass {mass:.2f} kg, {model.nu} velocity actuators")
    for joint in joints:
        kind = mujoco.mjtJoint(joint.type[0]).name[6:].lower()
        limits = ""
        if model.jnt_limited[joint.id]:
            lo, hi = model.jnt_range[joint.id]
            limits = f" [{math.degrees(lo):.0f}, {math.degrees(hi):.0f}] deg" if kind == "hinge" else f" [{lo}, {hi}]"
        lines.append(f"  joint {joint.name[len(prefix):]:<10} {kind}{limits}")
    site = data.site(prefix + EFFECTOR_SITE)
    lines.append(f"  effector at {np.round(site.xpos, 3).tolist()} in the display pose")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join("results", "robots"), help="folder for the pictures")
    args = parser.parse_args(argv)
    for name in available_robots():
        config = load_robot_config(name)
        arena = make_arena_spec(name=name)
        robot = attach_robot(arena, config, "r/", pos=(0, 0, _DISPLAY_HEIGHT.get(config.kind, 0.0)))
        model = arena.compile()
        data = mujoco.MjData(model)
        data.qpos[:] = display_pose(model)
        mujoco.mj_forward(model, data)
        path = render_still(model, data, os.path.join(args.out, f"{name}.png"))
        print(summarize(config, model, data, robot.prefix))
        print(f"  picture: {path}\n")


if __name__ == "__main__":
    main()
