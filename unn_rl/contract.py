"""Stage contracts: what a stage reads and writes, so a stored module only loads where it fits.

A contract lists the stage's input and output keys with their per-sample shapes, the encodings of
the effector state and command it was trained with, and the control rate. Loading a module into a
pipeline whose expected contract differs raises :class:`ContractError` naming the key and both
shapes (or the field and both values).
"""
from __future__ import annotations

import dataclasses
from typing import Any

from tensordict.utils import NestedKey

from unn_rl import keys


class ContractError(ValueError):
    """A module whose contract does not fit the place it is loaded into."""


def _key_str(key: NestedKey) -> str:
    return "/".join(key) if isinstance(key, tuple) else str(key)


def _key_from_str(text: str) -> NestedKey:
    parts = tuple(text.split("/"))
    return parts if len(parts) > 1 else parts[0]


@dataclasses.dataclass(frozen=True)
class StageContract:
    """The interface of one stage.

    Attributes:
        stage: ``"input"``, ``"task"``, ``"output"`` or ``"vanilla"``.
        owner: the robot (input/output stages) or task (task stage) it belongs to.
        in_keys: input keys and their per-sample shapes, in order.
        out_keys: output keys and their per-sample shapes, in order.
        effector_encoding: encoding of the effector state the stage reads or writes.
        command_encoding: encoding of the effector command the stage reads or writes.
        control_rate: policy steps per second of simulated time.
    """

    stage: str
    owner: str
    in_keys: tuple[tuple[NestedKey, tuple[int, ...]], ...]
    out_keys: tuple[tuple[NestedKey, tuple[int, ...]], ...]
    effector_encoding: str = keys.EFFECTOR_ENCODING
    command_encoding: str = keys.COMMAND_ENCODING
    control_rate: float = 50.0

    def to_dict(self) -> dict[str, Any]:
        """A JSON-friendly form."""
        out = dataclasses.asdict(self)
        out["in_keys"] = [[_key_str(k), list(s)] for k, s in self.in_keys]
        out["out_keys"] = [[_key_str(k), list(s)] for k, s in self.out_keys]
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> StageContract:
        """Inverse of :meth:`to_dict`."""
        data = dict(data)
        data["in_keys"] = tuple((_key_from_str(k), tuple(s)) for k, s in data["in_keys"])
        data["out_keys"] = tuple((_key_from_str(k), tuple(s)) for k, s in data["out_keys"])
        return cls(**data)

    def check_fits(self, expected: StageContract, what: str = "module") -> None:
        """Raises :class:`ContractError` unless this contract can stand where ``expected`` is asked for.

        Args:
            expected: the contract the pipeline needs at this place.
            what: how to name this module in the error (e.g. a file path).
        """
        if self.stage != expected.stage:
            raise ContractError(f"{what}: is a {self.stage!r} stage, the pipeline needs a {expected.stage!r} stage here")
        if self.owner != expected.owner:
            raise ContractError(f"{what}: belongs to {self.owner!r}, the pipeline needs one of {expected.owner!r} here")
        for side in ("in_keys", "out_keys"):
            mine, theirs = dict(getattr(self, side)), dict(getattr(expected, side))
            for key in list(theirs) + [k for k in mine if k not in theirs]:
                if key not in mine:
                    raise ContractError(f"{what}: {side[:-5]} key {_key_str(key)!r} expected with shape "
                                        f"{list(theirs[key])}, but the module has no such key")
                if key not in theirs:
                    raise ContractError(f"{what}: {side[:-5]} key {_key_str(key)!r} (shape {list(mine[key])}) "
                                        f"is not one the pipeline provides here")
                if tuple(mine[key]) != tuple(theirs[key]):
                    raise ContractError(f"{what}: {side[:-5]} key {_key_str(key)!r} has shape {list(mine[key])} "
                                        f"in the module but {list(theirs[key])} in the pipeline")
            # Networks concatenate their inputs in key order: the same keys in another order would
            # feed each input to the wrong weights.
            if list(mine) != list(theirs):
                raise ContractError(f"{what}: {side[:-5]} keys are ordered {[_key_str(k) for k in mine]} in the "
                                    f"module but {[_key_str(k) for k in theirs]} in the pipeline")
        for field in ("effector_encoding", "command_encoding", "control_rate"):
            if getattr(self, field) != getattr(expected, field):
                raise ContractError(f"{what}: {field} is {getattr(self, field)!r} in the module but "
                                    f"{getattr(expected, field)!r} in the pipeline")
