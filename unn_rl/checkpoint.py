"""Training checkpoints: written atomically, read back with ``weights_only=True``, RNG states included."""
from __future__ import annotations

import random
from typing import Any, Mapping

import numpy as np
import torch
from torchrl.envs import EnvBase

from unn_rl.atomic import atomic_write

CHECKPOINT = "checkpoint.pt"
CHECKPOINT_FORMAT = "unn_rl.ppo_checkpoint"
CHECKPOINT_VERSION = 1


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


def save_checkpoint(path: str, state: Mapping[str, Any]) -> None:
    """Writes a checkpoint atomically (temporary file, fsync, ``os.replace``)."""
    atomic_write(path, lambda f: torch.save(dict(state), f))


def load_checkpoint(path: str) -> dict[str, Any]:
    """Reads a checkpoint written by :func:`train` (tensors and plain values only)."""
    state = torch.load(path, map_location="cpu", weights_only=True)
    if not isinstance(state, dict) or state.get("format") != CHECKPOINT_FORMAT:
        raise ValueError(f"{path}: not a {CHECKPOINT_FORMAT} file")
    if state.get("version") != CHECKPOINT_VERSION:
        raise ValueError(f"{path}: checkpoint version {state.get('version')!r}, this library reads "
                         f"{CHECKPOINT_VERSION}")
    return state
