"""The shipped experiment configs (conf/experiment): every row composes, the originals pass train.py's checks."""
from __future__ import annotations

from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf, open_dict

from unn_rl.conf import CONF_DIR
from unn_rl.experiment import compose_run_config, settings_from_overrides

EXPERIMENTS = sorted(path.stem for path in Path(CONF_DIR, "experiment").glob("*.yaml"))

# The command lines results/biped/README.md's "A gait clock" (attempt 6b) ran with; its experiment
# config, biped_planar_gait, must compose to the same config.
GAIT_OVERRIDES = [
    "experiment=biped_planar", "task.observe_tilt=true", "robot.actuation.type=intvelocity",
    "+robot.actuation.kp=200", "robot.actuation.kv=10", "ppo.gamma=0.998", "ppo.lmbda=0.99",
    "ppo.reward_scale=0.2", "env.batch_size=64", "ppo.epochs=10", "ppo.minibatch_size=2048",
    "ppo.total_frames=6553600", "task.reward_weights.backward=1.0", "task.gait_period=0.8",
    "task.reward_weights.gait=2.0", "task.reward_weights.lateral=0.0", "task.reward_weights.height=0.2",
]
RIGHT_SERVO = ["limbs.right.actuation.type=intvelocity", "+limbs.right.actuation.kp=200",
               "limbs.right.actuation.kv=10"]


def _compose(overrides, hydra=False):
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        return compose("config", overrides=list(overrides), return_hydra_config=hydra)


def _resolved(overrides):
    """The composed config, its interpolations resolved as in a multirun (the sweep folder in the
    transfer rows' module paths); the run folder, set only once a job runs, left out."""
    cfg = compose_run_config(overrides)
    with open_dict(cfg):
        cfg.pop("run_dir")
    return OmegaConf.to_container(cfg, resolve=True)


@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_every_row_of_a_shipped_experiment_composes_and_its_originals_pass_the_checks(experiment):
    rows = _compose([f"experiment={experiment}"], hydra=True).hydra.sweeper.params["+row"].split(",")
    names = []
    for row in rows:
        cfg = _compose([f"experiment={experiment}", f"+row={row}"])
        if cfg.row.kept_of is None:
            assert settings_from_overrides([f"experiment={experiment}", f"+row={row}"]).robots
        else:
            # A transfer loads its original's stored module, so the original must run before it
            # (the experiments run their rows in order); train.py checks the rest once that exists.
            assert cfg.row.kept_of in names, f"{row}: original {cfg.row.kept_of!r} is not an earlier row"
        names.append(cfg.row.name)
    assert len(set(names)) == len(rows)


@pytest.mark.parametrize("row", ["unn_original", "unn_l12_0", "unn_l12_30", "ppo_original", "ppo_l12_0",
                                 "ppo_l12_100"])
def test_the_gait_experiment_is_the_command_line_its_results_ran_with(row):
    transfer = "_l12_" in row
    by_hand = _compose([*GAIT_OVERRIDES, *(RIGHT_SERVO if transfer else []), f"+row=biped/{row}"])
    shipped = _compose(["experiment=biped_planar_gait", f"+row={'biped_servo' if transfer else 'biped'}/{row}"])
    assert OmegaConf.to_container(shipped) == OmegaConf.to_container(by_hand)
    if transfer:
        assert shipped.limbs.right.name == "leg_type2" and shipped.limbs.right.actuation.type == "intvelocity"


@pytest.mark.parametrize("experiment", ["biped_planar_gait_speed_window_round_no_turn",
                                        "biped_planar_gait_speed_window_round_position_no_turn"])
@pytest.mark.parametrize("row", ["biped/ppo_original", "biped_servo/ppo_l12_0", "biped_servo/ppo_l12_100"])
def test_the_turn_blind_experiments_run_the_round_feet_experiments_ppo_rows(experiment, row):
    turn_blind = _compose([f"experiment={experiment}", f"+row={row}"])
    round_feet = _compose(["experiment=biped_planar_gait_speed_window_round", f"+row={row}"])
    assert OmegaConf.to_container(turn_blind) == OmegaConf.to_container(round_feet)


@pytest.mark.parametrize("row", ["biped_position_no_turn/unn_original", "biped/ppo_original"])
def test_the_0p15_experiment_asks_for_0p15_metres_a_second_and_changes_nothing_else(row):
    meant = _compose(["experiment=biped_planar_gait_speed_window_round_position_no_turn_0p15", f"+row={row}"])
    assert meant.task.target_speed * meant.task.length_unit == pytest.approx(0.15)  # m/s
    assert meant.task.speed_std * meant.task.length_unit == pytest.approx(0.1)
    before = _compose(["experiment=biped_planar_gait_speed_window_round_position_no_turn", f"+row={row}",
                       f"task.target_speed={meant.task.target_speed}", f"task.speed_std={meant.task.speed_std}"])
    assert OmegaConf.to_container(meant) == OmegaConf.to_container(before)


@pytest.mark.parametrize("experiment, changes", [
    ("biped_0p15_actuator_gains", ["env.actuator_gains=[0.7,1.3]"]),
    ("biped_0p15_body_masses", ["env.body_mass_scales=[0.5,1.5]"]),
    ("biped_0p15_speed_only_actuator_gains", ["env.actuator_gains=[0.7,1.3]", "task.reward_weights.forward=0.0",
                                              "task.reward_weights.backward=0.0"]),
    ("biped_0p15_forward_cap_actuator_gains", ["env.actuator_gains=[0.7,1.3]", "task.forward_cap=1.5"]),
    ("biped_0p15_forward_cap_body_masses", ["env.body_mass_scales=[0.5,1.5]", "task.forward_cap=1.5"]),
    ("biped_0p15_forward_cap_wide_actuator_gains", ["env.actuator_gains=[0.5,1.5]", "task.forward_cap=1.5"]),
])
@pytest.mark.parametrize("row", ["biped_position_no_turn/unn_original", "biped_position/unn_l12_0",
                                 "biped/ppo_original", "biped_servo/ppo_l12_0"])
def test_the_0p15_variants_change_only_what_their_configs_name(experiment, changes, row):
    same_folder = "hydra.sweep.dir=multirun/compared"  # each experiment names its own
    variant = _resolved([f"experiment={experiment}", f"+row={row}", same_folder])
    plain = _resolved(["experiment=biped_planar_gait_speed_window_round_position_no_turn_0p15", f"+row={row}",
                       *changes, same_folder])
    assert variant == plain
