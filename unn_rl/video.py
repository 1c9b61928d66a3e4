"""A rollout video of a policy: one simulation of the env, deterministic actions, as a GIF."""
from __future__ import annotations

import mujoco
import torch
from tensordict.nn import TensorDictModule
from torchrl.envs import ExplorationType, set_exploration_type

from unn_rl.envs.unn_env import UNNEnv
from unn_rl.rendering import render_frames, scene_camera, write_gif


def record_rollout(env: UNNEnv, policy: TensorDictModule, path: str, steps: int, every: int = 2,
                   azimuth: float = 70.0, elevation: float = -15.0) -> str:
    """Runs ``policy`` for ``steps`` policy steps on simulation 0 of ``env`` and writes a GIF.

    Episodes that end are reset and the recording goes on, so a video shows several episodes. The
    camera follows the task's ``camera_body`` when it names one.

    Args:
        env: the env (any batch size; simulation 0 is filmed).
        policy: the pipeline, run at its deterministic sample.
        path: the GIF to write.
        steps: policy steps to record.
        every: keep one frame every this many policy steps.
        azimuth: camera azimuth in degrees.
        elevation: camera elevation in degrees.

    Returns:
        The path written.
    """
    states = []
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        td = env.reset()
        for step in range(steps):
            td, td_next = env.step_and_maybe_reset(policy(td))
            if step % every == 0:
                states.append(env.physics.data_for(0))
            td = td_next
    camera = scene_camera(env.model, states[0], azimuth=azimuth, elevation=elevation)
    if env.task.camera_body is not None:
        camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
        camera.trackbodyid = env.model.body(env.task.camera_body).id
    frames = render_frames(env.model, states, camera)
    return write_gif(frames, path, fps=env.control_rate / every)


