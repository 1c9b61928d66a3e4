"""The module store: save and load any stage with its contract and provenance.

A stored module is one file with the suffix ``.unnmod``: a :func:`torch.save`'d dict of plain
Python values and tensors only, so it is read back with ``torch.load(..., weights_only=True)``
(no arbitrary unpickling). Its fields::

    format          "unn_rl.module"
    format_version  1
    contract        StageContract.to_dict()
    architecture    the network's ``architecture`` dict, or None for a module with no weights
    state_dict      {name: tensor} (CPU), empty for a module with no weights
    provenance      owner_kind ("robot" or "task"), owner, training_config, evaluation,
                    library_version, created, evaluation_updated (UTC ISO-8601 times or None)
    checksum        "sha256:<hex>" over every other field, tensors by dtype, shape and raw bytes

Files are written atomically (temporary file in the same folder, fsync, :func:`os.replace`), so a
reader sees the old file or the new one, never half of one. Any file that is missing, truncated,
corrupt, of an unknown format version, lacks a field or fails its checksum raises
:class:`StoreError` naming the file; nothing is ever loaded partially.

Command line::

    python -m unn_rl.store list [FOLDER]     # one line per module, default PRETRAINED_DIR
    python -m unn_rl.store inspect FILE      # contract, architecture, provenance, parameter count
"""
from __future__ import annotations

import argparse
import collections.abc
import dataclasses
import datetime
import hashlib
import io
import json
import math
import os
import sys
import zipfile
from typing import Any

import torch
from torch import nn

import unn_rl
import unn_rl.modules
from unn_rl.atomic import atomic_write
from unn_rl.contract import ContractError, StageContract
from unn_rl.modules.networks import build_network

__all__ = [
    "FORMAT", "FORMAT_VERSION", "PRETRAINED_DIR", "SUFFIX", "ContractError", "StoreError", "StoredModule",
    "list_modules", "load_module", "main", "read_module", "save_module", "update_evaluation",
]

SUFFIX = ".unnmod"
FORMAT = "unn_rl.module"
FORMAT_VERSION = 1
PRETRAINED_DIR = os.path.join(os.path.dirname(os.path.abspath(unn_rl.modules.__file__)), "pretrained")
"""Absolute path of ``modules/pretrained`` (``unn_rl/modules/pretrained`` when installed)."""

OWNER_KINDS = ("robot", "task")
_FIELDS = ("format", "format_version", "contract", "architecture", "state_dict", "provenance", "checksum")
_PROVENANCE_FIELDS = ("owner_kind", "owner", "training_config", "evaluation", "library_version", "created",
                      "evaluation_updated")
# The owner kind each stage must have; a vanilla (whole-policy) stage may name either.
_STAGE_OWNER_KIND = {"input": "robot", "output": "robot", "task": "task"}


class StoreError(ValueError):
    """A stored module file that cannot be read: missing, corrupt, tampered with or of another format."""


@dataclasses.dataclass
class StoredModule:
    """One stored module as read from its file.

    Attributes:
        contract: the stage's contract; None only when ``error`` is set.
        architecture: the network's ``architecture`` dict, None for a module with no weights.
        state_dict: parameter and buffer tensors by name (CPU), empty for a module with no weights.
        provenance: owner_kind, owner, training_config, evaluation, library_version, created,
            evaluation_updated.
        path: the file it was read from.
        checksum: the file's ``"sha256:<hex>"`` checksum.
        error: why the file could not be read (only in :func:`list_modules` results), else None.
    """

    contract: StageContract | None
    architecture: dict[str, Any] | None
    state_dict: dict[str, torch.Tensor]
    provenance: dict[str, Any]
    path: str
    checksum: str = ""
    error: str | None = None

    @property
    def parameter_count(self) -> int:
        """Number of scalar values in the state dict."""
        return sum(t.numel() for t in self.state_dict.values())


# --------------------------------------------------------------------------------------------------
# Serialisation helpers


def _plain(value: Any, where: str) -> Any:
    """``value`` as plain dicts (str keys), lists, str, int, float, bool and None; TypeError otherwise."""
    if value is None:
        return value
    for kind in (bool, int, float, str):  # exact types: torch.load(weights_only=True) refuses subclasses
        if isinstance(value, kind):
            return kind(value)
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if isinstance(value, torch.Tensor) or (hasattr(value, "tolist") and hasattr(value, "shape")):
        return _plain(value.tolist(), where)  # a tensor or numpy array or scalar
    if isinstance(value, collections.abc.Mapping):
        out = {}
        for k, v in value.items():
            if not isinstance(k, str):
                raise TypeError(f"{where}: key {k!r} is not a string")
            out[k] = _plain(v, f"{where}.{k}")
        return out
    if isinstance(value, collections.abc.Sequence) and not isinstance(value, (bytes, bytearray)):
        return [_plain(v, f"{where}[{i}]") for i, v in enumerate(value)]
    raise TypeError(f"{where}: {type(value).__name__} {value!r} is not a plain value "
                    "(dict, list, str, int, float, bool or None)")


def _now() -> str:
    return datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")


def _checksum(payload: dict[str, Any]) -> str:
    """SHA-256 over every field of ``payload`` but ``checksum``: metadata as canonical JSON, then tensors."""
    digest = hashlib.sha256()
    meta = {k: v for k, v in payload.items() if k not in ("state_dict", "checksum")}
    digest.update(json.dumps(meta, sort_keys=True, separators=(",", ":")).encode())
    for name in sorted(payload["state_dict"]):
        tensor = payload["state_dict"][name].detach().cpu().contiguous()
        data = tensor.reshape(-1).view(torch.uint8).numpy().tobytes()
        header = json.dumps([name, str(tensor.dtype), list(tensor.shape), len(data)])
        digest.update(header.encode())
        digest.update(data)
    return "sha256:" + digest.hexdigest()


def _write_atomic(path: str, payload: dict[str, Any]) -> None:
    atomic_write(path, lambda f: torch.save(payload, f))


# --------------------------------------------------------------------------------------------------
# Public API


def save_module(
    path: str | os.PathLike,
    network: nn.Module | None,
    contract: StageContract,
    *,
    owner_kind: str,
    training_config: collections.abc.Mapping | None = None,
    evaluation: collections.abc.Mapping | None = None,
) -> str:
    """Writes a stage to one ``.unnmod`` file, atomically, replacing any file already there.

    Args:
        path: the file to write; ``.unnmod`` is appended if missing, parent folders are created.
        network: a module with an ``architecture`` property that :func:`build_network` rebuilds
            (e.g. a GaussianMLP), or None for an analytic module with no weights.
        contract: the stage's contract; its ``owner`` is the owner's name.
        owner_kind: ``"robot"`` (input and output stages) or ``"task"`` (task stages); a vanilla
            stage may have either.
        training_config: plain values (dict, list, str, int, float, bool, None) describing the training.
        evaluation: plain evaluation figures, e.g. ``{"success_rate": 0.93}``.

    Returns:
        The path written.

    Raises:
        ValueError: ``owner_kind`` is not allowed for the contract's stage, or the network's
            ``architecture`` does not rebuild it.
        TypeError: ``network`` has no ``architecture``, or the config or evaluation is not plain.
    """
    path = os.fspath(path)
    if not path.endswith(SUFFIX):
        path += SUFFIX
    if not isinstance(contract, StageContract):
        raise TypeError(f"{path}: contract must be a StageContract, got {type(contract).__name__}")
    if owner_kind not in OWNER_KINDS:
        raise ValueError(f"{path}: owner_kind must be one of {OWNER_KINDS}, got {owner_kind!r}")
    wanted = _STAGE_OWNER_KIND.get(contract.stage)
    if wanted is not None and owner_kind != wanted:
        raise ValueError(f"{path}: a {contract.stage!r} stage is owned by a {wanted!r}, not a {owner_kind!r}")

    if network is None:
        architecture, state_dict = None, {}
    else:
        if not hasattr(network, "architecture"):
            raise TypeError(f"{path}: {type(network).__name__} has no `architecture` to rebuild it from")
        architecture = _plain(network.architecture, "architecture")
        state_dict = {}
        for name, tensor in network.state_dict().items():
            if not isinstance(tensor, torch.Tensor) or tensor.layout != torch.strided:
                raise TypeError(f"{path}: state_dict entry {name!r} is not a dense tensor")
            state_dict[name] = tensor.detach().cpu().clone()
        try:  # Fail now, not at load time, if the architecture does not rebuild this network.
            build_network(architecture).load_state_dict(state_dict, strict=True)
        except (ValueError, KeyError, TypeError, RuntimeError) as exc:
            raise ValueError(f"{path}: the network's architecture {architecture} does not rebuild it: {exc}") from exc

    payload = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "contract": _plain(contract.to_dict(), "contract"),
        "architecture": architecture,
        "state_dict": state_dict,
        "provenance": {
            "owner_kind": owner_kind,
            "owner": contract.owner,
            "training_config": _plain(dict(training_config or {}), "training_config"),
            "evaluation": _plain(dict(evaluation or {}), "evaluation"),
            "library_version": unn_rl.__version__,
            "created": _now(),
            "evaluation_updated": None,
        },
    }
    payload["checksum"] = _checksum(payload)
    _write_atomic(path, payload)
    return path


def _read_payload(path: str) -> dict[str, Any]:
    """The validated payload of a stored module file; StoreError for anything wrong with it."""
    if not os.path.exists(path):
        raise StoreError(f"{path}: no such module file")
    if not os.path.isfile(path):
        raise StoreError(f"{path}: is not a file")
    try:
        with open(path, "rb") as f:
            raw = io.BytesIO(f.read())
    except OSError as exc:
        raise StoreError(f"{path}: cannot read: {exc}") from exc
    # torch.save writes a zip archive; its CRCs catch damage the checksum below cannot see (the pickle).
    try:
        with zipfile.ZipFile(raw) as archive:
            damaged = archive.testzip()
    except Exception as exc:
        raise StoreError(f"{path}: not a readable module file (truncated or corrupt?): "
                         f"{type(exc).__name__}: {exc}") from exc
    if damaged is not None:
        raise StoreError(f"{path}: corrupt: archive member {damaged!r} fails its CRC check")
    raw.seek(0)
    try:
        payload = torch.load(raw, map_location="cpu", weights_only=True)
    except Exception as exc:  # flipped bytes, foreign pickle, ...
        raise StoreError(f"{path}: not a readable module file (truncated or corrupt?): "
                         f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}") from exc
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise StoreError(f"{path}: not a unn_rl module file (no {FORMAT!r} format marker)")
    version = payload.get("format_version")
    if version != FORMAT_VERSION:
        raise StoreError(f"{path}: unknown format version {version!r}; this library "
                         f"(unn_rl {unn_rl.__version__}) reads version {FORMAT_VERSION}")
    missing = [f for f in _FIELDS if f not in payload]
    if missing:
        raise StoreError(f"{path}: missing field(s) {', '.join(missing)}")
    provenance = payload["provenance"]
    if not isinstance(provenance, dict):
        raise StoreError(f"{path}: field provenance is a {type(provenance).__name__}, not a dict")
    missing = [f for f in _PROVENANCE_FIELDS if f not in provenance]
    if missing:
        raise StoreError(f"{path}: missing provenance field(s) {', '.join(missing)}")
    for field in ("training_config", "evaluation"):
        if not isinstance(provenance[field], dict):
            raise StoreError(f"{path}: provenance field {field} is a {type(provenance[field]).__name__}, not a dict")
    if not isinstance(payload["checksum"], str):
        raise StoreError(f"{path}: field checksum is not a string")
    state_dict = payload["state_dict"]
    if not isinstance(state_dict, dict) or not all(
        isinstance(k, str) and isinstance(v, torch.Tensor) for k, v in state_dict.items()
    ):
        raise StoreError(f"{path}: field state_dict is not a dict of named tensors")
    architecture = payload["architecture"]
    if architecture is not None and not isinstance(architecture, dict):
        raise StoreError(f"{path}: field architecture is a {type(architecture).__name__}, not a dict or None")
    if architecture is None and state_dict:
        raise StoreError(f"{path}: has weights but no architecture to build them into")
    if not isinstance(payload["contract"], dict):
        raise StoreError(f"{path}: field contract is a {type(payload['contract']).__name__}, not a dict")
    try:
        actual = _checksum(payload)
    except Exception as exc:
        raise StoreError(f"{path}: cannot compute the checksum: {exc}") from exc
    if actual != payload["checksum"]:
        raise StoreError(f"{path}: checksum mismatch (stored {payload['checksum']}, contents give {actual}); "
                         "the file is corrupt or was modified")
    return payload


def read_module(path: str | os.PathLike) -> StoredModule:
    """Reads and verifies a stored module file.

    Args:
        path: the ``.unnmod`` file.

    Returns:
        The stored module (its tensors on the CPU).

    Raises:
        StoreError: the file is missing, truncated or corrupt, of an unknown format version, lacks
            a field, holds an invalid contract or fails its checksum.
    """
    path = os.fspath(path)
    payload = _read_payload(path)
    try:
        contract = StageContract.from_dict(payload["contract"])
    except Exception as exc:
        raise StoreError(f"{path}: invalid contract {payload['contract']}: {exc}") from exc
    return StoredModule(contract=contract, architecture=payload["architecture"], state_dict=payload["state_dict"],
                        provenance=payload["provenance"], path=path, checksum=payload["checksum"])


def load_module(path: str | os.PathLike, expected: StageContract) -> nn.Module | None:
    """Reads a stored module, checks it fits where it is asked for, and rebuilds its network.

    Args:
        path: the ``.unnmod`` file.
        expected: the contract the pipeline needs at this place.

    Returns:
        The rebuilt network with its stored weights (on the CPU, in training mode), or None for a
        module stored without weights (its contract is still checked; the caller builds the
        analytic module itself).

    Raises:
        StoreError: as :func:`read_module`, or the weights do not fit the stored architecture.
        ContractError: the stored contract differs from ``expected``; the message names the key
            and both shapes (or the field and both values).
    """
    stored = read_module(path)
    stored.contract.check_fits(expected, what=stored.path)
    if stored.architecture is None:
        return None
    try:
        network = build_network(stored.architecture)
        network.load_state_dict(stored.state_dict, strict=True)
    except (ValueError, KeyError, TypeError, RuntimeError) as exc:
        raise StoreError(f"{stored.path}: cannot rebuild the network {stored.architecture}: {exc}") from exc
    return network


def update_evaluation(path: str | os.PathLike, evaluation: collections.abc.Mapping) -> StoredModule:
    """Replaces a stored module's evaluation figures, atomically, with a new checksum.

    Args:
        path: the ``.unnmod`` file; it must read cleanly.
        evaluation: the new figures (plain values); they replace the old ones entirely.

    Returns:
        The updated stored module.

    Raises:
        StoreError: as :func:`read_module`.
        TypeError: ``evaluation`` is not plain.
    """
    path = os.fspath(path)
    payload = _read_payload(path)
    payload["provenance"]["evaluation"] = _plain(dict(evaluation), "evaluation")
    payload["provenance"]["evaluation_updated"] = _now()
    payload["checksum"] = _checksum(payload)
    _write_atomic(path, payload)
    return read_module(path)


def list_modules(folder: str | os.PathLike = PRETRAINED_DIR) -> list[StoredModule]:
    """Every ``.unnmod`` file under a folder, recursively, sorted by path.

    A file that cannot be read does not stop the listing: it is returned as a StoredModule with
    ``error`` set to the :class:`StoreError` message and ``contract`` None.

    Args:
        folder: where to look; defaults to :data:`PRETRAINED_DIR`.

    Returns:
        The stored modules, corrupt ones included (check ``error``).

    Raises:
        StoreError: ``folder`` is not a folder.
    """
    folder = os.fspath(folder)
    if not os.path.isdir(folder):
        raise StoreError(f"{folder}: no such folder")
    paths = []
    for root, dirs, files in os.walk(folder):
        dirs.sort()
        paths += [os.path.join(root, name) for name in files if name.endswith(SUFFIX)]
    out = []
    for path in sorted(paths):
        try:
            out.append(read_module(path))
        except StoreError as exc:
            out.append(StoredModule(contract=None, architecture=None, state_dict={}, provenance={}, path=path,
                                    error=str(exc)))
    return out


# --------------------------------------------------------------------------------------------------
# Command line


def _keys_text(pairs) -> str:
    return ", ".join(f"{'/'.join(k) if isinstance(k, tuple) else k}{list(s)}" for k, s in pairs) or "-"


def _figure(value: Any) -> str:
    if isinstance(value, float) and math.isfinite(value):
        return f"{value:.4g}"
    text = json.dumps(value) if not isinstance(value, str) else value
    return text if len(text) <= 40 else text[:37] + "..."


def _evaluation_text(evaluation: dict[str, Any]) -> str:
    return ", ".join(f"{k}={_figure(v)}" for k, v in evaluation.items()) if evaluation else "none"


def _list(folder: str) -> int:
    modules = list_modules(folder)
    if not modules:
        print(f"no {SUFFIX} files under {folder}")
        return 0
    for m in modules:
        name = os.path.relpath(m.path, folder)
        if m.error is not None:
            print(f"{name}  ERROR: {m.error}")
            continue
        c, p = m.contract, m.provenance
        print(f"{name}  {c.stage}  {p['owner_kind']}:{p['owner']}  in: {_keys_text(c.in_keys)}  "
              f"out: {_keys_text(c.out_keys)}  eval: {_evaluation_text(p['evaluation'])}")
    bad = sum(m.error is not None for m in modules)
    if bad:
        print(f"{bad} of {len(modules)} module file(s) under {folder} could not be read", file=sys.stderr)
        return 1
    return 0


def _inspect(path: str, as_json: bool) -> int:
    m = read_module(path)
    if as_json:
        print(json.dumps({"path": m.path, "checksum": m.checksum, "contract": m.contract.to_dict(),
                          "architecture": m.architecture, "parameter_count": m.parameter_count,
                          "tensors": {k: list(v.shape) for k, v in m.state_dict.items()},
                          "provenance": m.provenance}, indent=2))
        return 0
    c, p = m.contract, m.provenance
    print(f"file:              {m.path}")
    print(f"checksum:          {m.checksum}")
    print("contract:")
    print(f"  stage:             {c.stage}")
    print(f"  owner:             {c.owner}")
    print(f"  in keys:           {_keys_text(c.in_keys)}")
    print(f"  out keys:          {_keys_text(c.out_keys)}")
    print(f"  effector encoding: {c.effector_encoding}")
    print(f"  command encoding:  {c.command_encoding}")
    print(f"  control rate:      {c.control_rate} Hz")
    print(f"architecture:      {json.dumps(m.architecture)}")
    print(f"parameters:        {m.parameter_count} in {len(m.state_dict)} tensor(s)")
    for name, tensor in m.state_dict.items():
        print(f"  {name}: {list(tensor.shape)} {str(tensor.dtype).replace('torch.', '')}")
    print("provenance:")
    print(f"  owner:             {p['owner_kind']} {p['owner']}")
    print(f"  library version:   {p['library_version']}")
    print(f"  created:           {p['created']}")
    print(f"  evaluated:         {p['evaluation_updated'] or '-'}")
    for title, figures in (("training config", p["training_config"]), ("evaluation", p["evaluation"])):
        print(f"  {title + ':':<19}{'' if figures else 'none'}".rstrip())
        for key in sorted(figures):
            print(f"    {key}: {json.dumps(figures[key])}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """``python -m unn_rl.store {list [FOLDER] | inspect FILE [--json]}``.

    Args:
        argv: the arguments, ``sys.argv[1:]`` when None.

    Returns:
        0 on success; 1 when ``list`` met unreadable files (it still lists the rest); 2 on a
        :class:`StoreError` (message on stderr).
    """
    parser = argparse.ArgumentParser(prog="python -m unn_rl.store", description="List and inspect stored modules.")
    commands = parser.add_subparsers(dest="command", required=True)
    p_list = commands.add_parser("list", help="one line per .unnmod file under a folder (recursive)")
    p_list.add_argument("folder", nargs="?", default=PRETRAINED_DIR, help=f"default: {PRETRAINED_DIR}")
    p_inspect = commands.add_parser("inspect", help="everything about one .unnmod file")
    p_inspect.add_argument("file")
    p_inspect.add_argument("--json", action="store_true", help="print it as JSON")
    args = parser.parse_args(argv)
    try:
        if args.command == "list":
            return _list(args.folder)
        return _inspect(args.file, args.json)
    except StoreError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
