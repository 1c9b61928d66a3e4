"""The command-tracking diagnostic: one row per window, and the HCL effector carries out its commands."""
import torch

from unn_rl.command_tracking import command_tracking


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
