"""The key contract: every tensordict key that crosses a stage boundary is named here, and only here.

Per limb (an arm, a leg, a virtual effector), under the limb's name::

    (limb, "joint_pos")       s^{i,r}  joint positions          (env observation)
    (limb, "joint_vel")       s^{i,r}  joint velocities         (env observation)
    (limb, "effector_state")  s^{i',r} 9-D effector state       (input module -> task module)
    (limb, "command")         o^out    6-D effector command     (task module -> output module)
    (limb, "action")          a^r      joint action             (output module -> env)

and the task observation s^T under ``"task_obs"``. The trained stage samples one flat vector under
``(stage, "sample")`` with its log-probability under ``(stage, "sample_log_prob")``; a router then
splits it into the per-limb keys. PPO's action and log-prob keys point at that pair.

Encodings shared by every robot and task (they are part of each stage's contract):

* effector state: position (3, m), linear velocity (3, m/s), orientation (3) as the rotation vector
  from the effector's home orientation (:mod:`unn_rl.modules.kinematics`), world frame;
* effector command: a twist normalised to [-1, 1]^6; multiply the first three by
  :data:`COMMAND_LINEAR_SCALE` (m/s) and the last three by :data:`COMMAND_ANGULAR_SCALE` (rad/s)
  to get the desired linear and angular effector velocity in the world frame;
* a task module may command only the linear part (command space ``"linear"``): its network
  gives 3 values per effector and the angular part of the command is zero, as for the legs,
  whose output modules learned to place the foot, not to turn it (paper 3.6: the biped's UNN
  sets target positions);
* joint action: joint velocities normalised to [-1, 1]; the env multiplies each by its joint's
  ``max_velocity``. The HCL virtual effector's action is the command itself.
"""
from __future__ import annotations

from tensordict.utils import NestedKey

JOINT_POS = "joint_pos"
JOINT_VEL = "joint_vel"
EFFECTOR_STATE = "effector_state"
COMMAND = "command"
ACTION = "action"
TASK_OBS = "task_obs"
SAMPLE = "sample"
SAMPLE_LOG_PROB = "sample_log_prob"
# A stage's own intermediate keys, under the stage's name: a frozen stage's flat output, and a
# trained stage's distribution parameters. None of them leaves the pipeline unless asked for.
FLAT = "flat"
LOC = "loc"
SCALE = "scale"
# Keys TorchRL itself writes and reads.
REWARD = ("next", "reward")
DONE, TERMINATED, TRUNCATED = "done", "terminated", "truncated"

# Robot modules are stored for this stand-in limb name, so they load onto any limb of any task.
ANY_LIMB = "limb"

# Stages, used as the first element of a stage's sample key.
INPUT_STAGE, TASK_STAGE, OUTPUT_STAGE, VANILLA_STAGE = "input", "task", "output", "vanilla"

EFFECTOR_STATE_DIM = 9
EFFECTOR_TURN = slice(6, 9)  # the orientation encoding's place in an effector state
COMMAND_DIM = 6
COMMAND_LINEAR_SCALE = 2.0  # m/s at command 1
COMMAND_ANGULAR_SCALE = 2.0  # rad/s at command 1
# What a task module's network gives per effector in each command space; the rest of the command is zero.
COMMAND_SPACES = {"twist": COMMAND_DIM, "linear": 3}
EFFECTOR_ENCODING = "pos3-linvel3-rotvec_from_home3-world"
COMMAND_ENCODING = f"twist6-normalised-linear{COMMAND_LINEAR_SCALE}-angular{COMMAND_ANGULAR_SCALE}-world"


def joint_pos(limb: str) -> NestedKey:
    """Key of a limb's joint positions."""
    return (limb, JOINT_POS)


def joint_vel(limb: str) -> NestedKey:
    """Key of a limb's joint velocities."""
    return (limb, JOINT_VEL)


def effector_state(limb: str) -> NestedKey:
    """Key of a limb's 9-D effector state."""
    return (limb, EFFECTOR_STATE)


def command(limb: str) -> NestedKey:
    """Key of a limb's 6-D effector command."""
    return (limb, COMMAND)


def action(limb: str) -> NestedKey:
    """Key of a limb's joint action (the env's action key for that limb)."""
    return (limb, ACTION)


def stage_key(stage: str, name: str) -> NestedKey:
    """Key of one of a stage's own intermediate tensors (``FLAT``, ``LOC``, ``SCALE``)."""
    return (stage, name)


def sample(stage: str) -> NestedKey:
    """Key of the flat sample drawn by the trained stage."""
    return (stage, SAMPLE)


def sample_log_prob(stage: str) -> NestedKey:
    """Key of the log-probability of the trained stage's sample."""
    return (stage, SAMPLE_LOG_PROB)
