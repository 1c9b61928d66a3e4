"""The batched TorchRL envs: specs, batch independence, Tennis bounce counting, divergence."""
import numpy as np
import pytest
import torch
from torchrl.envs.utils import check_env_specs

from unn_rl import keys
from unn_rl.envs.robot_config import available_robots, load_robot_config
from unn_rl.envs.tasks.base import TaskInterfaceError
from unn_rl.envs.tasks.reacher import Reacher
from unn_rl.envs.tasks.tennis import Tennis
from unn_rl.envs.unn_env import INFO, UNNEnv
from unn_rl.experiment import make_env, settings_from_overrides

KINDS = {name: load_robot_config(name).kind for name in available_robots()}
PAIRINGS = [(Reacher, n) for n, k in KINDS.items() if k in ("arm", "leg")] + \
           [(Tennis, n) for n, k in KINDS.items() if k in ("arm", "virtual")]


@pytest.mark.parametrize("task, robot", PAIRINGS, ids=[f"{t.name}-{r}" for t, r in PAIRINGS])
def test_specs_and_random_episode(task, robot):
    env = UNNEnv(task({"arm": load_robot_config(robot)}), batch_size=4)
    check_env_specs(env)
    rollout = env.rollout(60, break_when_any_done=False)
    assert all(torch.isfinite(v).all() for v in rollout.values(True, True) if v.dtype.is_floating_point)
    assert rollout["next", INFO, "diverged"].sum() == 0
    env.close()


def test_wrong_robot_for_task_is_refused():
    with pytest.raises(TaskInterfaceError, match="'leg_type1' is a leg, but limb 'arm' takes arm or virtual"):
        Tennis({"arm": load_robot_config("leg_type1")})
    with pytest.raises(TaskInterfaceError, match="needs limbs"):
        Tennis({"left": load_robot_config("kuka")})


RANDOMISED = dict(actuator_gains=(0.5, 1.5), actuator_lock_probability=0.2, body_mass_scales=(0.6, 1.4))


@pytest.mark.parametrize("task, options", [(Reacher, {}), (Tennis, {}), (Reacher, dict(stagger=True)),
                                           (Tennis, RANDOMISED)], ids=["reacher", "tennis", "stagger", "randomised"])
def test_one_env_of_a_batch_matches_a_batch_of_one(task, options):
    """Same seed and actions: simulation 0 of 16 follows exactly the trajectory of a batch of 1."""
    big = UNNEnv(task({"arm": load_robot_config("kuka")}), batch_size=16, seed=7, **options)
    small = UNNEnv(task({"arm": load_robot_config("kuka")}), batch_size=1, seed=7, nthread=0, **options)
    generator = torch.Generator().manual_seed(0)
    td_big, td_small = big.reset(), small.reset()
    episodes = 0
    for _ in range(150):
        action = torch.rand(16, 5, generator=generator) * 2 - 1
        td_big["arm", "action"], td_small["arm", "action"] = action, action[:1]
        out_big, td_big = big.step_and_maybe_reset(td_big)
        out_small, td_small = small.step_and_maybe_reset(td_small)
        for key in [("next", "arm", "joint_pos"), ("next", "task_obs"), ("next", "reward"), ("next", "done")]:
            assert torch.equal(out_big[key][:1], out_small[key]), key
        episodes += int(out_small["next", "done"].sum())
    assert episodes >= 1  # the check covered partial resets too
    big.close(), small.close()


def _episode_ends(env, steps):
    """The first observation, and for each simulation the steps at which its episodes ended (zero actions)."""
    td = env.reset()
    first_obs = td["task_obs"].clone()
    ends = [[] for _ in range(env.batch_size[0])]
    for step in range(1, steps + 1):
        td["arm", "action"] = torch.zeros(env.action_spec["arm", "action"].shape)
        out, td = env.step_and_maybe_reset(td)
        for i in np.flatnonzero(out["next", "done"].reshape(-1).numpy()):
            ends[i].append(step)
    return first_obs, ends


def test_stagger_spreads_the_first_episode_ends_and_keeps_later_ones_whole():
    """Reacher episodes end only at the time limit: unstaggered, every simulation ends in the same step."""
    robot = {"arm": load_robot_config("generic2")}
    plain = UNNEnv(Reacher(robot, time_limit=20, stagger_step=1), batch_size=16, seed=3)
    staggered = UNNEnv(Reacher(robot, time_limit=20, stagger_step=1), batch_size=16, seed=3, stagger=True)
    plain_obs, plain_ends = _episode_ends(plain, 45)
    assert plain_ends == [[20, 40]] * 16
    staggered_obs, ends = _episode_ends(staggered, 45)
    firsts = [e[0] for e in ends]
    assert all(1 <= first <= 20 for first in firsts) and len(set(firsts)) >= 8
    assert all(e[1:] == list(range(e[0] + 20, 46, 20)) for e in ends)
    # The stagger cuts episodes short without changing where they start.
    assert torch.equal(plain_obs, staggered_obs)
    plain.close(), staggered.close()


def test_a_stagger_step_makes_the_staggered_episodes_end_in_groups():
    robot = {"arm": load_robot_config("generic2")}
    env = UNNEnv(Reacher(robot, time_limit=20, stagger_step=5), batch_size=16, seed=3, stagger=True)
    _, ends = _episode_ends(env, 45)
    firsts = [e[0] for e in ends]
    assert set(firsts) <= {5, 10, 15, 20} and len(set(firsts)) >= 3
    assert all(e[1:] == list(range(e[0] + 20, 46, 20)) for e in ends)
    env.close()


@pytest.mark.parametrize("step", [0, 2.5, True])
def test_a_bad_stagger_step_is_named(step):
    with pytest.raises(ValueError, match="stagger_step must be a whole number"):
        Reacher({"arm": load_robot_config("generic2")}, stagger_step=step)


def _still_paddle_tennis(**serve):
    task = Tennis({"arm": load_robot_config("hcl")}, gravity=0.0, serve_elevation=(0, 0), serve_azimuth=(0, 0),
                  serve_speed=(2.0, 2.0), time_limit=200, **serve)
    return UNNEnv(task, batch_size=2)


def _run_still(env, steps):
    td = env.reset()
    bounces = hits = 0
    for _ in range(steps):
        td[keys.action("arm")] = torch.zeros(2, 6)
        out, td = env.step_and_maybe_reset(td)
        bounces += out["next", INFO, "bounces"][0].item()
        hits += out["next", INFO, "paddle_hits"][0].item()
        if out["next", "done"][0]:
            break
    return bounces, hits


def test_ball_sent_by_the_paddle_counts_as_bounces():
    env = _still_paddle_tennis(serve_box=((0.8, 0.8), (0.0, 0.0), (0.9, 0.9)), serve_to_wall=0.0)
    bounces, hits = _run_still(env, 150)
    assert hits >= 2 and bounces >= 1 and bounces <= hits
    env.close()


def test_serve_into_the_wall_alone_counts_nothing():
    env = _still_paddle_tennis(serve_box=((0.8, 0.8), (0.6, 0.6), (0.9, 0.9)), serve_to_wall=1.0)
    bounces, hits = _run_still(env, 150)
    assert hits == 0 and bounces == 0
    env.close()


def test_diverged_simulation_is_reset_and_counted_others_keep_going():
    env = UNNEnv(Tennis({"arm": load_robot_config("kuka")}), batch_size=4)
    td = env.reset()
    td["arm", "action"] = torch.zeros(4, 5)
    env.physics.qvel[2, 0] = np.nan
    out, td = env.step_and_maybe_reset(td)
    diverged = out["next", INFO, "diverged"].reshape(-1)
    assert diverged.tolist() == [0, 0, 1, 0]
    assert out["next", "truncated"].reshape(-1).tolist()[2] and not out["next", "terminated"].reshape(-1)[2]
    assert torch.isfinite(out["next", "arm", "joint_pos"]).all() and np.isfinite(env.physics.state).all()
    env.close()


def test_a_derived_quantity_is_computed_once_per_physics_state():
    env = UNNEnv(Tennis({"arm": load_robot_config("kuka")}), batch_size=2)
    physics, calls = env.physics, []

    def qpos_copy():
        calls.append(physics.version)
        return physics.qpos.copy()

    first = physics.per_state("qpos", qpos_copy)
    assert physics.per_state("qpos", qpos_copy) is first and len(calls) == 1
    physics.per_state("another key", qpos_copy)
    assert len(calls) == 2
    physics.step(np.ones((2, env.model.nu)))
    stepped = physics.per_state("qpos", qpos_copy)
    assert len(calls) == 3 and not np.array_equal(stepped, first) and np.array_equal(stepped, physics.qpos)
    physics.reset(np.array([0]))
    assert np.array_equal(physics.per_state("qpos", qpos_copy), physics.qpos) and len(calls) == 4
    env.close()


def test_the_limbs_indices_survive_their_chain_moving_to_shared_memory():
    # TorchRL's multi-process collector calls share_memory_() on the policy, whose input modules
    # hold the env's chains: the limbs' indices must not be views of the storage that frees.
    env = UNNEnv(Tennis({"arm": load_robot_config("kuka")}), batch_size=2)
    limb = env.limbs[0]
    qpos_indices, dof_indices = limb.chain.qpos_indices.tolist(), limb.chain.dof_indices.tolist()
    assert not np.shares_memory(limb.qpos_indices, limb.chain.qpos_indices.numpy())
    assert not np.shares_memory(limb.dof_indices, limb.chain.dof_indices.numpy())
    limb.chain.share_memory()
    torch.zeros(4096, dtype=torch.int64).fill_(-1)  # new allocations may reuse the freed storage
    assert limb.qpos_indices.tolist() == qpos_indices and limb.dof_indices.tolist() == dof_indices
    env.reset()
    env.close()


def _settings(*overrides):
    return settings_from_overrides(["env.batch_size=2", *overrides])


@pytest.mark.parametrize("override, staggered", [([], True), (["env.stagger_episodes=false"], False)])
def test_only_training_envs_are_staggered(override, staggered):
    settings = _settings(*override)
    training, test = make_env(settings, 2, 0, training=True), make_env(settings, 2, 0)
    assert (training.stagger, test.stagger) == (staggered, False)
    training.close(), test.close()


def test_only_training_envs_randomise_their_actuators_and_masses():
    settings = _settings("env.actuator_gains=[0.5,1.5]", "env.actuator_lock_probability=0.1",
                         "env.body_mass_scales=[0.6,1.4]")
    training, test = make_env(settings, 2, 0, training=True), make_env(settings, 2, 0)
    assert (training.actuator_gains, training.actuator_lock_probability) == ((0.5, 1.5), 0.1)
    assert training.body_mass_scales == (0.6, 1.4)
    assert training.randomizes_actuators and not test.randomizes_actuators
    assert training.randomizes_masses and not test.randomizes_masses
    training.close(), test.close()


@pytest.mark.parametrize("override, message", [
    ("env.actuator_gains=[1.5,0.5]", "env.actuator_gains: must be \\[low, high\\]"),
    ("env.actuator_gains=[1.0]", "env.actuator_gains: must be \\[low, high\\]"),
    ("env.actuator_lock_probability=1.5", "env.actuator_lock_probability: must be in \\[0, 1\\]"),
    ("env.body_mass_scales=[0.0,1.0]", "env.body_mass_scales: must be \\[low, high\\] with 0 < low"),
    ("env.body_mass_scales=[1.2,0.8]", "env.body_mass_scales: must be \\[low, high\\] with 0 < low"),
])
def test_bad_actuator_randomisation_config_is_named(override, message):
    with pytest.raises(ValueError, match=message):
        _settings(override)


def _record_episodes(env, steps, seed=0):
    """Steps ``env`` under seeded random actions: the controls sent and the gains of every step."""
    generator = torch.Generator().manual_seed(seed)
    td, ctrl, gains = env.reset(), [], []
    for _ in range(steps):
        td["arm", "action"] = torch.rand(env.action_spec["arm", "action"].shape, generator=generator) * 2 - 1
        gains.append(env.actuator_gain.copy())
        _, td = env.step_and_maybe_reset(td)
        ctrl.append(env._ctrl.copy())
    return np.stack(ctrl), np.stack(gains)


def test_actuator_randomisation_scales_or_holds_each_actuator_for_an_episode():
    robot = {"arm": load_robot_config("generic3")}
    plain = UNNEnv(Reacher(robot, time_limit=10), batch_size=8, seed=5)
    randomised = UNNEnv(Reacher(robot, time_limit=10), batch_size=8, seed=5, **RANDOMISED)
    assert not plain.randomizes_actuators and randomised.randomizes_actuators
    plain_ctrl, plain_gains = _record_episodes(plain, 30)
    ctrl, gains = _record_episodes(randomised, 30)
    assert (plain_gains == 1).all()
    held = gains == 0
    assert held.any() and not held.all()
    low, high = RANDOMISED["actuator_gains"]
    assert ((gains[~held] >= low) & (gains[~held] <= high)).all()
    # One draw per episode (every simulation starts one each 10 steps), a new one the next.
    episodes = gains.reshape(3, 10, *gains.shape[1:])
    assert (episodes == episodes[:, :1]).all()
    assert not np.array_equal(episodes[0, 0], episodes[1, 0])
    # Same start, same actions: the first controls differ from the plain env's by the gains alone.
    np.testing.assert_array_equal(ctrl[0], plain_ctrl[0] * gains[0])
    plain.close(), randomised.close()


def test_locked_actuators_get_no_control():
    env = UNNEnv(Reacher({"arm": load_robot_config("kuka")}), batch_size=4, actuator_lock_probability=1.0)
    ctrl, _ = _record_episodes(env, 5)
    assert (ctrl == 0).all()
    env.close()


def _episode_masses(env, steps):
    """Steps ``env`` under zero actions: every simulation's robot body masses at each step."""
    td, masses = env.reset(), []
    for _ in range(steps):
        masses.append(np.stack([model.body_mass[env.robot_bodies] for model in env.physics._models]))
        td["arm", "action"] = torch.zeros(env.action_spec["arm", "action"].shape)
        _, td = env.step_and_maybe_reset(td)
    return np.stack(masses)


def test_mass_randomisation_scales_each_robot_body_for_an_episode():
    robot = {"arm": load_robot_config("generic3")}
    plain = UNNEnv(Reacher(robot, time_limit=10), batch_size=4, seed=5)
    randomised = UNNEnv(Reacher(robot, time_limit=10), batch_size=4, seed=5, body_mass_scales=(0.6, 1.4))
    built = randomised.model.body_mass[randomised.robot_bodies].copy()
    assert len(built) and all(randomised.model.body(b).name.startswith("arm/") for b in randomised.robot_bodies)
    assert not plain.randomizes_masses and randomised.randomizes_masses
    assert (_episode_masses(plain, 20) == built).all()
    masses = _episode_masses(randomised, 30)
    scale = masses / built
    assert ((scale >= 0.6) & (scale <= 1.4)).all() and not np.allclose(scale, 1.0)
    np.testing.assert_array_equal(randomised.model.body_mass[randomised.robot_bodies], built)  # the shared model
    # One draw per episode (every simulation starts one each 10 steps), a new one the next.
    episodes = scale.reshape(3, 10, *scale.shape[1:])
    assert (episodes == episodes[:, :1]).all()
    assert not np.array_equal(episodes[0, 0], episodes[1, 0])
    bodies, models = randomised.robot_bodies, randomised.physics._models
    inertia_scale = np.stack([m.body_inertia[bodies] for m in models]) / randomised.model.body_inertia[bodies]
    mass_scale = np.stack([m.body_mass[bodies] for m in models]) / built
    np.testing.assert_allclose(inertia_scale, np.repeat(mass_scale[..., None], 3, axis=-1))
    plain.close(), randomised.close()


def test_heavier_robot_bodies_change_the_motion():
    """The drawn masses reach the physics: under the same controls the arm moves otherwise."""
    robot = {"arm": load_robot_config("generic3")}
    plain = UNNEnv(Reacher(robot), batch_size=2, seed=5)
    randomised = UNNEnv(Reacher(robot), batch_size=2, seed=5, body_mass_scales=(1.4, 1.4))
    action = torch.ones(plain.action_spec["arm", "action"].shape)
    td_plain, td_randomised = plain.reset(), randomised.reset()
    for _ in range(10):
        td_plain["arm", "action"], td_randomised["arm", "action"] = action, action
        td_plain, td_randomised = plain.step(td_plain)["next"], randomised.step(td_randomised)["next"]
    assert not torch.allclose(td_plain["arm", "joint_vel"], td_randomised["arm", "joint_vel"])
    plain.close(), randomised.close()


def test_actuator_randomisation_rejects_bad_ranges():
    task = Reacher({"arm": load_robot_config("kuka")})
    with pytest.raises(ValueError, match="actuator_gains must be"):
        UNNEnv(task, batch_size=2, actuator_gains=(1.5, 0.5))
    with pytest.raises(ValueError, match="actuator_lock_probability must be in"):
        UNNEnv(task, batch_size=2, actuator_lock_probability=2.0)
    with pytest.raises(ValueError, match="body_mass_scales must be"):
        UNNEnv(task, batch_size=2, body_mass_scales=(0.0, 1.0))
