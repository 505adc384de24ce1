"""Training curves of runs, like the MDRL-BT paper's Figure 8: mean episode score and each
brain's mean option return against training steps, read from the runs' ``metrics.csv``."""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from mdrlbt.training.metrics import METRICS_FILE


class MetricsError(Exception):
    """A run's metrics cannot be read; the message names the file and what is wrong."""


@dataclass(frozen=True)
class Curves:
    """One run's logged columns: ``steps`` and every other column by name."""

    label: str
    steps: list[float]
    columns: dict[str, list[float]]

    def brains(self) -> list[str]:
        return [name.removeprefix("reward_") for name in self.columns if name.startswith("reward_")]


def read_curves(run_dir: Path) -> Curves:
    """The rows of ``run_dir/metrics.csv``; ``MetricsError`` when missing, empty or damaged."""
    path = run_dir / METRICS_FILE
    if not path.is_file():
        raise MetricsError(f"{run_dir} has no {METRICS_FILE} (train it first with mdrlbt train)")
    with path.open(newline="") as source:
        rows = list(csv.reader(source))
    if not rows or "steps" not in rows[0]:
        raise MetricsError(f"{path}:1: no header with a 'steps' column")
    header = rows[0]
    values: dict[str, list[float]] = {name: [] for name in header}
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise MetricsError(f"{path}:{line}: {len(row)} values, the header has {len(header)}")
        for name, text in zip(header, row, strict=True):
            try:
                values[name].append(float(text))
            except ValueError:
                raise MetricsError(f"{path}:{line}: {name} is {text!r}, not a number") from None
    if not values["steps"]:
        raise MetricsError(f"{path}: no rows yet (the first is written after one log interval)")
    steps = values.pop("steps")
    return Curves(run_dir.name or str(run_dir), steps, values)


def _finite(steps: Sequence[float], values: Sequence[float]) -> tuple[list[float], list[float]]:
    kept = [(s, v) for s, v in zip(steps, values, strict=True) if math.isfinite(v)]
    return [s for s, _ in kept], [v for _, v in kept]


def plot_curves(runs: Sequence[Curves], out: Path) -> None:
    """Write a PNG of two panels: episode score and brain rewards against steps."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, (score_axes, reward_axes) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    for run in runs:
        steps, scores = _finite(run.steps, run.columns.get("score_mean", []))
        score_axes.plot(steps, scores, label=run.label)
        for brain in run.brains():
            steps, rewards = _finite(run.steps, run.columns[f"reward_{brain}"])
            reward_axes.plot(steps, rewards, label=f"{run.label}: {brain}")
    score_axes.set(xlabel="steps", ylabel="mean episode score", title="Episode score")
    reward_axes.set(xlabel="steps", ylabel="mean option return", title="Reward per brain")
    for axes in (score_axes, reward_axes):
        axes.grid(alpha=0.3)
        axes.legend(fontsize="small")
    figure.savefig(out, dpi=120)
    plt.close(figure)
