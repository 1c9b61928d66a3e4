"""The Tennis Table 1/4 experiment config end to end on a tiny budget, through the report command."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from unn_rl import report
from unn_rl.report import ReportError, load_rows
from unn_rl.report import main as report_main

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TINY = ["env.batch_size=8", "env.nthread=1", "ppo.frames_per_batch=64", "ppo.minibatch_size=32", "ppo.epochs=1",
        "ppo.total_frames=128", "eval.episodes=3", "eval.batch_size=3", "task.time_limit=10", "logger=csv",
        "logger.progress_bar=false", "eval.video=false", "env.seed=0,1"]

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def multirun(tmp_path_factory):
    sweep = tmp_path_factory.mktemp("tennis") / "multirun"
    command = [sys.executable, os.path.join(ROOT, "train.py"), "-m", "experiment=tennis_table1", *TINY,
               f"hydra.sweep.dir={sweep}"]
    result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stderr[-4000:]
    return sweep, command


def test_every_row_and_seed_ran(multirun):
    sweep, _ = multirun
    rows = load_rows(str(sweep))
    assert [r["row"]["name"] for r in rows][:2] == ["unn_original", "unn_bb_0"]
    assert len(rows) == 11 and all(len(r["jobs"]) == 2 for r in rows)


def test_report_writes_the_table_and_curves(multirun, tmp_path, capsys):
    sweep, _ = multirun
    assert report_main([str(sweep), "--out", str(tmp_path), "--title", "tennis"]) == 0
    table = (tmp_path / "table.md").read_text()
    assert "| UNN original | Kuka | 100% |" in table and "18.74" in table and "Recovery residual" in table
    assert (tmp_path / "curves.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    seeds = (tmp_path / "seeds.md").read_text()
    assert "| UNN original | Kuka | 100% | 0 |" in seeds and "| UNN original | Kuka | 100% | 1 |" in seeds
    provenance = json.loads((tmp_path / "provenance.json").read_text())
    assert provenance["jobs"] == 22 and provenance["commits"] and provenance["job_wall_s_sum"] > 0
    assert provenance["versions"]["mujoco"] == [mujoco.__version__]  # the physics a result was made with


def test_report_of_another_metric_leaves_the_paper_out(multirun, tmp_path):
    sweep, _ = multirun
    assert report_main([str(sweep), "--out", str(tmp_path), "--metric", "sum/paddle_hits"]) == 0
    table = (tmp_path / "table.md").read_text()
    assert "| UNN original | Kuka | 100% |" in table and "18.74" not in table
    assert report_main([str(sweep), "--out", str(tmp_path), "--metric", "sum/nothing"]) == 2


def test_a_report_of_a_running_multirun_leaves_out_only_the_unfinished_jobs(multirun, tmp_path):
    sweep, _ = multirun
    running = tmp_path / "running"
    shutil.copytree(sweep, running)
    (running / "unn_bb_0_seed1" / "eval.json").unlink()
    with pytest.raises(ReportError, match="unn_bb_0_seed1: no eval.json.*--finished-only"):
        load_rows(str(running))
    assert report_main([str(running), "--out", str(tmp_path / "out"), "--finished-only"]) == 0
    provenance = json.loads((tmp_path / "out" / "provenance.json").read_text())
    assert provenance["jobs"] == 21 and provenance["unfinished_jobs_left_out"] == ["unn_bb_0_seed1"]
    rows = {r["row"]["name"]: len(r["jobs"]) for r in load_rows(str(running), unfinished=[])}
    assert rows["unn_bb_0"] == 1 and rows["unn_original"] == 2
    for evaluation in running.glob("*/eval.json"):
        evaluation.unlink()
    with pytest.raises(ReportError, match="no finished job folders in it \\(22 unfinished left out\\)"):
        load_rows(str(running), unfinished=[])


def test_relaunch_skips_finished_jobs(multirun):
    sweep, command = multirun
    before = {p: os.path.getmtime(os.path.join(sweep, p, "eval.json")) for p in os.listdir(sweep)
              if os.path.isfile(os.path.join(sweep, p, "eval.json"))}
    result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "finished already" in result.stdout + result.stderr
    after = {p: os.path.getmtime(os.path.join(sweep, p, "eval.json")) for p in before}
    assert after == before


def test_reevaluate_evaluates_finished_jobs_again_and_trains_nothing(multirun):
    sweep, command = multirun
    jobs = ["unn_original_seed0", "unn_bb_0_seed0"]
    progress = (sweep / jobs[0] / "progress.csv").read_text()
    result = subprocess.run([*command[:-2], "env.seed=0", "+row=tennis/unn_original,tennis/unn_bb_0",
                             command[-1], "reevaluate=true"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    for job in jobs:
        info = json.loads((sweep / job / "run_info.json").read_text())
        assert info["frames"] == info["reevaluated"]["frames"] == (128 if job.startswith("unn_original") else 0)
        assert "reevaluate=true" not in info["command"]  # the training's record is kept
        assert "reevaluate=true" in info["reevaluated"]["command"]
    assert (sweep / jobs[0] / "progress.csv").read_text() == progress  # no batch trained
    assert "nothing left to train" in result.stdout + result.stderr and "nan frames/s" not in result.stdout + result.stderr


def test_report_refuses_a_folder_without_jobs(tmp_path):
    with pytest.raises(ReportError, match="no job folders"):
        load_rows(str(tmp_path))
    assert report_main([str(tmp_path / "missing")]) == 2


def test_table_keeps_the_papers_share_when_our_original_scored_nothing():
    def row(name, paper, kept_of, scores):
        meta = {"name": name, "case": name, "config": "c", "training": "0%", "metric": "sum/m", "paper": paper,
                "kept_of": kept_of, "order": 0}
        return {"row": meta, "jobs": [{"episodes": np.asarray(scores, dtype=np.float64)}]}

    table = report.markdown_table([row("original", 800.0, None, [0.0, 0.0]), row("transfer", 200.0, "original", [5.0, 7.0])])
    transfer = table.splitlines()[-1]
    assert "| n/a (original 0) | 25% |" in transfer, transfer


def test_the_seed_table_gives_each_seeds_share_of_its_own_original_and_the_episodes_that_ended_early():
    def job(seed, scores, lengths):
        return {"seed": seed, "episodes": np.asarray(scores, dtype=np.float64), "time_limit": 10,
                "lengths": np.asarray(lengths, dtype=np.float64), "returns": np.asarray(scores, dtype=np.float64)}

    def row(name, kept_of, jobs):
        return {"row": {"name": name, "case": name, "config": "c", "training": "0%", "kept_of": kept_of}, "jobs": jobs}

    table = report.seed_table([row("original", None, [job(0, [4.0, 4.0], [10, 10]), job(1, [1.0, 1.0], [10, 10])]),
                               row("transfer", "original", [job(0, [2.0, 2.0], [10, 3]), job(1, [1.0, 1.0], [10, 10])])])
    lines = table.splitlines()
    assert lines[2] == "| original | c | 0% | 0 | 4.00 |  | 10 | 4 | 0 of 2 |"
    assert lines[4] == "| transfer | c | 0% | 0 | 2.00 | 50% | 6 | 2 | 1 of 2 |"
    assert lines[5] == "| transfer | c | 0% | 1 | 1.00 | 100% | 10 | 1 | 0 of 2 |"
    # The seeds weigh alike: (50% + 100%) / 2, where the share of the means would be 1.5 / 2.5 = 60%.
    assert lines[6] == "| transfer | c | 0% | mean of the seeds | 1.50 | 75% | | | |"


def test_a_row_without_curves_gets_no_panel():
    curve = (np.array([1.0, 2.0]), np.array([0.5, 0.7]))
    trained = {"jobs": [{"panel": report.TRACKING_PANEL, "curve": curve}]}
    zero_shot = {"jobs": [{"panel": report.DEFAULT_FIGURE, "curve": None}]}
    panels = report.curve_panels([trained, zero_shot])
    assert list(panels) == [report.TRACKING_PANEL]
    assert panels[report.TRACKING_PANEL] == [(trained, [curve])]


def test_each_training_reward_gets_its_own_curve_panel():
    assert report._reward_panel({"name": "unn"}) == report.DEFAULT_FIGURE
    assert report._reward_panel({"name": "hcl", "tracking_weight": 0.0}) == report.DEFAULT_FIGURE
    assert report._reward_panel({"name": "hcl", "tracking_weight": 0.5}) == report.TRACKING_PANEL
    squeezed = {"name": "unn", "tracking_weight": 0.5, "squeeze_weight": 0.2}
    assert report._reward_panel(squeezed) == report.TRACKING_PANEL + report.SQUEEZE_PANEL
    assert report._reward_panel({"name": "unn", "squeeze_weight": 0.2}) == report.DEFAULT_FIGURE + report.SQUEEZE_PANEL
    unrealised = {"name": "unn", "tracking_weight": 0.5, "unrealised_weight": 1.0}
    assert report._reward_panel(unrealised) == report.TRACKING_PANEL + report.UNREALISED_PANEL
    both = {"name": "unn", "squeeze_weight": 0.2, "unrealised_weight": 1.0}
    assert report._reward_panel(both) == report.DEFAULT_FIGURE + report.SQUEEZE_PANEL + report.UNREALISED_PANEL
    assert report._reward_panel({"name": "recovery_residual"}) == report.REWARD_PANELS["recovery_residual"]
