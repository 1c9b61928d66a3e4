"""The command-tracking diagnostic: one row per window, the HCL effector carries out its commands, joints at a limit."""
import math

import pytest
import torch
from tensordict import TensorDict

from unn_rl import keys
from unn_rl.command_tracking import command_tracking, limit_shares, limited_joints
from unn_rl.experiment import make_env, settings_from_overrides
from unn_rl.modules.analytic_output import LIMIT_MARGIN


def test_a_free_hcl_effector_carries_out_its_commands():
    # The untrained network's commands depend on the global generator: seeded, the test does not
    # depend on which tests ran before it (run after the pipeline tests, it drew commands of
    # 0.023 m/s, and the first window's difference, 0.005-0.009 m/s over seeds 0-7 whatever the
    # command, was over a quarter of that).
    torch.manual_seed(0)
    table = command_tracking(["task=tennis", "mode=hcl", "env.nthread=1"], steps=30, batch=4, windows=[0, 10])
    header, _, *rows = table.splitlines()
    names = [cell.strip() for cell in header.strip("|").split("|")]
    assert names[:8] == ["steps", "command (m/s)", "reached (m/s)", "difference (m/s)", "angular command (rad/s)",
                         "angular reached (rad/s)", "angular difference (rad/s)", "Eq. 15 tracking"]
    assert "diverged" in names[8:]  # the env's info terms follow
    assert [row.split("|")[1].strip() for row in rows] == ["0-10", "10-30"]
    for row in rows:
        command, reached, difference, turn, turned, turn_difference, tracking = (float(c) for c in row.split("|")[2:9])
        # An untrained network's commands, on a paddle that meets nothing but the ball.
        assert command > 0.01 and difference < 0.25 * command and tracking > 0.9, row
        assert turn > 0.01 and turn_difference < 0.5 * turn, row  # a turn not carried out would differ by about all of it


def test_per_limb_columns_give_each_effectors_own_figures():
    torch.manual_seed(0)
    table = command_tracking(["task=dual_arm_raise_plank", "mode=hcl", "env.nthread=1"], steps=10, batch=2,
                             windows=[0], per_limb=True)
    header, _, row = table.splitlines()
    names = [cell.strip() for cell in header.strip("|").split("|")]
    values = dict(zip(names[1:], (float(cell) for cell in row.strip("|").split("|")[1:])))
    speeds = names[1:7]
    assert names[names.index("diverged") + 2:] == [f"{limb}: {n}" for limb in ("left", "right") for n in speeds]
    # Both effectors equally many: the mean over both is the mean of their own figures (to the rounding).
    for name in ("command (m/s)", "angular command (rad/s)"):
        left, right = values[f"left: {name}"], values[f"right: {name}"]
        assert left != right and abs((left + right) / 2 - values[name]) <= 0.0011, (name, left, right)


def test_limit_columns_name_each_limited_joint_and_count_the_simulations_at_an_end():
    torch.manual_seed(0)
    overrides = ["task=biped_walk", "robot=leg_type1", "+robot@limbs.right=leg_type2", "mode=unn", "env.nthread=1"]
    table = command_tracking(overrides, steps=4, batch=2, windows=[0], limits=True)
    header, _, row = table.splitlines()
    names = [cell.strip() for cell in header.strip("|").split("|")]
    joints = ["left/hip_pitch", "left/hip_roll", "left/knee", "right/hip_pitch", "right/hip_roll", "right/knee",
              "right/ankle"]
    assert names[-len(joints):] == [f"{joint} at a limit" for joint in joints]
    values = [float(cell) for cell in row.strip("|").split("|")[-len(joints):]]
    assert all(0.0 <= v <= 1.0 for v in values)

    settings = settings_from_overrides(overrides)
    env = make_env(settings, 2, seed=0)
    right = env.limbs[1]
    limited = limited_joints(env, right)
    env.close()
    assert [(name, i) for name, i, _, _ in limited] == [(joint, i) for i, joint in enumerate(joints[3:])]
    knee = limited[2]
    assert knee[2:] == pytest.approx((math.radians(-150), 0.0))
    # The knee at its lower end in one simulation of two, just inside the margin in neither.
    q = torch.zeros(2, 4)
    q[:, 2] = torch.tensor([knee[2], knee[2] + LIMIT_MARGIN + 0.01])
    q[:, 0] = 0.3  # inside the hip's range, away from its ends
    data = TensorDict({"next": TensorDict({keys.joint_pos("right"): q}, [2])}, [2])
    figures = limit_shares(right, limited, data)
    assert figures["right/knee at a limit"].item() == 0.5
    # The ankle's range is [0, 150] degrees: 0 is its lower end.
    assert figures["right/ankle at a limit"].item() == 1.0
    assert figures["right/hip_pitch at a limit"].item() == 0.0


def test_state_columns_give_each_effectors_mean_state_and_command_before_the_joints():
    torch.manual_seed(0)
    overrides = ["task=biped_walk", "robot=leg_type1", "+robot@limbs.right=leg_type2", "mode=unn", "env.nthread=1"]
    table = command_tracking(overrides, steps=1, batch=2, windows=[0], states=True, limits=True)
    header, _, row = table.splitlines()
    names = [cell.strip() for cell in header.strip("|").split("|")]
    values = dict(zip(names[1:], (float(cell) for cell in row.strip("|").split("|")[1:])))
    parts = [f"{part} {axis}" for part in ("position", "turn", "command (m/s)") for axis in "xyz"]
    first = names.index("left: position x")
    assert names[first:first + 18] == [f"{limb}: {part}" for limb in ("left", "right") for part in parts]
    assert names[first + 18] == "left/hip_pitch at a limit"
    # One step from the stance: each foot hangs under its hip, its orientation encoding near zero
    # (task.orientation_home is the stance), its command within the encoding's range.
    for limb in ("left", "right"):
        assert -0.5 < values[f"{limb}: position z"] < -0.2
        assert all(abs(values[f"{limb}: turn {axis}"]) < 0.2 for axis in "xyz")
        assert all(abs(values[f"{limb}: command (m/s) {axis}"]) <= keys.COMMAND_LINEAR_SCALE for axis in "xyz")
