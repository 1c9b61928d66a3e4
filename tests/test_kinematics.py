"""Torch FK against MuJoCo's own kinematics, for every shipped robot placed off the origin."""
import copy
import pickle

import mujoco
import numpy as np
import pytest
import torch

from unn_rl.envs.arena import attach_robot, make_arena_spec
from unn_rl.envs.robot_builder import EFFECTOR_SITE
from unn_rl.envs.robot_config import available_robots, load_robot_config
from unn_rl.modules.kinematics import KinematicChain
from unn_rl.modules.rotations import matrix_to_quat, quat_to_matrix

N_STATES = 200


def random_state(model: mujoco.MjModel, rng: np.random.Generator) -> np.ndarray:
    """A random qpos: uniform within joint limits, random unit quaternions for free joints."""
    q = model.qpos0.copy()
    for j in range(model.njnt):
        adr = model.jnt_qposadr[j]
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            quat = rng.normal(size=4)
            q[adr : adr + 7] = np.concatenate([rng.uniform(-1, 1, 3), quat / np.linalg.norm(quat)])
        elif model.jnt_limited[j]:
            q[adr] = rng.uniform(*model.jnt_range[j])
        else:
            q[adr] = rng.uniform(-np.pi, np.pi)
    return q


@pytest.fixture(params=available_robots())
def placed_robot(request):
    arena = make_arena_spec()
    robot = attach_robot(arena, load_robot_config(request.param), "r/", pos=(0.3, -0.2, 0.1), yaw=0.7)
    model = arena.compile()
    return model, KinematicChain(model, robot.name(EFFECTOR_SITE), dtype=torch.float64)


def test_fk_matches_mujoco(placed_robot):
    model, chain = placed_robot
    data = mujoco.MjData(model)
    rng = np.random.default_rng(0)
    site = model.site(chain.tip_site).id
    qs, qvels, positions, rotations, velocities, jacobians = [], [], [], [], [], []
    for _ in range(N_STATES):
        data.qpos[:] = random_state(model, rng)
        data.qvel[:] = rng.normal(size=model.nv)
        mujoco.mj_forward(model, data)
        jac_pos, jac_rot = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        mujoco.mj_jacSite(model, data, jac_pos, jac_rot, site)
        velocity = np.zeros(6)  # [angular, linear] in the world frame
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, site, velocity, 0)
        qs.append(data.qpos[chain.qpos_indices.numpy()].copy())
        qvels.append(data.qvel[chain.dof_indices.numpy()].copy())
        positions.append(data.site_xpos[site].copy())
        rotations.append(data.site_xmat[site].reshape(3, 3).copy())
        velocities.append(velocity.copy())
        jacobians.append(np.vstack([jac_pos, jac_rot])[:, chain.dof_indices.numpy()])
    # One batched call for all states.
    pos, rot, jac = chain.pose_and_jacobian(torch.tensor(np.array(qs)))
    state = chain.effector_state(torch.tensor(np.array(qs)), torch.tensor(np.array(qvels)))
    np.testing.assert_allclose(pos.numpy(), np.array(positions), atol=1e-5)
    np.testing.assert_allclose(rot.numpy(), np.array(rotations), atol=1e-5)
    np.testing.assert_allclose(jac.numpy(), np.array(jacobians), atol=1e-5)
    np.testing.assert_allclose(state[:, 3:6].numpy(), np.array(velocities)[:, 3:], atol=1e-5)
    angular = torch.einsum("bij,bj->bi", jac[:, 3:], torch.tensor(np.array(qvels)))
    np.testing.assert_allclose(angular.numpy(), np.array(velocities)[:, :3], atol=1e-5)
    np.testing.assert_allclose(state[:, :3].numpy(), np.array(positions), atol=1e-5)


def test_fk_is_differentiable(placed_robot):
    model, chain = placed_robot
    q = torch.tensor(random_state(model, np.random.default_rng(1))[chain.qpos_indices.numpy()], requires_grad=True)
    qvel = torch.ones(chain.nv, dtype=torch.float64)
    chain.effector_state(q, qvel).sum().backward()
    assert torch.isfinite(q.grad).all() and q.grad.abs().sum() > 0


def test_orientation_encoding_is_zero_at_home_and_continuous(placed_robot):
    model, chain = placed_robot
    home = torch.tensor(model.qpos0[chain.qpos_indices.numpy()])
    _, rot = chain(home)
    assert chain.orientation_encoding(rot).abs().max() < 1e-9
    # A smooth joint path through 170 degrees of effector rotation: no jump between small steps.
    rng = np.random.default_rng(2)
    start = random_state(model, rng)[chain.qpos_indices.numpy()]
    end = random_state(model, rng)[chain.qpos_indices.numpy()]
    path = torch.tensor(np.linspace(start, end, 400))
    if chain.nq == 7:  # free joint: interpolated quaternions must stay unit
        path[:, 3:] = path[:, 3:] / path[:, 3:].norm(dim=-1, keepdim=True)
    _, rots = chain(path)
    codes = chain.orientation_encoding(rots)
    angles = codes.norm(dim=-1)
    steps = (codes[1:] - codes[:-1]).norm(dim=-1)
    far = (angles[1:] > 0.95 * np.pi) | (angles[:-1] > 0.95 * np.pi)
    assert steps[~far].max() < 0.2


def test_a_home_posture_moves_where_the_orientation_encoding_is_zero(placed_robot):
    model, chain = placed_robot
    posture = random_state(model, np.random.default_rng(3))[chain.qpos_indices.numpy()]
    moved = KinematicChain(model, chain.tip_site, dtype=torch.float64, home_qpos=posture)
    _, rot = chain(torch.tensor(posture))
    assert moved.orientation_encoding(rot).abs().max() < 1e-9
    assert torch.allclose(moved.home_rot, rot, atol=1e-12)
    with pytest.raises(ValueError, match=f"home_qpos of the chain to {chain.tip_site!r} needs {chain.nq} values"):
        KinematicChain(model, chain.tip_site, home_qpos=posture[:-1])


def test_rotation_helpers_round_trip():
    quats = torch.nn.functional.normalize(torch.randn(500, 4, dtype=torch.float64), dim=-1)
    quats = quats * torch.sign(quats[:, :1])
    np.testing.assert_allclose(matrix_to_quat(quat_to_matrix(quats)).numpy(), quats.numpy(), atol=1e-9)


def test_unknown_site_is_named():
    model = make_arena_spec().compile()
    with pytest.raises(ValueError, match="tip site 'nope'"):
        KinematicChain(model, "nope")


def _kuka_chain(dtype=torch.float32) -> tuple[mujoco.MjModel, KinematicChain]:
    arena = make_arena_spec()
    robot = attach_robot(arena, load_robot_config("kuka"), "r/")
    model = arena.compile()
    return model, KinematicChain(model, robot.name(EFFECTOR_SITE), dtype=dtype)


def test_pose_and_jacobian_reuses_the_result_of_the_same_unchanged_tensor():
    model, chain = _kuka_chain()
    rng = np.random.default_rng(3)
    q = torch.tensor(np.array([random_state(model, rng)[chain.qpos_indices.numpy()] for _ in range(8)]),
                     dtype=torch.float32)
    first = chain.pose_and_jacobian(q)
    assert all(a is b for a, b in zip(chain.pose_and_jacobian(q), first))
    # The same values in another tensor are computed afresh, to the same figures.
    again = chain.pose_and_jacobian(q.clone())
    assert again[0] is not first[0]
    for a, b in zip(again, first):
        torch.testing.assert_close(a, b, rtol=0, atol=0)
    # An in-place change of the tensor is seen.
    q = q.clone()
    before = chain.pose_and_jacobian(q)
    q.add_(0.1)
    after = chain.pose_and_jacobian(q)
    fresh = chain.pose_and_jacobian(q.clone())
    assert not torch.equal(after[0], before[0])
    for a, b in zip(after, fresh):
        torch.testing.assert_close(a, b, rtol=0, atol=0)


def test_pose_and_jacobian_builds_a_graph_for_every_call_that_needs_one():
    model, chain = _kuka_chain(torch.float64)
    q = torch.tensor(random_state(model, np.random.default_rng(4))[chain.qpos_indices.numpy()], requires_grad=True)
    grads = []
    for _ in range(2):
        _, _, jac = chain.pose_and_jacobian(q)
        (grad,) = torch.autograd.grad(jac.sum(), q)
        grads.append(grad)
    torch.testing.assert_close(grads[0], grads[1], rtol=0, atol=0)


def test_a_chain_copied_or_cast_after_a_call_computes_its_own_result():
    model, chain = _kuka_chain()
    q = torch.tensor(model.qpos0[chain.qpos_indices.numpy()], dtype=torch.float32)[None]
    chain.pose_and_jacobian(q)
    double = copy.deepcopy(chain).double()
    assert double.pose_and_jacobian(q)[2].dtype == torch.float64
    restored = pickle.loads(pickle.dumps(chain))
    torch.testing.assert_close(restored.pose_and_jacobian(q)[2], chain.pose_and_jacobian(q)[2], rtol=0, atol=0)
    assert chain.double().pose_and_jacobian(q)[2].dtype == torch.float64
