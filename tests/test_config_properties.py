"""Property test: random overrides of the composed config give a clear ConfigError or valid settings.

Overrides are drawn from the real config's keys (and some that do not exist) with values of the
wrong type, out of range, NaN or huge; composing and checking them must never fail with anything
but ConfigError (or Hydra's own override error, which names the override), and what passes must
build.
"""
import math

import pytest
from hydra import compose, initialize_config_dir
from hydra.errors import HydraException
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from omegaconf.errors import OmegaConfBaseException

from unn_rl.conf import CONF_DIR
from unn_rl.config import ConfigError
from unn_rl.experiment import Settings, check_config

KEYS = ["ppo.lr", "ppo.epochs", "ppo.frames_per_batch", "ppo.minibatch_size", "ppo.gamma", "ppo.clip_epsilon",
        "ppo.total_frames", "env.batch_size", "env.substeps", "env.seed", "eval.episodes", "task.time_limit",
        "task.ik_scale", "mode.linear_gain", "mode.output_prior", "mode.tracking_weight", "mode.command_bound",
        "mode.command_space", "torch_threads", "logger.wandb.mode"]
GROUPS = {"robot": ["kuka", "hcl", "leg_type1", "generic3", "r2d2"], "task": ["reacher", "tennis", "nope"],
          "mode": ["primitive", "ppo", "unn", "hcl", "unn_transfer", "bogus"]}
VALUES = st.one_of(
    st.integers(-10**6, 10**6).map(str), st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.sampled_from(["null", "true", "abc", "''", "[1,2]", "{a: 1}", "nan", "-inf", "1e300", "0", "-1"]),
)
TRIED = []


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(choices=st.lists(st.tuples(st.sampled_from(KEYS + ["ppo.lrr", "nosuch.key"]), VALUES), max_size=3),
       groups=st.dictionaries(st.sampled_from(sorted(GROUPS)), st.integers(0, 5), max_size=2))
def test_random_overrides_fail_clearly_or_check(choices, groups):
    overrides = [f"{key}={value}" for key, value in choices]
    overrides += [f"{group}={GROUPS[group][i % len(GROUPS[group])]}" for group, i in groups.items()]
    TRIED.append(overrides)
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        try:
            cfg = compose(config_name="config", overrides=[o if not o.startswith(("ppo.lrr", "nosuch")) else "+" + o
                                                           for o in overrides])
        except (HydraException, OmegaConfBaseException) as err:  # a bad override or group: Hydra names it
            assert str(err)
            return
    cfg.run_dir = "unused"
    try:
        checked = check_config(cfg)
    except ConfigError as err:
        assert str(err).startswith("invalid config")
        return
    assert isinstance(checked, Settings)
    assert checked.ppo.lr > 0 and math.isfinite(checked.ppo.lr)
    assert checked.ppo.frames_per_batch % checked.env.batch_size == 0


def test_report_how_many_overrides_were_tried():
    print(f"\nconfig property test: {len(TRIED)} random override sets tried")


@pytest.mark.parametrize("override, message", [
    ("ppo.lr=inf", "invalid config ppo.lr: must be a finite number, got inf"),
    ("ppo.gamma=nan", "invalid config ppo.gamma: must be in [0, 1], got nan"),
    ("task.time_limit=inf", "invalid config task: time_limit must be a whole number of policy steps >= 1, got inf"),
    ("task.time_limit=2.5", "invalid config task: time_limit must be a whole number of policy steps >= 1, got 2.5"),
    ("task.reward_weights.track=-inf", "invalid config task: reward_weights.track must be a finite number, got -inf"),
])
def test_non_finite_and_fractional_values_are_refused_by_name(override, message):
    # Found by the property test above: these used to pass the checks (lr=inf) or fail deep in
    # the task's constructor with an OverflowError (time_limit=inf).
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        cfg = compose(config_name="config", overrides=["task=tennis", "mode=ppo", override])
    cfg.run_dir = "unused"
    with pytest.raises(ConfigError) as err:
        check_config(cfg)
    assert str(err.value) == message
