"""Tasks: arenas, episode starts, task observations, rewards and terminations.

:data:`TASKS` maps each task's config name (``conf/task/<name>.yaml``) to its class.
"""
from unn_rl.envs.tasks.basket_ball import BasketBall
from unn_rl.envs.tasks.biped_walk import BipedWalk
from unn_rl.envs.tasks.cooperative_plank import CooperativeMovePlank, DualArmRaisePlank
from unn_rl.envs.tasks.raise_plank import RaisePlank
from unn_rl.envs.tasks.reacher import Reacher
from unn_rl.envs.tasks.tennis import Tennis

TASKS = {task.name: task for task in (Reacher, Tennis, BipedWalk, RaisePlank, CooperativeMovePlank, DualArmRaisePlank,
                                          BasketBall)}
