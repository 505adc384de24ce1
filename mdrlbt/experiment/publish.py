"""After a run: the table of every current result beside the paper's values, the claims
checked with their intervals, and the figures, written under the output folder."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mdrlbt.experiment.claims import MODES, ClaimCheck, RowValues, check_claims
from mdrlbt.experiment.figures import plot_all
from mdrlbt.experiment.outputs import TableLine, table_lines, write_tables
from mdrlbt.experiment.plan import RunOptions
from mdrlbt.experiment.results import UnitResult, read_episodes
from mdrlbt.experiment.runner import collect_results
from mdrlbt.experiment.table_loader import LoadedTable


@dataclass(frozen=True)
class Published:
    lines: list[TableLine]
    checks: list[ClaimCheck]
    files: list[Path]


def row_values(
    loaded: LoadedTable, out: Path, results: dict[tuple[str, int], UnitResult]
) -> dict[str, dict[str, RowValues]]:
    """Mode -> row -> its episodes 0..N-1 in order (its seeds' blocks joined), for every
    row whose every seed has a result."""
    found: dict[str, dict[str, RowValues]] = {mode: {} for mode in MODES}
    for row in loaded.table.rows:
        seeds = loaded.table.seeds(row)
        if not all((row.id, seed) in results for seed in seeds):
            continue
        blocks = [read_episodes(out, row.id, seed) for seed in seeds]
        for mode in MODES:
            scores = np.concatenate([block.scores[mode] for block in blocks])
            times = np.concatenate([block.times[mode] for block in blocks])
            found[mode][row.id] = RowValues(scores, times, len(seeds))
    return found


def compute_spent(results: dict[tuple[str, int], UnitResult]) -> str:
    """The whole table's cost so far: control steps trained and hours of training and
    evaluation, summed over the (row, seed) units done."""
    steps = sum(result.trained_steps for result in results.values())
    seconds = sum(result.train_seconds + result.eval_seconds for result in results.values())
    return (
        f"In all, the {len(results)} (row, seed) units done trained {steps:,} control steps "
        f"and took {seconds / 3600:.1f} hours of training and evaluation, summed over the units."
    )


def publish(loaded: LoadedTable, options: RunOptions) -> Published:
    table = loaded.table
    results = collect_results(loaded, options)
    lines = table_lines(table, results)
    checks = check_claims(table.claims, row_values(loaded, options.out, results))
    episodes = options.episodes or table.defaults.episodes
    note = (
        f"Ours: {episodes} evaluation episodes per row (the paper: 32000), split over the "
        "row's seeds, on the same placements in every row (one evaluation seed); each cell "
        "is the mean over seeds of the seed's mean ± the spread across seeds (standard "
        "deviation of the seeds' means), greedy and with sampled actions (stochastic). "
        "Claims hold only when each difference is above zero beyond its 95 % interval (a "
        "stratified bootstrap over seeds and the paired episodes within them). Training "
        f"budget scale {options.budget_scale:g}; wall time is training plus evaluation, "
        "summed over seeds, on this machine. Paper values from its Table 1. "
        f"{compute_spent(results)}"
    )
    stem = loaded.path.stem
    files = write_tables(options.out, stem, table.name, lines, checks, note)
    files += plot_all(options.out, loaded, results)
    return Published(lines, checks, files)
