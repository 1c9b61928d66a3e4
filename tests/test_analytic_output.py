"""The DLS output module: its key contract, closed-loop twist tracking in MuJoCo, velocity and joint limits."""
import mujoco
import numpy as np
import pytest
import torch
from tensordict import TensorDict

from unn_rl import keys
from unn_rl.envs.arena import attach_robot, make_arena_spec
from unn_rl.envs.robot_builder import EFFECTOR_SITE
from unn_rl.envs.robot_config import available_robots, load_robot_config
from unn_rl.modules.analytic_output import POSTURE_GAIN, AnalyticOutputModule, make_analytic_output_module
from unn_rl.modules.kinematics import KinematicChain

ARMS = [name for name in available_robots() if load_robot_config(name).kind == "arm"]
LEGS = [name for name in available_robots() if load_robot_config(name).kind == "leg"]
CONTROL_DT, PHYSICS_STEPS = 0.02, 4  # 50 Hz control over the arena's 0.005 s physics step
# Control steps: 0.16 s of settling (the servo lag I / kv is up to 0.03 s, on the generic arms'
# shoulders), then 0.24 s measured.
SETTLE_STEPS, MEASURE_STEPS = 8, 12
PEAK_JOINT_SPEED = 0.25  # rad/s of the fastest joint in the test motion
COMMAND_SCALE = np.array([keys.COMMAND_LINEAR_SCALE] * 3 + [keys.COMMAND_ANGULAR_SCALE] * 3)


class Arm:
    """One arm in an arena, its float64 chain and DLS module, and its actuators in chain DoF order.

    The arena has no floor: test poses are picked for their kinematics, and some would put links
    below z = 0, where floor contact, not the module, would decide the motion.
    """

    def __init__(self, name: str):
        self.config = load_robot_config(name)
        arena = make_arena_spec(floor=False)
        robot = attach_robot(arena, self.config, "r/")
        self.model = arena.compile()
        self.data = mujoco.MjData(self.model)
        self.chain = KinematicChain(self.model, robot.name(EFFECTOR_SITE), dtype=torch.float64)
        self.module = AnalyticOutputModule(self.chain, self.config)
        self.qpos_idx, self.dof_idx = self.chain.qpos_indices.numpy(), self.chain.dof_indices.numpy()
        actuator_of_dof = {self.model.jnt_dofadr[self.model.actuator_trnid[a, 0]]: a for a in range(self.model.nu)}
        self.actuators = np.array([actuator_of_dof[d] for d in self.dof_idx])
        self.max_velocity = np.array([j.max_velocity for j in self.config.joints])
        self.lower = np.array([j.range[0] for j in self.config.joints])
        self.upper = np.array([j.range[1] for j in self.config.joints])
        self.site = self.model.site(robot.name(EFFECTOR_SITE)).id

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        return self.chain.pose_and_jacobian(torch.tensor(q))[2].numpy()

    def good_pose(self) -> np.ndarray:
        """Of 64 seeded poses within 25-75 % of each joint's range, the one farthest from a singularity."""
        rng = np.random.default_rng(0)
        poses = self.lower + rng.uniform(0.25, 0.75, (64, len(self.lower))) * (self.upper - self.lower)
        sigma_min = torch.linalg.svdvals(self.chain.pose_and_jacobian(torch.tensor(poses))[2])[:, -1]
        return poses[int(sigma_min.argmax())]

    def action(self, command: np.ndarray) -> np.ndarray:
        q, qd = torch.tensor(self.data.qpos[self.qpos_idx]), torch.tensor(self.data.qvel[self.dof_idx])
        return self.module(torch.tensor(command), q, qd).numpy()

    def control_step(self, action: np.ndarray, each_physics_step=None) -> None:
        """Holds ``action`` for one control step, calling ``each_physics_step()`` after every physics step."""
        self.data.ctrl[self.actuators] = action * self.max_velocity
        for _ in range(PHYSICS_STEPS):
            mujoco.mj_step(self.model, self.data)
            if each_physics_step is not None:
                each_physics_step()

    def effector_twist(self) -> np.ndarray:
        """Realised world-frame effector twist, [linear, angular] like the command."""
        velocity = np.zeros(6)  # [angular, linear]
        mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_SITE, self.site, velocity, 0)
        return np.concatenate([velocity[3:], velocity[:3]])


@pytest.fixture(params=ARMS)
def arm(request) -> Arm:
    return Arm(request.param)


def test_arms_are_found():
    assert {"kuka", "berkeley_blue", "generic2", "generic3"} <= set(ARMS)


def test_tensordict_module_keys_and_shapes():
    arm = Arm("kuka")
    module = make_analytic_output_module(arm.chain, arm.config, "right_arm")
    assert module.in_keys == [keys.command("right_arm"), keys.joint_pos("right_arm"), keys.joint_vel("right_arm")]
    assert module.out_keys == [keys.action("right_arm")]
    rng = np.random.default_rng(0)
    q = arm.lower + rng.uniform(0, 1, (4, arm.chain.nq)) * (arm.upper - arm.lower)
    td = TensorDict(
        {
            keys.command("right_arm"): torch.tensor(rng.uniform(-1, 1, (4, 6)), dtype=torch.float32),
            keys.joint_pos("right_arm"): torch.tensor(q, dtype=torch.float32),
            keys.joint_vel("right_arm"): torch.zeros(4, arm.chain.nv),
        },
        batch_size=[4],
    )
    out = module(td)
    action = out[keys.action("right_arm")]
    assert action.shape == (4, arm.chain.nv) == (4, 5)
    assert action.dtype == torch.float32
    assert torch.isfinite(action).all() and action.abs().max() <= 1
    # Any leading batch dims.
    command = torch.tensor(rng.uniform(-1, 1, (2, 3, 6)))
    joints = torch.tensor(arm.lower + rng.uniform(0, 1, (2, 3, arm.chain.nq)) * (arm.upper - arm.lower))
    assert arm.module(command, joints, torch.zeros(2, 3, arm.chain.nv)).shape == (2, 3, arm.chain.nv)


def test_chain_and_config_must_match():
    kuka, blue = Arm("kuka"), Arm("berkeley_blue")
    with pytest.raises(ValueError, match="berkeley_blue"):
        AnalyticOutputModule(kuka.chain, blue.config)


def test_tracks_a_feasible_twist_in_closed_loop(arm):
    """Closed loop at 50 Hz in MuJoCo: the realised effector twist is the commanded one within 5 %.

    The twist is J(q0) @ qdot0 for a seeded qdot0, so it is feasible at the start; for the 4- and
    5-DoF arms it drifts out of the range of J as the arm moves, which the short horizon bounds.
    The error is measured in the module's own metric (angular rows weighted by its
    ``angular_weight`` in m/rad), the one it minimises, and on the linear part alone.
    """
    q0 = arm.good_pose()
    arm.data.qpos[arm.qpos_idx] = q0
    mujoco.mj_forward(arm.model, arm.data)
    qdot0 = np.random.default_rng(1).normal(size=arm.chain.nv)
    qdot0 *= PEAK_JOINT_SPEED / np.abs(qdot0).max()
    desired = arm.jacobian(q0) @ qdot0
    command = desired / COMMAND_SCALE
    assert np.abs(command).max() < 1

    records = []  # (realised twist, twist of the joint velocity commanded, at the current pose)

    def record():
        applied = arm.jacobian(arm.data.qpos[arm.qpos_idx]) @ arm.data.ctrl[arm.actuators]
        records.append((arm.effector_twist(), applied))

    for step in range(SETTLE_STEPS + MEASURE_STEPS):
        arm.control_step(arm.action(command), record if step >= SETTLE_STEPS else None)
    q = arm.data.qpos[arm.qpos_idx]
    margin = arm.module.limit_margin
    assert np.all((q > arm.lower + margin) & (q < arm.upper - margin)), "the test motion reached a joint limit"

    realised, applied = np.array([r[0] for r in records]), np.array([r[1] for r in records])

    def relative(err, ref):
        return float(np.mean(np.linalg.norm(err, axis=-1) / np.linalg.norm(ref, axis=-1)))

    metric = np.array([1.0] * 3 + [arm.module.angular_weight] * 3)
    error = relative((realised - desired) * metric, desired[None] * metric)
    linear = relative(realised[:, :3] - desired[:3], desired[None, :3])
    figures = (
        f"{arm.config.name}: relative twist error {error:.2%} in the module's metric "
        f"({relative(realised - desired, desired[None]):.2%} in SI units; linear {linear:.2%}, "
        f"angular {relative(realised[:, 3:] - desired[3:], desired[None, 3:]):.2%}; "
        f"servo tracking alone {relative((realised - applied) / COMMAND_SCALE, desired[None] / COMMAND_SCALE):.2%})"
    )
    print(figures)
    assert error < 0.05, figures
    # The position part, the one tasks need most, is held to the same target on its own.
    assert linear < 0.05, figures


def test_velocity_limit_scales_the_whole_vector(arm):
    q = torch.tensor(arm.good_pose())
    jac = arm.jacobian(q.numpy())
    qdot = np.linspace(1.0, -0.5, arm.chain.nv) * 0.2
    command = torch.tensor(jac @ qdot / COMMAND_SCALE)
    zeros = torch.zeros(arm.chain.nv, dtype=torch.float64)
    small = arm.module(command, q, zeros).numpy()
    huge = arm.module(1e3 * command, q, zeros).numpy()
    assert np.abs(small).max() < 1  # not saturated: the direction reference
    assert np.isfinite(huge).all() and np.abs(huge).max() == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(huge / np.abs(huge).max(), small / np.abs(small).max(), atol=1e-9)
    # The effector moves along the commanded twist, only slower.
    realised = jac @ (huge * arm.max_velocity)
    cosine = realised @ (jac @ qdot) / np.linalg.norm(realised) / np.linalg.norm(jac @ qdot)
    assert cosine > 0.99


def test_joint_at_a_limit_is_not_pushed_beyond_it(arm):
    i = 1  # the shoulder pitch (kuka, berkeley_blue) or first pitch (generic) joint
    margin = arm.module.limit_margin
    zeros = torch.zeros(arm.chain.nv, dtype=torch.float64)
    for limit, sign in ((arm.upper[i], 1.0), (arm.lower[i], -1.0)):
        q = arm.good_pose()
        q[i] = limit
        # A twist only joint i moving towards its limit would give.
        command = torch.tensor(arm.jacobian(q)[:, i] * sign * 0.5 / COMMAND_SCALE)
        action = arm.module(command, torch.tensor(q), zeros).numpy()
        assert sign * action[i] <= 0, f"joint {i} at {limit:.3f} pushed towards it: action {action}"
        assert np.abs(action).max() > 0.01, "the other joints should make up for the held one"
        # Inside the margin, moving away from the limit stays allowed.
        q[i] = limit - sign * margin / 2
        away = arm.module(-command, torch.tensor(q), zeros).numpy()
        assert sign * away[i] < -0.05, f"joint {i} inside the margin cannot leave the limit: {away}"

    # Closed loop, driving joint i into its upper limit at full speed for 0.5 s: it stops inside
    # the margin, short of MuJoCo's limit, which it would otherwise run into (0.02-0.03 rad past it).
    q = arm.good_pose()
    q[i] = arm.upper[i] - 0.3
    arm.data.qpos[arm.qpos_idx] = q
    mujoco.mj_forward(arm.model, arm.data)
    path = []
    for _ in range(25):
        qdot = np.zeros(arm.chain.nv)
        qdot[i] = arm.max_velocity[i]
        command = arm.jacobian(arm.data.qpos[arm.qpos_idx]) @ qdot / COMMAND_SCALE
        action = arm.action(command)
        arm.control_step(action, lambda: path.append(arm.data.qpos[arm.qpos_idx[i]]))
    highest, final_speed = max(path), arm.data.qvel[arm.dof_idx[i]]
    assert arm.upper[i] - margin <= highest < arm.upper[i], (highest, arm.upper[i])
    # Held still: what motion is left comes from the other joints' dynamic coupling.
    assert action[i] == 0 and abs(final_speed) < 0.02 * arm.max_velocity[i], (action, final_speed)


def test_output_is_finite_and_bounded_anywhere():
    rng = np.random.default_rng(3)
    for name in ARMS:
        arm = Arm(name)
        n = 256
        q = arm.lower + rng.uniform(0, 1, (n, arm.chain.nq)) * (arm.upper - arm.lower)
        q[:8] = arm.model.qpos0[arm.qpos_idx]  # straight up: a singular pose
        q[8:16] = np.where(rng.uniform(size=(8, arm.chain.nq)) < 0.5, arm.lower, arm.upper)  # at the limits
        command = rng.normal(size=(n, 6)) * rng.choice([1e-6, 1.0, 1e6], size=(n, 1))
        command[16] = 0.0
        action = arm.module(torch.tensor(command), torch.tensor(q), torch.zeros(n, arm.chain.nv)).numpy()
        assert np.isfinite(action).all() and np.abs(action).max() <= 1, name
        assert np.all(action[16] == 0), name


def test_legs_are_found():
    assert {"leg_type1", "leg_type2"} <= set(LEGS)


@pytest.mark.parametrize("name", LEGS)
def test_orientation_free_realises_the_linear_velocity_and_pulls_only_spare_joints(name):
    """angular_weight 0: the linear velocity exactly, any angular command ignored; the posture pull
    changes nothing the effector does, adding only the posture error's null-space share."""
    leg = Arm(name)
    q = torch.tensor(leg.good_pose())
    jac = leg.jacobian(q.numpy())[:3]
    velocity = jac @ (np.linspace(1.0, -0.5, leg.chain.nv) * 0.2)
    command = torch.tensor(np.concatenate([velocity / keys.COMMAND_LINEAR_SCALE, [0.3, -0.2, 0.1]]))
    posture = (leg.lower + leg.upper) / 2
    free = AnalyticOutputModule(leg.chain, leg.config, angular_weight=0.0).joint_velocity(command, q).numpy()
    pulled = AnalyticOutputModule(leg.chain, leg.config, angular_weight=0.0, posture=posture,
                                  posture_gain=POSTURE_GAIN).joint_velocity(command, q).numpy()
    for qdot in (free, pulled):
        np.testing.assert_allclose(jac @ qdot, velocity, atol=1e-9)
    # The pull's share: the posture error's gain times its projection on the null space of J
    # (empty for a 3-DoF leg).
    null_space = np.eye(leg.chain.nv) - np.linalg.pinv(jac) @ jac
    np.testing.assert_allclose(pulled - free, null_space @ (POSTURE_GAIN * (posture - q.numpy())), atol=1e-9)
    assert (np.abs(pulled - free).max() > 1e-3) == (leg.chain.nv > 3)


@pytest.mark.parametrize("name", LEGS)
def test_posture_pull_keeps_the_knee_from_straightening(name):
    """10 s of a foot swinging forward and back while it rises and sinks, integrated kinematically
    from the middle of every joint's range: without the pull the knee reaches its straight end."""
    leg = Arm(name)
    knee = [joint.name for joint in leg.config.joints].index("knee")
    posture = (leg.lower + leg.upper) / 2
    straight_steps = {}
    for gain in (0.0, POSTURE_GAIN):
        module = AnalyticOutputModule(leg.chain, leg.config, angular_weight=0.0, posture=posture, posture_gain=gain)
        q, steps = torch.tensor(posture)[None], 0
        for t in range(500):
            velocity = torch.tensor([[0.3 * np.sin(0.05 * t), 0.0, -0.25 * np.cos(0.03 * t)]])
            command = torch.cat([velocity / keys.COMMAND_LINEAR_SCALE, torch.zeros(1, 3)], -1)
            q = q + module.joint_velocity(command, q) * CONTROL_DT
            steps += int(q[0, knee] > leg.upper[knee] - module.limit_margin)
        straight_steps[gain] = steps
    assert straight_steps[0.0] > 0 and straight_steps[POSTURE_GAIN] == 0, straight_steps


def test_bad_posture_settings_are_refused():
    leg = Arm("leg_type2")
    with pytest.raises(ValueError, match="posture_gain 2.0 needs a posture for robot 'leg_type2'"):
        AnalyticOutputModule(leg.chain, leg.config, posture_gain=2.0)
    with pytest.raises(ValueError, match=r"needs one value per joint \(4\)"):
        AnalyticOutputModule(leg.chain, leg.config, posture=[0.0, 0.0, -1.0], posture_gain=2.0)
    with pytest.raises(ValueError, match="posture_gain >= 0"):
        AnalyticOutputModule(leg.chain, leg.config, posture=np.zeros(4), posture_gain=-1.0)
