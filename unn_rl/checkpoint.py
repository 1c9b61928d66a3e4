"""Training checkpoints: atomic, checksummed, with the previous one kept as a fallback.

:func:`save_checkpoint` moves the current checkpoint to ``<name>.prev`` and writes the new one
atomically (temporary file, fsync, rename), with a SHA-256 checksum over its contents.
:func:`load_latest_checkpoint` reads the newest one whose checksum holds and falls back to the
previous one when the newest is truncated or corrupt. Files load with ``weights_only=True``.
"""
from __future__ import annotations

import hashlib
import io
import logging
import os
import random
from collections.abc import Mapping
from typing import Any

import numpy as np
import torch
from torchrl.envs import EnvBase

from unn_rl.atomic import atomic_write

CHECKPOINT = "checkpoint.pt"
CHECKPOINT_FORMAT = "unn_rl.ppo_checkpoint"
CHECKPOINT_VERSION = 1
PREVIOUS_SUFFIX = ".prev"
log = logging.getLogger(__name__)


class CheckpointError(ValueError):
    """A checkpoint that cannot be used: unreadable, truncated, corrupt or of another format."""


def get_rng_states(env: EnvBase) -> dict[str, Any]:
    """torch, numpy, Python and the env's generator states, as values ``torch.load(weights_only=True)`` reads."""
    np_state = np.random.get_state()
    return {
        "torch": torch.get_rng_state(),
        "numpy": [np_state[0], torch.from_numpy(np_state[1].astype(np.int64)), int(np_state[2]),
                  int(np_state[3]), float(np_state[4])],
        "python": random.getstate(),
        "env": env.generator_states() if hasattr(env, "generator_states") else [],
    }


def set_rng_states(states: Mapping[str, Any], env: EnvBase) -> None:
    """Inverse of :func:`get_rng_states`; the env's generators only when their count matches."""
    torch.set_rng_state(states["torch"])
    name, key, pos, has_gauss, cached = states["numpy"]
    np.random.set_state((name, key.numpy().astype(np.uint32), pos, has_gauss, cached))
    random.setstate(states["python"])
    # Envs other than UNNEnv have no per-simulation generators; a resumed run may use another batch size.
    if hasattr(env, "set_generator_states") and len(states["env"]) == env.batch_size[0]:
        env.set_generator_states(states["env"])


def _digest(payload: bytes) -> str:
    return hashlib.sha256(payload).hexdigest()


def save_checkpoint(path: str, state: Mapping[str, Any]) -> None:
    """Writes a checkpoint atomically with its checksum; the one it replaces becomes ``path.prev``."""
    buffer = io.BytesIO()
    torch.save(dict(state), buffer)
    payload = buffer.getvalue()
    outer = {"payload": torch.frombuffer(bytearray(payload), dtype=torch.uint8), "sha256": _digest(payload)}
    atomic_write(path, lambda f: torch.save(outer, f), keep_previous=path + PREVIOUS_SUFFIX)


def load_checkpoint(path: str) -> dict[str, Any]:
    """Reads one checkpoint written by :func:`save_checkpoint`, checking its checksum.

    Raises:
        CheckpointError: the file is unreadable, truncated, corrupt or of another format.
    """
    try:
        outer = torch.load(path, map_location="cpu", weights_only=True)
        payload = outer["payload"].numpy().tobytes()
        if _digest(payload) != outer["sha256"]:
            raise CheckpointError(f"{path}: checksum mismatch, the file is corrupt")
        state = torch.load(io.BytesIO(payload), map_location="cpu", weights_only=True)
    except CheckpointError:
        raise
    except Exception as exc:  # torch.load raises many kinds on a truncated or damaged file
        raise CheckpointError(f"{path}: unreadable checkpoint ({type(exc).__name__}: {exc})") from None
    if not isinstance(state, dict) or state.get("format") != CHECKPOINT_FORMAT:
        raise CheckpointError(f"{path}: not a {CHECKPOINT_FORMAT} file")
    if state.get("version") != CHECKPOINT_VERSION:
        raise CheckpointError(f"{path}: checkpoint version {state.get('version')!r}, this library reads "
                              f"{CHECKPOINT_VERSION}")
    return state


def load_latest_checkpoint(path: str) -> dict[str, Any] | None:
    """The newest good checkpoint at ``path`` (or its ``.prev``), None when there is none.

    A corrupt newest checkpoint is reported and the previous one used; if both are bad the
    error names both files.
    """
    errors = []
    for candidate in (path, path + PREVIOUS_SUFFIX):
        if not os.path.exists(candidate):
            continue
        try:
            state = load_checkpoint(candidate)
        except CheckpointError as exc:
            log.warning("skipping a bad checkpoint: %s", exc)
            errors.append(str(exc))
            continue
        if errors:
            log.warning("resuming from the previous checkpoint %s", candidate)
        return state
    if errors:
        raise CheckpointError("no usable checkpoint: " + "; ".join(errors))
    return None
