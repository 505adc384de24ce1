"""Figures of a table's results, one PNG per experiment:

- ``training_EXP.png`` (the paper's Figure 8): each trained row's mean episode score against
  training steps (from its runs' ``metrics.csv``, one line per seed in the row's colour)
  and, when the experiment has learning composite nodes, a second panel with the mean return
  of their brains (Figure 8's option graphs);
- ``scores_EXP.png`` (Figure 9): the distributions of score and time over the greedy
  evaluation episodes of every row (all its seeds).
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from mdrlbt.experiment.results import UnitResult, read_episodes
from mdrlbt.experiment.table import Row
from mdrlbt.experiment.table_loader import LoadedTable

Results = dict[tuple[str, int], UnitResult]

FIGURES_DIR = "figures"


def _metrics(run_dir: Path) -> dict[str, np.ndarray]:
    path = run_dir / "metrics.csv"
    if not path.is_file():
        return {}
    with path.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    if not rows:
        return {}
    return {key: np.array([_float(row[key]) for row in rows]) for key in rows[0]}


def _float(text: str | None) -> float:
    try:
        return float(text) if text not in (None, "") else math.nan
    except ValueError:
        return math.nan


def _option_brains(run_dir: Path) -> list[str]:
    try:
        brains = json.loads((run_dir / "config.json").read_text())["brains"]
    except (OSError, json.JSONDecodeError, KeyError):
        return []
    return [name for name, brain in brains.items() if brain.get("kind") == "option"]


def plot_training(out: Path, experiment: str, rows: Sequence[Row], results: Results) -> Path | None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curves = []
    for row in rows:
        for (name, _), result in sorted(results.items()):
            if name != row.id or result.run_dir is None:
                continue
            run_dir = out / result.run_dir
            curves.append((row, _metrics(run_dir), _option_brains(run_dir)))
    curves = [curve for curve in curves if "steps" in curve[1]]
    if not curves:
        return None
    with_options = any(options for _, _, options in curves)
    panels = 2 if with_options else 1
    figure, axes = plt.subplots(1, panels, figsize=(6 * panels, 4), layout="constrained")
    axes = np.atleast_1d(axes)
    colours: dict[str, str] = {}
    for row, metrics, options in curves:
        first = row.id not in colours
        colour = colours.setdefault(row.id, f"C{len(colours) % 10}")
        label = row.model if first else None
        axes[0].plot(metrics["steps"], metrics["score_mean"], color=colour, label=label)
        for brain in options:
            column = metrics.get(f"reward_{brain}")
            if column is not None:
                brain_label = f"{row.model}: {brain}" if first else None
                axes[1].plot(metrics["steps"], column, color=colour, label=brain_label)
    axes[0].set(xlabel="training steps", ylabel="mean episode score", title="Episodes")
    if with_options:
        axes[1].set(xlabel="training steps", ylabel="mean return", title="Option nodes")
    for axis in axes:
        axis.legend(fontsize="small")
    figure.suptitle(f"Experiment {experiment}: training")
    path = out / FIGURES_DIR / f"training_{experiment}.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=100)
    plt.close(figure)
    return path


def plot_distributions(
    out: Path, experiment: str, rows: Sequence[Row], results: Results
) -> Path | None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    seeds = {row.id: sorted(s for name, s in results if name == row.id) for row in rows}
    shown = [row for row in rows if seeds[row.id]]
    if not shown:
        return None
    figure, (score_axis, time_axis) = plt.subplots(1, 2, figsize=(12, 4), layout="constrained")
    for row in shown:
        blocks = [read_episodes(out, row.id, seed) for seed in seeds[row.id]]
        scores = np.concatenate([block.scores["greedy"] for block in blocks])
        times = np.concatenate([block.times["greedy"] for block in blocks])
        label = f"{row.model} ({scores.mean():.1f} ± {scores.std():.1f})"
        score_axis.hist(scores, bins=40, histtype="step", linewidth=1.5, label=label)
        time_axis.hist(times, bins=40, histtype="step", linewidth=1.5, label=row.model)
    score_axis.set(xlabel="score", ylabel="episodes", title="Score")
    time_axis.set(xlabel="time (s)", ylabel="episodes", title="Time")
    score_axis.legend(fontsize="small")
    time_axis.legend(fontsize="small")
    figure.suptitle(f"Experiment {experiment}: evaluation episodes")
    path = out / FIGURES_DIR / f"scores_{experiment}.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=100)
    plt.close(figure)
    return path


def plot_all(out: Path, loaded: LoadedTable, results: Results) -> list[Path]:
    rows = loaded.table.rows
    experiments = list(dict.fromkeys(row.experiment for row in rows))
    written: list[Path] = []
    for experiment in experiments:
        members = [row for row in rows if row.experiment == experiment]
        for plot in (plot_training, plot_distributions):
            path = plot(out, experiment, members, results)
            if path is not None:
                written.append(path)
    return written
