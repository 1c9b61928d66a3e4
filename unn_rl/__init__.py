"""unn_rl: Universal Notice Networks on TorchRL, tensordict and MuJoCo.

A policy is three stages joined by the keys in :mod:`unn_rl.keys`: a robot input module
(forward kinematics to an effector state), a robot-agnostic task module (the UNN) and a robot
output module (effector command to joint action). See ``DESIGN.md`` and ``README.md``.
"""
import os as _os

__version__ = "0.1.0"


def _extend_path_for_source_tree() -> None:
    # Installed, setuptools maps envs/, modules/ and conf/ into this package. Run from a source
    # checkout without installing, they sit beside this folder: let the import system find
    # unn_rl.envs, unn_rl.modules and unn_rl.conf there.
    root = _os.path.dirname(_os.path.dirname(_os.path.abspath(__file__)))
    source_tree = _os.path.isfile(_os.path.join(root, "setup.cfg")) and _os.path.isfile(
        _os.path.join(root, "envs", "__init__.py")
    )
    if source_tree and root not in __path__:
        __path__.append(root)


_extend_path_for_source_tree()

# MuJoCo picks its OpenGL backend when first imported. Without a display, default to OSMesa
# (software rendering) so offscreen pictures and videos work on a plain CPU machine.
if not (_os.environ.get("DISPLAY") or _os.environ.get("WAYLAND_DISPLAY")):
    _os.environ.setdefault("MUJOCO_GL", "osmesa")
