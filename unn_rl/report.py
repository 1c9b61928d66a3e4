"""Turns a multirun folder into the paper's table layout (Markdown) and its learning-curve figure.

Usage: ``python -m unn_rl.report MULTIRUN_DIR [--out results/tennis]``.

Each job folder of the multirun holds ``.hydra/config.yaml`` (whose ``row`` section names the
table row: its case, configuration, training percentage, the metric, the paper's figure and the
row whose performance a transfer is compared with), ``eval.json`` (per-episode metrics),
``progress.csv`` (the learning curve) and ``run_info.json`` (commit and wall time). Rows gather
the jobs of every seed.

Curves are drawn one panel per reward: rows of mode ``recovery_residual`` were trained on Eq. 15,
not on the task's reward, rows with a ``mode.tracking_weight`` on the task's reward plus Eq.
15's tracking, rows with a ``mode.squeeze_weight`` or a ``mode.unrealised_weight`` on either less
that penalty; each reward gets a panel of its own.

Performance is the mean of the row's metric over every evaluation episode of every seed; its 95%
interval is a two-level bootstrap (seeds resampled, then episodes within each seed), so it holds
both the seed-to-seed and the episode-to-episode spread.
"""
from __future__ import annotations

import argparse
import collections
import csv
import json
import math
import os
import sys
from typing import Any

import numpy as np
from omegaconf import OmegaConf

ROW_FIELDS = ("name", "case", "config", "training", "metric", "paper", "kept_of", "order")
BOOTSTRAP_SAMPLES = 2000
DEFAULT_FIGURE = "task reward"
REWARD_PANELS = {"recovery_residual": "Eq. 15 residual reward"}
TRACKING_PANEL = "task reward + Eq. 15 tracking"
SQUEEZE_PANEL = " - squeeze penalty"  # appended to the panel of a job trained with it
UNREALISED_PANEL = " - unrealised-command penalty"  # likewise


class ReportError(ValueError):
    """A multirun folder the report cannot read; the message names the folder or file."""


class UnfinishedJobError(ReportError):
    """A job folder without ``eval.json``: its run has not finished."""


def _load_job(folder: str, metric: str | None = None) -> dict[str, Any] | None:
    config_path = os.path.join(folder, ".hydra", "config.yaml")
    if not os.path.isfile(config_path):
        return None
    config = OmegaConf.to_container(OmegaConf.load(config_path), resolve=False)
    row = config.get("row")
    if not isinstance(row, dict):
        raise ReportError(f"{config_path}: has no `row` section; run the experiment config (experiment=...)")
    missing = [field for field in ROW_FIELDS if field not in row]
    if missing:
        raise ReportError(f"{config_path}: row is missing {missing}")
    if metric is not None:  # another figure than the paper's: the paper's column does not apply
        row = {**row, "metric": metric, "paper": None}
    eval_path = os.path.join(folder, "eval.json")
    if not os.path.isfile(eval_path):
        raise UnfinishedJobError(f"{folder}: no eval.json; the job did not finish (re-launch the multirun to "
                                 f"resume it, or report the finished jobs alone with --finished-only)")
    with open(eval_path) as f:
        evaluation = json.load(f)
    kind, _, name = row["metric"].partition("/")
    if kind not in ("sum", "final") or name not in evaluation.get(kind, {}):
        raise ReportError(f"{eval_path}: no metric {row['metric']!r}; it has "
                          f"{sorted('sum/' + k for k in evaluation.get('sum', {}))}")
    info_path = os.path.join(folder, "run_info.json")
    info = json.load(open(info_path)) if os.path.isfile(info_path) else {}
    return {"folder": folder, "row": row, "seed": config.get("env", {}).get("seed"),
            "panel": _reward_panel(config.get("mode", {})),
            "episodes": np.asarray(evaluation[kind][name], dtype=np.float64), "info": info,
            "lengths": np.asarray(evaluation["length"], dtype=np.float64),
            "returns": np.asarray(evaluation["return"], dtype=np.float64),
            "time_limit": config.get("task", {}).get("time_limit"),
            "curve": _read_curve(os.path.join(folder, "progress.csv"))}


def _reward_panel(mode: dict[str, Any]) -> str:
    """The reward a job's curve is in: the task's, Eq. 15's, or the task's plus tracking, less the penalties."""
    if mode.get("name") in REWARD_PANELS:
        return REWARD_PANELS[mode["name"]]
    panel = TRACKING_PANEL if (mode.get("tracking_weight") or 0) > 0 else DEFAULT_FIGURE
    penalties = ((SQUEEZE_PANEL, "squeeze_weight"), (UNREALISED_PANEL, "unrealised_weight"))
    return panel + "".join(name for name, weight in penalties if (mode.get(weight) or 0) > 0)


def _read_curve(path: str) -> tuple[np.ndarray, np.ndarray] | None:
    if not os.path.isfile(path):
        return None
    frames, returns = [], []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            value = float(r["episode_return"])
            if math.isfinite(value):
                frames.append(int(r["frames"]))
                returns.append(value)
    return np.asarray(frames), np.asarray(returns)


def load_rows(multirun_dir: str, metric: str | None = None, unfinished: list[str] | None = None
              ) -> list[dict[str, Any]]:
    """Every row of a multirun, its jobs gathered, in the experiment's order.

    Args:
        multirun_dir: the multirun folder.
        metric: an evaluation figure (``sum/<name>`` or ``final/<name>``) to report instead of
            each row's own (its ``row.metric``); the paper's figures are then left out.
        unfinished: None: a job that has not finished is an error; a list: such jobs are left
            out and their folders appended to it (a report of a multirun still running).

    Raises:
        ReportError: the folder has no finished job, or a job is incomplete or malformed.
    """
    if not os.path.isdir(multirun_dir):
        raise ReportError(f"{multirun_dir}: no such folder")
    jobs = []
    for entry in sorted(os.listdir(multirun_dir)):
        try:
            job = _load_job(os.path.join(multirun_dir, entry), metric)
        except UnfinishedJobError:
            if unfinished is None:
                raise
            unfinished.append(entry)
            continue
        if job is not None:
            jobs.append(job)
    if not jobs and unfinished:
        raise ReportError(f"{multirun_dir}: no finished job folders in it ({len(unfinished)} unfinished left out)")
    if not jobs:
        raise ReportError(f"{multirun_dir}: no job folders (with .hydra/config.yaml) in it")
    rows = collections.OrderedDict()
    for job in sorted(jobs, key=lambda j: (j["row"]["order"], str(j["seed"]))):
        rows.setdefault(job["row"]["name"], {"row": job["row"], "jobs": []})["jobs"].append(job)
    return list(rows.values())


def performance(jobs: list[dict[str, Any]], seed: int = 0) -> tuple[float, float, float]:
    """Mean over all episodes of all seeds, and its 95% two-level bootstrap interval."""
    rng = np.random.default_rng(seed)
    per_seed = [job["episodes"] for job in jobs]
    mean = float(np.mean(np.concatenate(per_seed)))
    samples = np.empty(BOOTSTRAP_SAMPLES)
    for b in range(BOOTSTRAP_SAMPLES):
        chosen = rng.integers(len(per_seed), size=len(per_seed))
        samples[b] = np.mean(np.concatenate([rng.choice(per_seed[i], size=len(per_seed[i])) for i in chosen]))
    low, high = np.percentile(samples, [2.5, 97.5])
    return mean, float(low), float(high)


def _kept(value: float, original: float) -> str:
    """The share of its original's figure a transfer keeps, as the tables print it."""
    return f"{100 * value / original:.0f}%" if original else "n/a (original 0)"


def markdown_table(rows: list[dict[str, Any]]) -> str:
    """The paper's table layout with our figures beside the paper's and the share each transfer keeps."""
    figures = {r["row"]["name"]: performance(r["jobs"]) for r in rows}
    lines = ["| Case | Config | Training | Ours (mean [95% CI]) | Seeds x episodes | Paper | Ours kept | Paper kept |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        row, (mean, low, high) = r["row"], figures[r["row"]["name"]]
        episodes = f"{len(r['jobs'])} x {len(r['jobs'][0]['episodes'])}"
        kept = paper_kept = ""
        base = row["kept_of"]
        if base and base in figures:
            kept = _kept(mean, figures[base][0])
            base_paper = next(x["row"]["paper"] for x in rows if x["row"]["name"] == base)
            if row["paper"] is not None and base_paper:
                paper_kept = _kept(row["paper"], base_paper)
        paper = "" if row["paper"] is None else f"{row['paper']:g}"
        lines.append(f"| {row['case']} | {row['config']} | {row['training']} | {mean:.2f} [{low:.2f}, {high:.2f}] | "
                     f"{episodes} | {paper} | {kept} | {paper_kept} |")
    return "\n".join(lines) + "\n"


def seed_table(rows: list[dict[str, Any]]) -> str:
    """Each row seed by seed: its metric, the share kept of the same seed's original, episode length and return.

    "Ended early" counts the test episodes shorter than the task's time limit (a fall, on the
    biped). A transfer row ends with its seeds' means and the mean of their shares, which weighs
    each seed alike, where ``markdown_table``'s share is of the means over all seeds; a seed whose
    original scored 0 has no share and is left out of that mean.

    Args:
        rows: the rows of :func:`load_rows`.

    Returns:
        The Markdown table, a line per job and one more per transfer row.
    """
    means = {(r["row"]["name"], job["seed"]): float(job["episodes"].mean()) for r in rows for job in r["jobs"]}
    lines = ["| Case | Config | Training | Seed | Ours (mean) | Kept (of the seed's original) | Episode length | "
             "Return | Ended early |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        row, seed_means, shares = r["row"], [], []
        for job in r["jobs"]:
            mean, kept = means[(row["name"], job["seed"])], ""
            seed_means.append(mean)
            base = means.get((row["kept_of"], job["seed"])) if row["kept_of"] else None
            if base is not None:
                kept = _kept(mean, base)
            if base:
                shares.append(mean / base)
            lengths, early = job["lengths"], ""
            if job["time_limit"] is not None:
                early = f"{int(np.sum(lengths < job['time_limit']))} of {len(lengths)}"
            lines.append(f"| {row['case']} | {row['config']} | {row['training']} | {job['seed']} | {mean:.2f} | {kept} | "
                         f"{lengths.mean():.0f} | {job['returns'].mean():.0f} | {early} |")
        if shares:
            lines.append(f"| {row['case']} | {row['config']} | {row['training']} | mean of the seeds | "
                         f"{np.mean(seed_means):.2f} | {100 * np.mean(shares):.0f}% | | | |")
    return "\n".join(lines) + "\n"


def curve_panels(rows: list[dict[str, Any]]) -> dict[str, list[tuple[dict[str, Any], list]]]:
    """The rows that have learning curves (a zero-shot row has none), with them, by reward panel."""
    panels = collections.OrderedDict()
    for r in rows:
        curves = [job["curve"] for job in r["jobs"] if job["curve"] is not None and len(job["curve"][0])]
        if curves:
            panels.setdefault(r["jobs"][0]["panel"], []).append((r, curves))
    return panels


def plot_curves(rows: list[dict[str, Any]], path: str, title: str) -> str:
    """Mean episode return against frames, one line per row, shaded between the seeds' min and max."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = curve_panels(rows) or {DEFAULT_FIGURE: []}
    fig, axes = plt.subplots(1, len(panels), figsize=(8 * len(panels), 5), dpi=110, squeeze=False)
    for ax, (panel, panel_rows) in zip(axes[0], panels.items()):
        for r, curves in panel_rows:
            grid = np.unique(np.concatenate([frames for frames, _ in curves]))
            values = np.stack([np.interp(grid, frames, returns) for frames, returns in curves])
            label = f"{r['row']['case']} ({r['row']['config']}, {r['row']['training']})"
            line, = ax.plot(grid, values.mean(axis=0), label=label)
            ax.fill_between(grid, values.min(axis=0), values.max(axis=0), color=line.get_color(), alpha=0.2)
        ax.set_xlabel("frames")
        ax.set_ylabel(f"mean episode return ({panel})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


def write_report(multirun_dir: str, out: str, title: str, metric: str | None = None,
                 finished_only: bool = False) -> dict[str, str]:
    """Writes ``table.md``, ``seeds.md`` (each seed's figures), ``curves.png`` and ``provenance.json`` to ``out``.

    ``provenance.json`` holds the commits, package versions and wall time of the jobs.

    ``metric`` replaces every row's metric (see :func:`load_rows`). With ``finished_only`` the
    jobs that have not finished are left out, and ``provenance.json`` names them.
    """
    unfinished = [] if finished_only else None
    rows = load_rows(multirun_dir, metric, unfinished)
    os.makedirs(out, exist_ok=True)
    table_path = os.path.join(out, "table.md")
    with open(table_path, "w") as f:
        f.write(markdown_table(rows))
    seeds_path = os.path.join(out, "seeds.md")
    with open(seeds_path, "w") as f:
        f.write(seed_table(rows))
    curves_path = plot_curves(rows, os.path.join(out, "curves.png"), title)
    infos = [job["info"] for r in rows for job in r["jobs"]]
    versions = collections.defaultdict(set)  # each package's versions over the jobs that recorded them
    for info in infos:
        for package, version in info.get("versions", {}).items():
            versions[package].add(version)
    provenance = {
        "multirun": os.path.abspath(multirun_dir),
        "commits": sorted({i.get("commit", "unknown") for i in infos}),
        "versions": {package: sorted(found) for package, found in sorted(versions.items())},
        "jobs": len(infos),
        "unfinished_jobs_left_out": unfinished or [],
        "job_wall_s_sum": round(sum(i.get("wall_s", 0.0) for i in infos), 1),
        "first_start": min((i["started"] for i in infos if "started" in i), default=None),
        "last_end": max((i["finished"] for i in infos if "finished" in i), default=None),
    }
    provenance_path = os.path.join(out, "provenance.json")
    with open(provenance_path, "w") as f:
        json.dump(provenance, f, indent=1)
    return {"table": table_path, "seeds": seeds_path, "curves": curves_path, "provenance": provenance_path}


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("multirun_dir", help="the multirun folder (hydra.sweep.dir)")
    parser.add_argument("--out", default=None, help="where to write the report (default: the multirun folder)")
    parser.add_argument("--title", default="learning curves", help="the figure's title")
    parser.add_argument("--metric", default=None,
                        help="report this evaluation figure (e.g. sum/carry) instead of each row's; no paper column")
    parser.add_argument("--finished-only", action="store_true",
                        help="leave out the jobs that have not finished (a multirun still running)")
    args = parser.parse_args(argv)
    try:
        paths = write_report(args.multirun_dir, args.out or args.multirun_dir, args.title, args.metric,
                             args.finished_only)
    except ReportError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    with open(paths["table"]) as f:
        print(f.read())
    for name, path in paths.items():
        print(f"{name}: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
