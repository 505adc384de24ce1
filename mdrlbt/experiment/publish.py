"""After a run: the table of every current result beside the paper's values, the claims
checked, and the figures, written under the output folder."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from mdrlbt.experiment.claims import ClaimCheck, check_claims
from mdrlbt.experiment.figures import plot_all
from mdrlbt.experiment.outputs import TableLine, table_lines, write_tables
from mdrlbt.experiment.plan import RunOptions
from mdrlbt.experiment.runner import collect_results
from mdrlbt.experiment.table_loader import LoadedTable


@dataclass(frozen=True)
class Published:
    lines: list[TableLine]
    checks: list[ClaimCheck]
    files: list[Path]


def publish(loaded: LoadedTable, options: RunOptions) -> Published:
    table = loaded.table
    results = collect_results(loaded, options)
    lines = table_lines(table, results)
    scores = {row: float(result.summary["score_mean"]) for row, result in results.items()}
    checks = check_claims(table.claims, scores)
    episodes = options.episodes or table.defaults.episodes
    note = (
        f"Ours: mean ± std over {episodes} evaluation episodes per row (the paper: 32000), "
        f"training budget scale {options.budget_scale:g}; wall time is training plus "
        "evaluation on this machine. Paper values from its Table 1."
    )
    stem = loaded.path.stem
    files = write_tables(options.out, stem, table.name, lines, checks, note)
    files += plot_all(options.out, table.rows, results)
    return Published(lines, checks, files)
