"""Evaluation results for people and programs: a rich table, JSON, and the distributions
of score and time as a PNG (the MDRL-BT paper's Figure 9: one histogram per measure)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from rich.table import Table

    from mdrlbt.evaluation.evaluate import EvalSummary
    from mdrlbt.run.episodes import EpisodeLog


def summary_table(summary: EvalSummary) -> Table:
    from rich.table import Table

    actions = "sampled actions" if summary.stochastic else "greedy"
    title = f"{summary.tree} on {summary.scenario} ({actions})"
    table = Table(title=title, min_width=72)
    for column in ("", "mean ± std", "95 % CI of the mean", "min", "max"):
        table.add_column(column, justify="left" if not column else "right")
    table.add_row(
        "score",
        f"{summary.score_mean:.2f} ± {summary.score_std:.2f}",
        interval_text(summary.score_ci95),
        f"{summary.score_min:.2f}",
        f"{summary.score_max:.2f}",
    )
    table.add_row(
        "time (s)",
        f"{summary.time_mean:.2f} ± {summary.time_std:.2f}",
        interval_text(summary.time_ci95),
        f"{summary.time_min:.2f}",
        f"{summary.time_max:.2f}",
    )
    table.caption = (
        f"{summary.episodes} episodes ({summary.envs} copies, seed {summary.seed}); "
        f"completion rate {summary.completion_rate:.1%}; per episode: "
        f"{summary.wall_contacts_mean:.2f} wall contacts, "
        f"{summary.violations_mean:.2f} broken rules"
    )
    return table


def interval_text(interval: tuple[float, float] | None) -> str:
    """``[low, high]`` with two decimals; "-" when there is none (a single episode)."""
    return "-" if interval is None else f"[{interval[0]:.2f}, {interval[1]:.2f}]"


def summary_json(summary: EvalSummary) -> str:
    return json.dumps(summary.as_json(), indent=2)


def plot_distributions(summary: EvalSummary, log: EpisodeLog, out: Path) -> None:
    """Histograms of the episodes' scores and times, side by side, written to ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, (score_axis, time_axis) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
    score_axis.hist(log.scores, bins=40, color="tab:blue")
    score_axis.axvline(summary.score_mean, color="black", linestyle="--", label="mean")
    score_axis.set(xlabel="score", ylabel="episodes", title="Score")
    time_axis.hist(log.times, bins=40, color="tab:orange")
    time_axis.axvline(summary.time_mean, color="black", linestyle="--", label="mean")
    time_axis.set(xlabel="time (s)", ylabel="episodes", title="Time")
    score_axis.legend()
    figure.suptitle(
        f"{summary.tree} on {summary.scenario}: score {summary.score_mean:.1f} ± "
        f"{summary.score_std:.1f}, time {summary.time_mean:.1f} ± {summary.time_std:.1f} s "
        f"({summary.episodes} episodes)"
    )
    figure.savefig(out, dpi=100)
    plt.close(figure)
