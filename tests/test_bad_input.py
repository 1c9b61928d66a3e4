"""Property tests: random shapes, dtypes, NaNs and extreme values thrown at env.step.

Every input must give either a clear ActionError or a valid step (finite observations, clipped
values counted) - never a crash inside MuJoCo or torch, never a silent corruption.
"""
import numpy as np
import pytest
import torch
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from unn_rl.envs.robot_config import load_robot_config
from unn_rl.envs.tasks.reacher import Reacher
from unn_rl.envs.tasks.tennis import Tennis
from unn_rl.envs.unn_env import CLIPPED, INFO, ActionError, UNNEnv

BATCH = 3
TRIED: dict[str, int] = {}

special = st.sampled_from([0.0, 1.0, -1.0, 1.0 + 1e-6, 1e30, -1e30, float("nan"), float("inf"), -float("inf"), 1e-300])
values = st.one_of(st.floats(-10, 10, allow_nan=False), special)
shapes = st.one_of(
    st.just((BATCH, 5)),
    st.lists(st.integers(0, 6), min_size=0, max_size=3).map(tuple),
)
dtypes = st.sampled_from([torch.float32, torch.float64, torch.float16, torch.int64, torch.bool, torch.complex64])


@pytest.fixture(scope="module", params=["reacher", "tennis"])
def env(request):
    task = {"reacher": Reacher, "tennis": Tennis}[request.param]
    env = UNNEnv(task({"arm": load_robot_config("kuka")}), batch_size=BATCH)
    yield env
    env.close()
    print(f"\nproperty test on {request.param}: {TRIED.get(request.param, 0)} bad or random actions tried")


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(shape=shapes, dtype=dtypes, fill=st.lists(values, min_size=1, max_size=15))
def test_env_step_refuses_or_steps(env, shape, dtype, fill):
    TRIED[env.task.name] = TRIED.get(env.task.name, 0) + 1
    numel = int(np.prod(shape)) if shape else 1
    data = torch.tensor((fill * (numel // len(fill) + 1))[:numel], dtype=torch.float64).reshape(shape)
    try:
        action = data.to(dtype)
    except (RuntimeError, OverflowError):
        action = data.to(torch.float64)
    td = env.reset()
    try:
        td["arm", "action"] = action
    except RuntimeError as err:  # tensordict itself refuses a value that does not fit the batch
        assert "batch dimension mismatch" in str(err) and "'action'" in str(err)
        return
    try:
        out = env.step(td)
    except ActionError as err:
        assert "arm/action" in str(err)
        return
    assert tuple(action.shape) == (BATCH, 5) and action.dtype.is_floating_point
    assert torch.isfinite(action).all()
    for key in [("next", "arm", "joint_pos"), ("next", "arm", "joint_vel"), ("next", "task_obs"), ("next", "reward")]:
        assert torch.isfinite(out[key]).all(), key
    outside = (action.double().abs() > 1).sum(dim=1).double()
    assert torch.equal(out["next", INFO, CLIPPED].reshape(-1).double(), outside)
    assert np.isfinite(env.physics.state).all()
