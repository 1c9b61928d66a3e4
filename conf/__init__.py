"""Hydra configs shipped with unn_rl (installed as ``unn_rl.conf``)."""
import os

CONF_DIR = os.path.dirname(os.path.abspath(__file__))
ROBOT_CONF_DIR = os.path.join(CONF_DIR, "robot")
