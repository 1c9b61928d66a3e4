"""Smoke tests of train.py in a subprocess: each mode end to end on a tiny budget, a run killed
with SIGKILL and resumed, and config errors caught before any work."""
from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from unn_rl.envs.tasks.reacher import Reacher
from unn_rl.checkpoint import load_checkpoint
from unn_rl.store import read_module

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FRAMES_PER_BATCH = 64
# 8 simulations, 10-step episodes, 64 frames a batch: a batch takes a fraction of a second.
TINY = [f"ppo.frames_per_batch={FRAMES_PER_BATCH}", "ppo.minibatch_size=32", "ppo.epochs=2", "env.batch_size=8",
        "env.nthread=1", "eval.episodes=4", "eval.batch_size=4", "task.time_limit=10", "logger.progress_bar=false"]

pytestmark = pytest.mark.slow


def _command(run_dir, *overrides) -> list[str]:
    return [sys.executable, os.path.join(ROOT, "train.py"), *TINY, *overrides, f"hydra.run.dir={run_dir}"]


def _env(tmp_path) -> dict[str, str]:
    # Keep wandb's own files (cache, settings) inside the test's folder.
    wandb_home = str(tmp_path / "wandb_home")
    return {**os.environ, "WANDB_SILENT": "true", "WANDB_CACHE_DIR": wandb_home, "WANDB_CONFIG_DIR": wandb_home,
            "WANDB_DATA_DIR": wandb_home}


def _run(tmp_path, run_dir, *overrides, timeout=120) -> subprocess.CompletedProcess:
    return subprocess.run(_command(run_dir, *overrides), cwd=ROOT, env=_env(tmp_path), capture_output=True, text=True,
                          timeout=timeout)


def _rows(path) -> list[dict[str, str]]:
    """The CSV's complete rows (a row being written may lack its newline)."""
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        text = f.read()
    lines = text.splitlines(keepends=True)
    complete = "".join(line for line in lines if line.endswith("\n"))
    return list(csv.DictReader(complete.splitlines()))


@pytest.mark.parametrize("mode, logger", [("primitive", "local"), ("ppo", "csv")])
def test_mode_end_to_end(tmp_path, mode, logger):
    run_dir = tmp_path / "run"
    total = 8 * FRAMES_PER_BATCH
    start = time.perf_counter()
    result = _run(tmp_path, run_dir, f"mode={mode}", f"logger={logger}", f"ppo.total_frames={total}")
    took = time.perf_counter() - start
    assert result.returncode == 0, result.stderr[-3000:]

    checkpoint = load_checkpoint(str(run_dir / "checkpoint.pt"))
    assert checkpoint["frames"] == total and checkpoint["batches"] == 8

    rows = _rows(run_dir / "progress.csv")
    assert [int(r["frames"]) for r in rows] == [FRAMES_PER_BATCH * (i + 1) for i in range(8)]
    for column in ("frames_per_s", "episode_return", "loss/loss_objective", "info/ik_match", "info/position_error"):
        assert column in rows[0]
    assert float(rows[-1]["frames_per_s"]) > 0

    with open(run_dir / "learning_curve.png", "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"

    with open(run_dir / "eval.json") as f:
        evaluation = json.load(f)
    assert evaluation["episodes"] == 4 and len(evaluation["return"]) == 4
    for name in (*Reacher.reward_terms_names(), *Reacher.metric_names()):
        assert len(evaluation["sum"][name]) == 4 and len(evaluation["final"][name]) == 4
        assert f"sum/{name}" in evaluation["mean"] and f"final/{name}" in evaluation["mean"]

    if mode == "primitive":
        stored = read_module(run_dir / "modules" / "kuka_output.unnmod")
        assert stored.contract.stage == "output" and stored.contract.owner == "kuka"
        assert stored.provenance["owner_kind"] == "robot"
        assert stored.provenance["evaluation"]["episodes"] == 4
        assert stored.provenance["training_config"]["frames"] == total
    if logger == "local":
        assert any(name.startswith("offline-run-") for name in os.listdir(run_dir / "wandb"))
    print(f"mode={mode} logger={logger}: {took:.1f} s")


def test_killed_run_resumes_with_every_step_logged_once(tmp_path):
    run_dir = tmp_path / "run"
    batches = 20
    overrides = ["mode=primitive", "logger=csv", f"ppo.total_frames={batches * FRAMES_PER_BATCH}",
                 "ppo.checkpoint_every=1"]
    csv_path = run_dir / "progress.csv"
    proc = subprocess.Popen(_command(run_dir, *overrides), cwd=ROOT, env=_env(tmp_path), stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 90
        while len(_rows(csv_path)) < 3:
            assert proc.poll() is None, f"the run ended before it was killed: {proc.stderr.read()[-3000:]}"
            assert time.monotonic() < deadline, "no 3 CSV rows within 90 s"
            time.sleep(0.02)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        proc.stderr.close()
    assert proc.returncode == -signal.SIGKILL
    before = _rows(csv_path)
    saved = load_checkpoint(str(run_dir / "checkpoint.pt"))["frames"]
    assert 0 < saved < batches * FRAMES_PER_BATCH

    result = _run(tmp_path, run_dir, *overrides)
    assert result.returncode == 0, result.stderr[-3000:]
    assert f"resumed at {saved}" in result.stdout + result.stderr

    rows = _rows(csv_path)
    frames = [int(r["frames"]) for r in rows]
    assert frames == [FRAMES_PER_BATCH * (i + 1) for i in range(batches)]  # increasing, no gap, no repeat
    assert [int(r["batch"]) for r in rows] == list(range(1, batches + 1))
    # The rows up to the checkpoint are the ones the killed run wrote.
    assert [r for r in rows if int(r["frames"]) <= saved] == [r for r in before if int(r["frames"]) <= saved]
    final = load_checkpoint(str(run_dir / "checkpoint.pt"))
    assert final["frames"] == batches * FRAMES_PER_BATCH and final["batches"] == batches


@pytest.mark.parametrize("override, named", [("+ppo.lrr=1", "ppo.lrr"), ("ppo.lr=-1", "ppo.lr")])
def test_wrong_config_fails_before_any_work(tmp_path, override, named):
    run_dir = tmp_path / "run"
    result = _run(tmp_path, run_dir, override, timeout=60)
    assert result.returncode != 0
    assert named in result.stderr
    assert not (run_dir / "checkpoint.pt").exists() and not (run_dir / "progress.csv").exists()
