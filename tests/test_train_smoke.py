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

from unn_rl.checkpoint import CheckpointError, load_checkpoint, load_latest_checkpoint
from unn_rl.envs.tasks.reacher import Reacher
from unn_rl.store import read_module

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FRAMES_PER_BATCH = 64
# 8 simulations, 10-step episodes, 64 frames a batch: a batch takes a fraction of a second.
TINY = [f"ppo.frames_per_batch={FRAMES_PER_BATCH}", "ppo.minibatch_size=32", "ppo.epochs=2", "env.batch_size=8",
        "env.nthread=1", "eval.episodes=4", "eval.batch_size=4", "task.time_limit=10", "logger.progress_bar=false",
        "eval.video_steps=6"]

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
    with open(run_dir / "rollout.gif", "rb") as f:
        assert f.read(6) == b"GIF89a"

    with open(run_dir / "eval.json") as f:
        evaluation = json.load(f)
    assert evaluation["episodes"] == 4 and len(evaluation["return"]) == 4
    for name in (*Reacher.reward_term_names, *Reacher.metric_names):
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
    saved = load_latest_checkpoint(str(run_dir / "checkpoint.pt"))["frames"]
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


def _check_run_files(run_dir, trained=True, zero_shot=False):
    if trained:
        assert (run_dir / "checkpoint.pt").exists()
        assert len(_rows(run_dir / "progress.csv")) >= 1
        with open(run_dir / "learning_curve.png", "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    for name in ("eval.json",) + (("eval_zero_shot.json",) if zero_shot else ()):
        with open(run_dir / name) as f:
            assert json.load(f)["episodes"] == 4


@pytest.fixture(scope="module")
def tennis_runs(tmp_path_factory):
    """One tiny run of each mode on Tennis, chained as the paper's workflow chains them."""
    root = tmp_path_factory.mktemp("modes")
    tennis = ["task=tennis", "logger=csv", f"ppo.total_frames={2 * FRAMES_PER_BATCH}"]

    def run(name, *overrides):
        result = _run(root, root / name, *TINY_TENNIS, *overrides)
        assert result.returncode == 0, f"{name}: {result.stderr[-3000:]}"
        return root / name

    runs = {}
    for robot in ("kuka", "generic3"):  # robot modules first (the primitive), as the workflow goes
        runs[f"primitive_{robot}"] = run(f"primitive_{robot}", "mode=primitive", f"robot={robot}", "logger=csv",
                                         f"ppo.total_frames={2 * FRAMES_PER_BATCH}")
    modules = str(root / "modules")
    os.makedirs(modules)
    for robot in ("kuka", "generic3"):
        os.link(runs[f"primitive_{robot}"] / "modules" / f"{robot}_output.unnmod",
                os.path.join(modules, f"{robot}_output.unnmod"))
    runs["unn"] = run("unn", *tennis, "mode=unn", "robot=kuka", f"mode.output_modules={modules}")
    runs["hcl"] = run("hcl", *tennis, "mode=hcl")
    runs["hcl_tracking"] = run("hcl_tracking", *tennis, "mode=hcl", "mode.tracking_weight=0.5")
    # The baseline explores with noise correlated in time: train.py's path through that sampler.
    runs["ppo"] = run("ppo", *tennis, "mode=ppo", "robot=kuka", "ppo.noise_time_constant_s=0.1")
    task_module = runs["unn"] / "modules" / "tennis_task.unnmod"
    runs["unn_transfer"] = run("unn_transfer", *tennis, "mode=unn_transfer", "robot=generic3",
                               f"mode.task_module={task_module}", f"mode.output_modules={modules}",
                               "mode.finetune_fraction=0.5")
    runs["unn_transfer_zero"] = run("unn_transfer_zero", *tennis, "mode=unn_transfer", "robot=generic3",
                                    f"mode.task_module={task_module}", "mode.output_modules=analytic")
    runs["ppo_transfer"] = run("ppo_transfer", *tennis, "mode=ppo_transfer", "robot=generic3",
                               f"mode.vanilla_module={runs['ppo'] / 'modules' / 'tennis_vanilla.unnmod'}")
    for name in ("recovery_classic", "recovery_residual"):
        runs[name] = run(name, *tennis, f"mode={name}", "robot=generic3", f"mode.task_module={task_module}")
    return runs


TINY_TENNIS = ["task.time_limit=10"]


@pytest.mark.parametrize("name", ["unn", "hcl", "ppo", "unn_transfer", "ppo_transfer", "recovery_classic",
                                  "recovery_residual"])
def test_tennis_mode_writes_its_files(tennis_runs, name):
    zero_shot = name in ("unn_transfer", "ppo_transfer")
    _check_run_files(tennis_runs[name], zero_shot=zero_shot)


def test_modes_store_what_they_trained(tennis_runs):
    assert read_module(tennis_runs["unn"] / "modules" / "tennis_task.unnmod").contract.stage == "task"
    assert read_module(tennis_runs["hcl"] / "modules" / "tennis_task.unnmod").contract.owner == "tennis"
    assert read_module(tennis_runs["ppo"] / "modules" / "tennis_vanilla.unnmod").contract.stage == "vanilla"
    for name in ("unn_transfer", "recovery_classic", "recovery_residual"):
        stored = read_module(tennis_runs[name] / "modules" / "generic3_output.unnmod")
        assert stored.contract.owner == "generic3" and stored.contract.stage == "output"


def test_zero_shot_transfer_trains_nothing(tennis_runs):
    run_dir = tennis_runs["unn_transfer_zero"]
    _check_run_files(run_dir, trained=False, zero_shot=True)
    assert not (run_dir / "checkpoint.pt").exists()


def test_residual_recovery_logs_the_residual_reward(tennis_runs):
    rows = _rows(tennis_runs["recovery_residual"] / "progress.csv")
    returns = [float(r["episode_return"]) for r in rows if r["episode_return"] not in ("", "nan")]
    # Eq. 15 lies in (0, 1] per step, while a 10-step Tennis episode returns whole bounces.
    assert returns and all(0 < r <= 10 for r in returns)
    assert all(0 < float(r["info/tracking"]) <= 1 for r in rows)


def test_hcl_logs_its_tracking_term_only_when_weighted(tennis_runs):
    tracked = _rows(tennis_runs["hcl_tracking"] / "progress.csv")
    assert tracked and all(0 < float(r["info/tracking"]) <= 1 for r in tracked)
    assert "info/tracking" not in _rows(tennis_runs["hcl"] / "progress.csv")[0]


@pytest.mark.parametrize("override, named", [
    ("mode=unn_transfer", "mode.task_module"),
    ("mode=ppo robot=leg_type1", "is a leg"),
    ("mode=ppo_transfer", "mode.vanilla_module"),
    ("task=nope", "task"),
])
def test_wrong_mode_settings_fail_clearly(tmp_path, override, named):
    result = _run(tmp_path, tmp_path / "run", "task=tennis", *override.split(), timeout=60)
    assert result.returncode != 0 and named in result.stderr, result.stderr[-2000:]


def test_corrupt_checkpoint_falls_back_to_the_previous_one(tmp_path):
    run_dir = tmp_path / "run"
    overrides = ["mode=primitive", "logger=csv", "ppo.checkpoint_every=1"]
    first = _run(tmp_path, run_dir, *overrides, f"ppo.total_frames={4 * FRAMES_PER_BATCH}")
    assert first.returncode == 0, first.stderr[-3000:]
    previous = load_checkpoint(str(run_dir / "checkpoint.pt.prev"))["frames"]
    assert previous == 3 * FRAMES_PER_BATCH
    path = run_dir / "checkpoint.pt"
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])  # truncated, as by a crash mid-copy
    with pytest.raises(CheckpointError, match="unreadable"):
        load_checkpoint(str(path))
    (run_dir / "run_info.json").unlink()  # the run is not finished any more: train to a longer budget
    second = _run(tmp_path, run_dir, *overrides, f"ppo.total_frames={6 * FRAMES_PER_BATCH}")
    assert second.returncode == 0, second.stderr[-3000:]
    assert f"resumed at {previous}" in second.stdout + second.stderr
    frames = [int(r["frames"]) for r in _rows(run_dir / "progress.csv")]
    assert frames == [FRAMES_PER_BATCH * (i + 1) for i in range(6)]


def test_same_seed_same_rows_other_seed_other_rows(tmp_path):
    def rows(name, seed):
        result = _run(tmp_path, tmp_path / name, "mode=ppo", "logger=csv", f"env.seed={seed}",
                      f"ppo.total_frames={3 * FRAMES_PER_BATCH}")
        assert result.returncode == 0, result.stderr[-3000:]
        timing = {"frames_per_s", "time_s"}
        return [{k: v for k, v in r.items() if k not in timing} for r in _rows(tmp_path / name / "progress.csv")]

    first, again, other = rows("a", 0), rows("b", 0), rows("c", 1)
    assert first == again
    assert first != other


def test_two_job_joblib_multirun(tmp_path):
    sweep = tmp_path / "sweep"
    command = [sys.executable, os.path.join(ROOT, "train.py"), "-m", *TINY, "mode=ppo", "logger=csv",
               f"ppo.total_frames={2 * FRAMES_PER_BATCH}", "env.seed=0,1", f"hydra.sweep.dir={sweep}"]
    result = subprocess.run(command, cwd=ROOT, env=_env(tmp_path), capture_output=True, text=True, timeout=180)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "Joblib" in result.stdout + result.stderr
    for job in ("0", "1"):
        with open(sweep / job / "eval.json") as f:
            assert json.load(f)["episodes"] == 4


def test_killed_at_five_random_points_every_step_logged_once(tmp_path):
    """SIGKILL at 5 random points, resuming each time: the final CSV has every step exactly once."""
    import random

    run_dir, batches = tmp_path / "run", 30
    overrides = ["mode=ppo", "logger=csv", f"ppo.total_frames={batches * FRAMES_PER_BATCH}", "ppo.checkpoint_every=1"]
    csv_path = run_dir / "progress.csv"
    rng = random.Random(5)
    kills = 0
    for target in sorted(rng.sample(range(2, batches - 2), 5)):
        proc = subprocess.Popen(_command(run_dir, *overrides), cwd=ROOT, env=_env(tmp_path),
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + 90
        while len(_rows(csv_path)) < target and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
            kills += 1
        proc.wait(timeout=30)
    assert kills >= 3  # most kills must land mid-run for the test to mean anything
    result = _run(tmp_path, run_dir, *overrides)
    assert result.returncode == 0, result.stderr[-3000:]
    frames = [int(r["frames"]) for r in _rows(csv_path)]
    assert frames == [FRAMES_PER_BATCH * (i + 1) for i in range(batches)]
    final = load_checkpoint(str(run_dir / "checkpoint.pt"))
    assert final["frames"] == batches * FRAMES_PER_BATCH
    print(f"killed {kills} times at random points; the CSV has each of {batches} steps once")


def test_multi_process_collector_switch(tmp_path):
    run_dir = tmp_path / "run"
    result = _run(tmp_path, run_dir, "mode=ppo", "logger=csv", "ppo.collector_workers=2", "ppo.frames_per_batch=128",
                  f"ppo.total_frames={3 * 128}", "eval.video=false")
    assert result.returncode == 0, result.stderr[-3000:]
    assert [int(r["frames"]) for r in _rows(run_dir / "progress.csv")] == [128, 256, 384]
    assert load_checkpoint(str(run_dir / "checkpoint.pt"))["frames"] == 384
