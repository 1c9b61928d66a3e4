"""Offscreen pictures and rollout videos of MuJoCo scenes (OSMesa without a GPU: ``MUJOCO_GL=osmesa``)."""
from __future__ import annotations

import os
from collections.abc import Iterable

import mujoco
import numpy as np


def scene_camera(model: mujoco.MjModel, data: mujoco.MjData, distance: float | None = None,
                 azimuth: float = 135.0, elevation: float = -20.0) -> mujoco.MjvCamera:
    """A free camera looking at the centre of the scene's bodies.

    Args:
        model: compiled model.
        data: its forward-computed state.
        distance: camera distance; from the bodies' extent when None.
        azimuth: camera azimuth in degrees.
        elevation: camera elevation in degrees.
    """
    camera = mujoco.MjvCamera()
    bodies = data.xpos[1:] if model.nbody > 1 else data.xpos
    camera.lookat[:] = bodies.mean(axis=0)
    camera.distance = distance or max(1.5, 2.5 * float(np.ptp(bodies, axis=0).max()))
    camera.azimuth, camera.elevation = azimuth, elevation
    return camera


def render_frames(model: mujoco.MjModel, states: Iterable[mujoco.MjData], camera: mujoco.MjvCamera,
                  width: int = 320, height: int = 240) -> list[np.ndarray]:
    """One RGB frame per state, all from the same camera."""
    renderer = mujoco.Renderer(model, height=height, width=width)
    try:
        frames = []
        for data in states:
            renderer.update_scene(data, camera=camera)
            frames.append(renderer.render().copy())
        return frames
    finally:
        renderer.close()  # an unclosed renderer prints an error at interpreter exit


def render_still(model: mujoco.MjModel, data: mujoco.MjData, path: str, width: int = 480, height: int = 360,
                 distance: float | None = None, azimuth: float = 135.0, elevation: float = -20.0) -> str:
    """Renders one frame of ``data`` from :func:`scene_camera` and writes it as PNG; returns the path."""
    import matplotlib.image

    mujoco.mj_forward(model, data)
    (pixels,) = render_frames(model, [data], scene_camera(model, data, distance, azimuth, elevation), width, height)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    matplotlib.image.imsave(path, pixels)
    return path


def write_gif(frames: list[np.ndarray], path: str, fps: float) -> str:
    """Writes frames as an animated GIF (Pillow ships with matplotlib; no ffmpeg needed)."""
    from PIL import Image

    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    images = [Image.fromarray(frame) for frame in frames]
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0)
    return path
