"""A run's record: one CSV row per batch (cut back to the checkpoint on resume) and TorchRL's
WandbLogger, offline by default."""
from __future__ import annotations

import csv
import math
import os
from collections.abc import Mapping
from typing import Any

from torchrl.record.loggers import WandbLogger

from unn_rl.atomic import atomic_write
from unn_rl.config import LoggerConfig


class CsvLog:
    """One CSV row per batch, with a header, that can be cut back to a checkpoint.

    TorchRL's CSVLogger writes one two-column file per scalar and only appends, so after a crash
    it would keep the rows logged past the last checkpoint and log them again on resume; this
    writer keeps one table and truncates it to the checkpoint's last frame count.

    Args:
        path: the CSV file.
    """

    def __init__(self, path: str):
        self.path = path
        self.columns: list[str] | None = None
        self._file = None
        self._writer = None

    def start(self, resume_frames: int | None) -> None:
        """Opens the file: a fresh one, or (``resume_frames`` given) the old one cut to that frame count."""
        if resume_frames is None or not os.path.exists(self.path):
            if os.path.exists(self.path):
                os.unlink(self.path)  # rows of a run that never checkpointed
            return
        with open(self.path, newline="") as f:
            reader = csv.DictReader(f)
            columns = reader.fieldnames
            rows = [row for row in reader if row.get("frames") and int(row["frames"]) <= resume_frames]
        if not columns:
            return

        def write(f):
            writer = csv.DictWriter(f, fieldnames=columns)
            writer.writeheader()
            writer.writerows(rows)

        atomic_write(self.path, write, mode="w")
        self.columns = list(columns)

    def write(self, row: Mapping[str, Any]) -> None:
        """Appends a row (flushed at once, so a killed run keeps it); the first row fixes the columns."""
        if self._writer is None:
            if self.columns is None:
                self.columns = list(row)
            elif set(row) != set(self.columns):
                raise ValueError(f"{self.path}: the run logs columns {sorted(row)}, the file has {self.columns}")
            fresh = not os.path.exists(self.path)
            self._file = open(self.path, "a", newline="")
            self._writer = csv.DictWriter(self._file, fieldnames=self.columns)
            if fresh:
                self._writer.writeheader()
        self._writer.writerow(row)
        self._file.flush()

    def close(self) -> None:
        """Closes the file."""
        if self._file is not None:
            self._file.close()
            self._file, self._writer = None, None


class RunLogger:
    """The run's CSV record plus, optionally, TorchRL's WandbLogger.

    Args:
        run_dir: the run folder.
        cfg: the logger settings.
        exp_name: the run's name in wandb.
        config: the run's whole config, logged to wandb as hyper-parameters.
    """

    def __init__(self, run_dir: str, cfg: LoggerConfig, exp_name: str, config: Mapping | None = None):
        self.run_dir, self.cfg, self.exp_name, self.config = run_dir, cfg, exp_name, dict(config or {})
        self.csv = CsvLog(os.path.join(run_dir, cfg.csv))
        self.wandb: WandbLogger | None = None

    @property
    def csv_path(self) -> str:
        """The CSV file."""
        return self.csv.path

    def start(self, resume_frames: int | None = None, state: Mapping | None = None) -> None:
        """Opens the outputs; on resume cuts the CSV to ``resume_frames`` and reopens the same wandb run."""
        self.csv.start(resume_frames)
        w = self.cfg.wandb
        if w.enabled and w.mode != "disabled":
            saved = (state or {}).get("wandb") or {}
            run_id = saved.get("local", {}).get("id")  # the layout of torchrl's Logger.state_dict()
            self.wandb = WandbLogger(
                self.exp_name, offline=w.mode == "offline", save_dir=self.run_dir, id=run_id, project=w.project,
                entity=w.entity, group=w.group, tags=list(w.tags), mode=w.mode,
            )
            if saved:
                self.wandb.load_state_dict(saved)
            if resume_frames is None:
                self.wandb.log_hparams(self.config)

    def log(self, row: Mapping[str, Any]) -> None:
        """Logs one batch's figures, stepped by their ``frames``."""
        self.csv.write(row)
        if self.wandb is not None:
            # Stepping by frames (a step metric of its own) lets a resumed run log steps wandb
            # already saw before the crash; the CSV, not wandb, is the exact record.
            figures = {k: float(v) for k, v in row.items() if k != "frames" and math.isfinite(float(v))}
            self.wandb.log_metrics(figures, step=int(row["frames"]))

    def state_dict(self) -> dict[str, Any]:
        """What a checkpoint keeps to resume the same wandb run."""
        return {"wandb": self.wandb.state_dict() if self.wandb is not None else {}}

    def close(self) -> None:
        """Closes the CSV and finishes the wandb run."""
        self.csv.close()
        if self.wandb is not None:
            self.wandb.experiment.finish()
            self.wandb = None


def make_run_logger(run_dir: str, cfg: LoggerConfig, exp_name: str, config: Mapping | None = None) -> RunLogger:
    """A :class:`RunLogger` for a run folder (created if missing)."""
    os.makedirs(run_dir, exist_ok=True)
    return RunLogger(run_dir, cfg, exp_name, config)
