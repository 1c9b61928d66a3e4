"""Offscreen pictures of MuJoCo scenes (OSMesa on machines without a GPU: ``MUJOCO_GL=osmesa``)."""
from __future__ import annotations

import os

import mujoco
import numpy as np


def render_still(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    path: str,
    width: int = 480,
    height: int = 360,
    distance: float | None = None,
    azimuth: float = 135.0,
    elevation: float = -20.0,
) -> str:
    """Renders one frame from a free camera looking at the scene's centre and writes it as PNG.

    Args:
        model: compiled model.
        data: its state (``mj_forward`` is called on it).
        path: PNG file to write; folders are created.
        width: image width in pixels.
        height: image height in pixels.
        distance: camera distance; the model's extent when None.
        azimuth: camera azimuth in degrees.
        elevation: camera elevation in degrees.

    Returns:
        The path written.
    """
    import matplotlib.image

    mujoco.mj_forward(model, data)
    camera = mujoco.MjvCamera()
    bodies = data.xpos[1:] if model.nbody > 1 else data.xpos
    camera.lookat[:] = bodies.mean(axis=0)
    camera.distance = distance or max(1.5, 2.5 * float(np.ptp(bodies, axis=0).max()))
    camera.azimuth, camera.elevation = azimuth, elevation
    renderer = mujoco.Renderer(model, height=height, width=width)
    try:
        renderer.update_scene(data, camera=camera)
        pixels = renderer.render()
    finally:
        # An unclosed renderer prints an error at interpreter exit.
        renderer.close()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    matplotlib.image.imsave(path, pixels)
    return path
