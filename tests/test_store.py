"""The module store: round trips, contract checks, and every kind of damaged file raising StoreError."""
import dataclasses
import os

import numpy as np
import pytest
import torch

from unn_rl import keys
from unn_rl.contract import ContractError, StageContract
from unn_rl.modules.networks import GaussianMLP
from unn_rl.store import (
    PRETRAINED_DIR,
    StoreError,
    list_modules,
    load_module,
    main,
    read_module,
    save_module,
    update_evaluation,
)


def _contract(command_shape=(6,)) -> StageContract:
    return StageContract(
        stage="task", owner="reach",
        in_keys=((keys.effector_state("arm"), (9,)), (keys.TASK_OBS, (12,))),
        out_keys=((keys.command("arm"), command_shape),),
    )


@pytest.fixture
def network():
    torch.manual_seed(0)
    net = GaussianMLP((9, 12), 6, hidden=(64, 64))
    with torch.no_grad():  # Non-default values everywhere, so a load that ignores weights shows.
        for p in net.parameters():
            p.add_(torch.randn_like(p) * 0.1)
    return net


@pytest.fixture
def saved(tmp_path, network):
    return save_module(tmp_path / "reach_task", network, _contract(), owner_kind="task",
                       training_config={"lr": 3e-4, "hidden": (64, 64), "seed": 0},
                       evaluation={"success_rate": 0.875, "return": 12.5})


def test_round_trip_is_bit_identical(tmp_path, network, saved):
    assert saved == str(tmp_path / "reach_task.unnmod")
    assert os.listdir(tmp_path) == ["reach_task.unnmod"]  # no temporary file left behind
    stored = read_module(saved)
    assert stored.contract == _contract()
    assert stored.architecture == network.architecture
    assert stored.provenance["owner_kind"] == "task" and stored.provenance["owner"] == "reach"
    assert stored.provenance["training_config"] == {"lr": 3e-4, "hidden": [64, 64], "seed": 0}
    assert stored.provenance["evaluation"] == {"success_rate": 0.875, "return": 12.5}
    assert stored.checksum.startswith("sha256:") and stored.provenance["created"]

    loaded = load_module(saved, _contract())
    assert type(loaded) is GaussianMLP
    original, again = network.state_dict(), loaded.state_dict()
    assert original.keys() == again.keys()
    for name in original:
        assert torch.equal(original[name], again[name]), name
    x, obs = torch.randn(5, 9), torch.randn(5, 12)
    for a, b in zip(network(x, obs), loaded(x, obs)):
        assert torch.equal(a, b)


def test_contract_mismatch_names_key_and_both_shapes(saved):
    with pytest.raises(ContractError) as info:
        load_module(saved, _contract(command_shape=(7,)))
    message = str(info.value)
    assert "arm/command" in message and "[6]" in message and "[7]" in message and saved in message


def test_truncated_file(saved):
    size = os.path.getsize(saved)
    with open(saved, "r+b") as f:
        f.truncate(size // 2)
    with pytest.raises(StoreError, match="reach_task.unnmod"):
        read_module(saved)


def test_flipped_byte(saved):
    with open(saved, "r+b") as f:
        f.seek(os.path.getsize(saved) // 2)
        byte = f.read(1)
        f.seek(-1, os.SEEK_CUR)
        f.write(bytes([byte[0] ^ 0xFF]))
    with pytest.raises(StoreError, match="reach_task.unnmod"):
        read_module(saved)
    with pytest.raises(StoreError):
        load_module(saved, _contract())


def test_tampered_tensor_fails_checksum(saved):
    payload = torch.load(saved, weights_only=True)
    payload["state_dict"]["log_std"][0] += 1.0
    torch.save(payload, saved)
    with pytest.raises(StoreError, match="checksum"):
        read_module(saved)


def test_tampered_metadata_fails_checksum(saved):
    payload = torch.load(saved, weights_only=True)
    payload["provenance"]["evaluation"]["success_rate"] = 1.0
    torch.save(payload, saved)
    with pytest.raises(StoreError, match="checksum"):
        read_module(saved)


@pytest.mark.parametrize("edit, message", [
    (lambda p: p.update(format_version=99), "format version 99"),
    (lambda p: p.pop("provenance"), "missing field.*provenance"),
    (lambda p: p["provenance"].pop("library_version"), "missing provenance field.*library_version"),
])
def test_unknown_version_and_missing_fields(saved, edit, message):
    payload = torch.load(saved, weights_only=True)
    edit(payload)
    torch.save(payload, saved)
    with pytest.raises(StoreError, match=message):
        read_module(saved)


def test_missing_file(tmp_path):
    path = str(tmp_path / "nothing.unnmod")
    with pytest.raises(StoreError, match="nothing.unnmod"):
        read_module(path)
    assert isinstance(StoreError("x"), ValueError)


def test_update_evaluation(saved, network):
    before = read_module(saved)
    # numpy and torch scalars (as evaluation code tends to produce) are stored as plain numbers.
    after = update_evaluation(saved, {"success_rate": np.float64(0.5), "episodes": np.int64(100),
                                      "returns": torch.tensor([1.0, 2.0])})
    assert after.provenance["evaluation"] == {"success_rate": 0.5, "episodes": 100, "returns": [1.0, 2.0]}
    assert type(after.provenance["evaluation"]["success_rate"]) is float
    assert after.provenance["evaluation_updated"] and after.checksum != before.checksum
    again = read_module(saved)
    assert again.provenance == after.provenance and again.provenance["created"] == before.provenance["created"]
    for name, tensor in network.state_dict().items():
        assert torch.equal(again.state_dict[name], tensor)


def test_analytic_module_without_weights(tmp_path):
    contract = StageContract("input", "kuka", ((keys.joint_pos("arm"), (5,)), (keys.joint_vel("arm"), (5,))),
                             ((keys.effector_state("arm"), (9,)),))
    path = save_module(tmp_path / "kuka_input.unnmod", None, contract, owner_kind="robot")
    assert read_module(path).architecture is None
    assert load_module(path, contract) is None
    with pytest.raises(ContractError, match="joint_pos"):
        load_module(path, dataclasses.replace(contract, in_keys=((keys.joint_pos("arm"), (6,)),
                                                                   (keys.joint_vel("arm"), (5,)))))


def test_bad_save_arguments_leave_old_file(saved, network):
    with open(saved, "rb") as f:
        original = f.read()
    with pytest.raises(ValueError, match="owned by"):
        save_module(saved, network, _contract(), owner_kind="robot")
    with pytest.raises(TypeError, match="training_config.optimiser"):
        save_module(saved, network, _contract(), owner_kind="task", training_config={"optimiser": object()})
    with open(saved, "rb") as f:
        assert f.read() == original
    assert sorted(os.listdir(os.path.dirname(saved))) == ["reach_task.unnmod"]


def test_cli_list_and_inspect(saved, capsys):
    folder = os.path.dirname(saved)
    assert main(["list", folder]) == 0
    out = capsys.readouterr().out
    assert "reach_task.unnmod" in out and "task:reach" in out and "arm/command[6]" in out
    assert "success_rate=0.875" in out

    assert main(["inspect", saved]) == 0
    out = capsys.readouterr().out
    n_params = sum(p.numel() for p in GaussianMLP((9, 12), 6, hidden=(64, 64)).parameters())
    for text in ("stage:             task", "arm/effector_state[9]", f"parameters:        {n_params}",
                 "library version", "success_rate", 'lr: 0.0003'):
        assert text in out, text

    assert main(["inspect", os.path.join(folder, "missing.unnmod")]) == 2
    assert "missing.unnmod" in capsys.readouterr().err


def test_list_survives_corrupt_file(saved, tmp_path, capsys):
    os.makedirs(tmp_path / "sub")
    corrupt = tmp_path / "sub" / "broken.unnmod"
    corrupt.write_bytes(b"not a torch file")
    modules = list_modules(tmp_path)
    assert [os.path.relpath(m.path, tmp_path) for m in modules] == ["reach_task.unnmod", "sub/broken.unnmod"]
    assert modules[0].error is None and modules[1].error and "broken.unnmod" in modules[1].error
    assert main(["list", str(tmp_path)]) == 1
    out = capsys.readouterr().out
    assert "reach_task.unnmod  task" in out and "sub/broken.unnmod  ERROR" in out


def test_pretrained_dir_lists():
    assert os.path.isdir(PRETRAINED_DIR) and os.path.isabs(PRETRAINED_DIR)
    assert all(m.error is None for m in list_modules(PRETRAINED_DIR))
