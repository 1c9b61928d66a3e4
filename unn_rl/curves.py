"""Learning-curve pictures from a run's CSV."""
from __future__ import annotations

import csv
import math
import os


def plot_learning_curve(csv_path: str, png_path: str, title: str | None = None) -> str:
    """Plots mean episode return against frames from a run's CSV to a PNG.

    Args:
        csv_path: the run's CSV (columns ``frames`` and ``episode_return``).
        png_path: the picture to write.
        title: the plot's title.

    Returns:
        ``png_path``.
    """
    import matplotlib

    matplotlib.use("Agg")  # no display: render to files only
    import matplotlib.pyplot as plt

    frames, returns = [], []
    with open(csv_path, newline="") as f:
        for row in csv.DictReader(f):
            value = float(row["episode_return"])
            if math.isfinite(value):  # batches in which no episode ended have no return
                frames.append(int(row["frames"]))
                returns.append(value)
    fig, ax = plt.subplots(figsize=(6, 4), dpi=100)
    ax.plot(frames, returns, marker="." if len(frames) < 50 else None)
    if not frames:
        ax.text(0.5, 0.5, "no episode completed", ha="center", va="center", transform=ax.transAxes)
    ax.set_xlabel("frames")
    ax.set_ylabel("mean episode return")
    ax.set_title(title or os.path.basename(os.path.dirname(os.path.abspath(csv_path))))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(png_path)
    plt.close(fig)
    return png_path
