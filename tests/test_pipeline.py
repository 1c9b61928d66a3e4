"""Stage contracts, pipeline key routing (one, two identical and two different arms) and transfer."""
import pytest
import torch
from tensordict import TensorDict
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.modules import ValueOperator
from torchrl.objectives import ClipPPOLoss
from torchrl.objectives.value import GAE

from unn_rl import keys
from unn_rl.config import PPOConfig
from unn_rl.contract import ContractError
from unn_rl.envs.robot_config import load_robot_config
from unn_rl.envs.tasks.reacher import Reacher
from unn_rl.envs.unn_env import UNNEnv
from unn_rl.modules.input_module import ForwardKinematics, input_contract, make_input_module
from unn_rl.modules.networks import GaussianMLP, make_mlp
from unn_rl.modules.output_module import (
    make_frozen_output_module,
    make_identity_output_module,
    make_output_network,
    output_contract,
)
from unn_rl.modules.task_module import command_space_of, make_task_network, observes_turn, task_contract, task_in_keys
from unn_rl.modules.transparent import make_transparent_task_module
from unn_rl.modules.vanilla import make_vanilla_network, vanilla_in_keys
from unn_rl.pipeline import make_limb_modules, make_unn_pipeline, make_vanilla_pipeline, ppo_keys
from unn_rl.ppo import collection_policy, make_loss
from unn_rl.routing import network_stage
from unn_rl.store import load_module, save_module

BATCH = 4
ARM_SETS = {"one_arm": {"arm": "kuka"}, "two_same": {"left": "kuka", "right": "kuka"},
            "two_different": {"left": "kuka", "right": "berkeley_blue"}}


def make_env(robots: dict[str, str]) -> UNNEnv:
    return UNNEnv(Reacher({limb: load_robot_config(name) for limb, name in robots.items()}), batch_size=BATCH)


@pytest.fixture(scope="module")
def kuka_env():
    env = make_env({"arm": "kuka"})
    yield env
    env.close()


def as_set(key_list) -> set:
    return set(key_list)


def only(td: TensorDict, in_keys) -> TensorDict:
    """A tensordict holding exactly the given keys, so a module reading anything else fails."""
    return td.select(*in_keys, strict=True)


def run_strict(module, td: TensorDict, in_keys, out_shapes: dict):
    assert [k for k in module.in_keys] == list(in_keys)
    out = module(only(td, in_keys))
    for key, shape in out_shapes.items():
        assert out.get(key).shape == (BATCH, *shape), key
    return out


def test_input_module_contract(kuka_env):
    limb = kuka_env.limbs[0]
    module = make_input_module("arm", limb.chain)
    contract = input_contract("arm", "kuka", limb.nq, limb.nv, kuka_env.control_rate)
    assert contract.in_keys == ((("arm", "joint_pos"), (5,)), (("arm", "joint_vel"), (5,)))
    assert contract.out_keys == ((("arm", "effector_state"), (9,)),)
    assert module.out_keys == [("arm", "effector_state")]
    run_strict(module, kuka_env.reset(), [k for k, _ in contract.in_keys], dict(contract.out_keys))


def test_task_module_contract_frozen_and_trained(kuka_env):
    td = make_input_module("arm", kuka_env.limbs[0].chain)(kuka_env.reset())
    contract = task_contract(["arm"], "reacher", 7, kuka_env.control_rate)
    assert contract.in_keys == ((("arm", "effector_state"), (9,)), ("task_obs", (7,)))
    assert contract.out_keys == ((("arm", "command"), (6,)),)
    network = make_task_network(1, 7)
    for trained in (False, True):
        stage = network_stage(network, keys.TASK_STAGE, task_in_keys(["arm"]), [keys.command("arm")], [6], trained)
        td_in = only(td, task_in_keys(["arm"]))
        for module in stage:
            td_in = module(td_in)
        assert td_in["arm", "command"].shape == (BATCH, 6)
        assert td_in["arm", "command"].abs().max() <= 1
        assert (keys.sample_log_prob(keys.TASK_STAGE) in td_in.keys(True)) == trained


def test_a_bounded_task_module_commands_within_its_bound_trained_frozen_and_stored(kuka_env, tmp_path):
    td = make_input_module("arm", kuka_env.limbs[0].chain)(kuka_env.reset())
    network = make_task_network(1, 7, command_bound=0.25)
    with torch.no_grad():  # a mean far outside the bound, so an unbounded stage would show it
        network.mlp[-1].bias.fill_(3.0)
    commands = {}
    for trained in (False, True):
        stage = network_stage(network, keys.TASK_STAGE, task_in_keys(["arm"]), [keys.command("arm")], [6], trained)
        for exploration in (ExplorationType.RANDOM, ExplorationType.DETERMINISTIC):
            td_in = only(td, task_in_keys(["arm"]))
            with set_exploration_type(exploration):
                for module in stage:
                    td_in = module(td_in)
            commands[trained, exploration] = td_in["arm", "command"]
            assert td_in["arm", "command"].abs().max() <= 0.25
    frozen = commands[False, ExplorationType.DETERMINISTIC]
    with torch.no_grad():
        loc = network.loc(*(td.get(key) for key in task_in_keys(["arm"])))
    assert loc.min() > 2  # tanh(loc) > 0.96: without the bound the command would be near 1
    torch.testing.assert_close(frozen, 0.25 * torch.tanh(loc))
    torch.testing.assert_close(commands[True, ExplorationType.DETERMINISTIC], frozen)
    contract = task_contract(["arm"], "reacher", 7, kuka_env.control_rate)
    loaded = load_module(save_module(tmp_path / "bounded", network, contract, owner_kind="task"), contract)
    assert loaded.output_bound == 0.25


def test_an_output_bound_outside_0_1_or_with_a_prior_is_refused():
    for bound in (0.0, -0.5, 1.5):
        with pytest.raises(ValueError, match="output_bound must be in"):
            make_task_network(1, 7, command_bound=bound)
    with pytest.raises(ValueError, match="takes no output_bound"):
        GaussianMLP((6,), 5, prior="dls", output_bound=0.5)


@pytest.mark.parametrize("trained", [None, "task"])
def test_a_linear_task_module_commands_no_rotation_trained_frozen_and_stored(trained, tmp_path):
    env = make_env(ARM_SETS["two_different"])
    limbs = [make_limb_modules(limb) for limb in env.limbs]
    network = make_task_network(2, env.task.task_obs_dim, command_space="linear")
    assert network.out_dim == 6
    with torch.no_grad():  # commands far from zero, so a dropped or misplaced piece would show
        network.mlp[-1].bias.copy_(torch.tensor([0.5, -0.4, 0.3, -0.2, 0.6, 0.1]))
    policy = make_unn_pipeline(limbs, network, trained=trained, keep_intermediate=True)
    td = env.reset()
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        out = policy(td.clone())
    with torch.no_grad():
        loc = network.loc(*(out.get(key) for key in task_in_keys(["left", "right"])))
    for i, limb in enumerate(["left", "right"]):
        command = out[limb, "command"]
        assert command.shape == (BATCH, 6)
        assert torch.equal(command[:, 3:], torch.zeros(BATCH, 3))
        torch.testing.assert_close(command[:, :3], torch.tanh(loc[:, 3 * i:3 * i + 3]))
    if trained:
        assert out[keys.sample(keys.TASK_STAGE)].shape == (BATCH, 6)
    contract = task_contract(["left", "right"], "reacher", env.task.task_obs_dim, env.control_rate)
    loaded = load_module(save_module(tmp_path / "linear", network, contract, owner_kind="task"), contract)
    assert command_space_of(loaded, 2) == "linear"
    reloaded = make_unn_pipeline(limbs, loaded, trained=None, keep_intermediate=True)(td.clone())
    torch.testing.assert_close(reloaded["right", "command"], out["right", "command"])
    env.close()


def test_a_turn_blind_task_module_ignores_the_orientation_encodings_and_keeps_that_stored(tmp_path):
    env = make_env(ARM_SETS["two_different"])
    blind, seeing = (make_task_network(2, env.task.task_obs_dim, observe_turn=flag) for flag in (False, True))
    td = env.reset()
    limbs = [make_limb_modules(limb) for limb in env.limbs]
    states = make_unn_pipeline(limbs, seeing, trained=None, keep_intermediate=True)(td.clone())
    inputs = [states.get(key) for key in task_in_keys(["left", "right"])]
    turned = [x.clone() for x in inputs]
    for x in turned[:2]:
        x[..., keys.EFFECTOR_TURN] += 0.7
    with torch.no_grad():
        assert torch.equal(blind.loc(*turned), blind.loc(*inputs))
        assert not torch.allclose(seeing.loc(*turned), seeing.loc(*inputs))
        moved = [x.clone() for x in inputs]
        moved[0][..., 0] += 0.7  # a position is still read
        assert not torch.allclose(blind.loc(*moved), blind.loc(*inputs))
    assert (observes_turn(blind, 2), observes_turn(seeing, 2)) == (False, True)
    contract = task_contract(["left", "right"], "reacher", env.task.task_obs_dim, env.control_rate)
    loaded = load_module(save_module(tmp_path / "blind", blind, contract, owner_kind="task"), contract)
    assert not observes_turn(loaded, 2)
    with torch.no_grad():
        torch.testing.assert_close(loaded.loc(*turned), blind.loc(*inputs))
    with pytest.raises(ValueError, match=r"leaves inputs \[0\] unread"):
        observes_turn(GaussianMLP((9, 9, env.task.task_obs_dim), 12, ignored_inputs=(0,)), 2)
    with pytest.raises(ValueError, match="ignored_inputs"):
        GaussianMLP((9,), 6, ignored_inputs=(9,))
    env.close()


def test_a_task_network_that_fits_no_command_space_is_refused(kuka_env):
    with pytest.raises(ValueError, match="unknown command space 'angular'"):
        make_task_network(1, 7, command_space="angular")
    limbs = [make_limb_modules(limb) for limb in kuka_env.limbs]
    odd = GaussianMLP((9, 7), 5)
    with pytest.raises(ValueError, match=r"5 outputs fits no command space for 1 effectors: it needs 6 \(twist\) or 3"):
        make_unn_pipeline(limbs, odd, trained="task")


def test_learned_and_identity_output_module_contracts(kuka_env):
    limb = kuka_env.limbs[0]
    contract = output_contract("arm", "kuka", limb.nq, limb.nv, limb.action_dim, kuka_env.control_rate)
    assert contract.in_keys == ((("arm", "command"), (6,)), (("arm", "joint_pos"), (5,)), (("arm", "joint_vel"), (5,)))
    assert contract.out_keys == ((("arm", "action"), (5,)),)
    td = kuka_env.reset()
    td["arm", "command"] = torch.zeros(BATCH, 6)
    module = make_frozen_output_module("arm", make_output_network(limb.nq, limb.nv, limb.action_dim))
    run_strict(module, td, [k for k, _ in contract.in_keys], dict(contract.out_keys))
    identity = make_identity_output_module("hcl")
    td_hcl = TensorDict({("hcl", "command"): torch.rand(BATCH, 6)}, [BATCH])
    out = run_strict(identity, td_hcl, [("hcl", "command")], {("hcl", "action"): (6,)})
    assert torch.equal(out["hcl", "action"], td_hcl["hcl", "command"])


def test_transparent_and_vanilla_contracts(kuka_env):
    td = make_input_module("arm", kuka_env.limbs[0].chain)(kuka_env.reset())
    transparent = make_transparent_task_module("arm")
    run_strict(transparent, td, [("arm", "effector_state"), "task_obs"], {("arm", "command"): (6,)})
    network = make_vanilla_network([(5, 5)], 7, 5)
    assert [m.out_features for m in network.mlp if isinstance(m, torch.nn.Linear)] == [128, 128, 128, 5]
    policy = make_vanilla_pipeline(kuka_env.limbs, network, trained=True)
    assert as_set(policy.in_keys) == as_set(vanilla_in_keys(["arm"]))
    out = policy(only(kuka_env.reset(), vanilla_in_keys(["arm"])))
    assert out["arm", "action"].shape == (BATCH, 5)


def test_paper_layer_sizes():
    sizes = lambda net: [m.out_features for m in net.mlp if isinstance(m, torch.nn.Linear)]  # noqa: E731
    assert sizes(make_task_network(2, 7)) == [128, 64, 12]
    assert sizes(make_output_network(5, 5, 5)) == [128, 64, 5]
    assert isinstance(make_mlp(3, 2, (4,))[1], torch.nn.Tanh)


@pytest.mark.parametrize("arm_set", ARM_SETS, ids=list(ARM_SETS))
@pytest.mark.parametrize("trained", [None, "task", "output"])
def test_pipeline_keys_match_env(arm_set, trained):
    env = make_env(ARM_SETS[arm_set])
    limbs = [make_limb_modules(limb) for limb in env.limbs]
    policy = make_unn_pipeline(limbs, make_task_network(len(limbs), env.task.task_obs_dim), trained=trained)
    assert as_set(policy.in_keys) == as_set(env.policy_observation_keys)
    expected_out = list(env.action_keys) + (list(ppo_keys(trained)) if trained else [])
    assert as_set(policy.out_keys) == as_set(expected_out) and len(policy.out_keys) == len(expected_out)
    rollout = env.rollout(3, policy)
    leaked = [k for k in rollout.keys(True, True) if isinstance(k, tuple) and k[-1] in (keys.EFFECTOR_STATE, keys.COMMAND)]
    assert not leaked
    kept = make_unn_pipeline(limbs, make_task_network(len(limbs), env.task.task_obs_dim), trained=trained,
                             keep_intermediate=True)
    assert all(keys.effector_state(n) in kept(env.reset()).keys(True) for n in ARM_SETS[arm_set])
    env.close()


def test_exactly_one_stochastic_stage(kuka_env):
    limbs = [make_limb_modules(limb) for limb in kuka_env.limbs]
    task = make_task_network(1, 7)
    td = kuka_env.reset()
    frozen = make_unn_pipeline(limbs, task, trained=None)
    assert torch.equal(frozen(td.clone())["arm", "action"], frozen(td.clone())["arm", "action"])
    policy = make_unn_pipeline(limbs, task, trained="task")
    assert all(p.requires_grad for p in task.parameters())
    assert not any(p.requires_grad for p in limbs[0].output.parameters())
    with set_exploration_type(ExplorationType.RANDOM):  # as collectors do
        draws = [policy(td.clone())[keys.sample(keys.TASK_STAGE)] for _ in range(2)]
    assert not torch.equal(*draws)


def test_ppo_loss_trains_only_the_sampled_stage(kuka_env):
    limbs = [make_limb_modules(limb) for limb in kuka_env.limbs]
    task = make_task_network(1, 7)
    policy = make_unn_pipeline(limbs, task, trained="task")
    critic = ValueOperator(make_mlp(7, 1, (16,)), in_keys=["task_obs"])
    loss = ClipPPOLoss(policy, critic)
    action, log_prob = ppo_keys(keys.TASK_STAGE)
    loss.set_keys(action=action, sample_log_prob=log_prob)
    with torch.no_grad(), set_exploration_type(ExplorationType.RANDOM):  # as a collector runs it
        data = kuka_env.rollout(5, policy, break_when_any_done=False)
        GAE(gamma=0.99, lmbda=0.95, value_network=critic, vectorized=True)(data)
    losses = loss(data.reshape(-1))
    (losses["loss_objective"] + losses["loss_critic"]).backward()
    assert all(p.grad is not None and torch.isfinite(p.grad).all() for p in task.parameters())
    assert task.mlp[0].weight.grad.abs().sum() > 0
    assert all(p.grad is None for p in limbs[0].output.parameters())


def test_ppo_loss_runs_only_the_trained_span_with_the_full_pipelines_figures(kuka_env):
    # make_loss skips the frozen modules before the trained stage (the input module, whose output
    # the collection policy keeps) and after its sample (here an output module with its DLS
    # prior): every loss figure and gradient is the full pipeline's, the entropy's draw included.
    limbs = [make_limb_modules(limb, prior="dls") for limb in kuka_env.limbs]
    task = make_task_network(1, 7)
    policy = make_unn_pipeline(limbs, task, trained="task")
    critic = ValueOperator(make_mlp(7, 1, (16,)), in_keys=["task_obs"])
    cfg = PPOConfig()
    loss, advantage = make_loss(policy, critic, keys.TASK_STAGE, cfg)
    assert keys.effector_state("arm") in loss.actor_network.in_keys
    assert not any(isinstance(getattr(m, "module", None), ForwardKinematics) for m in loss.actor_network.module)
    full = ClipPPOLoss(policy, critic, clip_epsilon=cfg.clip_epsilon, entropy_coeff=cfg.entropy_coef,
                       critic_coeff=cfg.critic_coef, loss_critic_type="l2", normalize_advantage=cfg.normalize_advantage)
    full.set_keys(**dict(zip(("action", "sample_log_prob"), ppo_keys(keys.TASK_STAGE))))
    with torch.no_grad(), set_exploration_type(ExplorationType.RANDOM):
        data = advantage(kuka_env.rollout(5, collection_policy(policy), break_when_any_done=False)).reshape(-1)
    assert keys.effector_state("arm") in data.keys(True)
    figures = []
    for module in (full, loss):
        task.zero_grad(set_to_none=True)
        torch.manual_seed(0)
        out = module(data)
        (out["loss_objective"] + out["loss_entropy"]).backward()
        figures.append((out, [p.grad.clone() for p in task.parameters()]))
    (expected, expected_grads), (got, grads) = figures
    for name in ("loss_objective", "loss_critic", "loss_entropy", "kl_approx", "clip_fraction"):
        torch.testing.assert_close(got[name], expected[name], rtol=0, atol=0)
    for grad, expected_grad in zip(grads, expected_grads):
        torch.testing.assert_close(grad, expected_grad, rtol=0, atol=0)


def test_collection_policy_keeps_only_what_the_loss_reads(kuka_env):
    limbs = [make_limb_modules(limb) for limb in kuka_env.limbs]
    policy = make_unn_pipeline(limbs, make_task_network(1, 7), trained="task")
    kept = collection_policy(policy).out_keys
    assert set(kept) - set(policy.out_keys) == {keys.effector_state("arm")}
    assert list(kept[: len(policy.out_keys)]) == list(policy.out_keys)


def test_swapping_robot_modules_keeps_task_module_bit_identical(tmp_path):
    kuka, blue = make_env({"arm": "kuka"}), make_env({"arm": "berkeley_blue"})
    task = make_task_network(1, 7)
    before = {k: v.clone() for k, v in task.state_dict().items()}
    make_unn_pipeline([make_limb_modules(limb) for limb in kuka.limbs], task, trained=None)
    on_blue = make_unn_pipeline([make_limb_modules(limb) for limb in blue.limbs], task, trained="output")
    rollout = blue.rollout(4, on_blue)
    assert rollout["arm", "action"].shape == (BATCH, 4, 5)
    assert all(torch.equal(before[k], v) for k, v in task.state_dict().items())
    kuka.close(), blue.close()


def test_loading_a_module_with_another_robots_contract_names_key_and_shapes(tmp_path):
    kuka, generic = make_env({"arm": "kuka"}), make_env({"arm": "generic3"})
    limb = generic.limbs[0]
    network = make_output_network(limb.nq, limb.nv, limb.action_dim)
    contract = output_contract("arm", "generic3", limb.nq, limb.nv, limb.action_dim, generic.control_rate)
    path = save_module(tmp_path / "generic3_output", network, contract, owner_kind="robot")
    k = kuka.limbs[0]
    wanted = output_contract("arm", "generic3", k.nq, k.nv, k.action_dim, kuka.control_rate)
    with pytest.raises(ContractError, match=r"key 'arm/joint_pos' has shape \[6\] in the module but \[5\]"):
        load_module(path, wanted)
    with pytest.raises(ContractError, match="belongs to 'generic3'"):
        load_module(path, output_contract("arm", "kuka", k.nq, k.nv, k.action_dim, kuka.control_rate))
    assert load_module(path, contract) is not None
    kuka.close(), generic.close()
