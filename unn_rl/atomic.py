"""Atomic file writes: a reader, or a crash, sees either the old file or the new one, never half."""
from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from typing import Any


def atomic_write(path: str, write: Callable[[Any], None], mode: str = "wb", keep_previous: str | None = None) -> None:
    """Writes ``path`` through ``write(file)``: a temporary file in the same folder, fsync, rename.

    Args:
        path: the file to write; its folder is created if missing.
        write: called with the open temporary file.
        mode: ``"wb"`` or ``"w"``.
        keep_previous: if given, the file being replaced is moved there just before the rename,
            once the new one is safely on disk.
    """
    folder = os.path.dirname(path) or "."
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix="." + os.path.basename(path) + ".", suffix=".tmp")
    try:
        with os.fdopen(fd, mode) as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)
        if keep_previous is not None and os.path.exists(path):
            os.replace(path, keep_previous)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    try:  # make the rename itself durable; not every platform lets a folder be opened
        dir_fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dir_fd)
    except OSError:
        pass
    finally:
        os.close(dir_fd)


def remove_stale_temporaries(folder: str, name: str) -> None:
    """Removes the temporary files a killed writer of ``name`` left in ``folder``."""
    for entry in os.listdir(folder):
        if entry.startswith("." + name + ".") and entry.endswith(".tmp"):
            os.unlink(os.path.join(folder, entry))
