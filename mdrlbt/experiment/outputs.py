"""The results table beside the paper's values: rich (terminal), markdown, CSV and JSON.

One line per row of the table file, in its order; a row without a result shows "-". Ours:
the mean over the row's seeds of each seed's mean (over its block of episodes) ± the spread
across seeds (the standard deviation of the seeds' means, ddof 1; none with one seed), for
score and time, greedy and stochastic side by side; the seeds done, our training steps and
budget, our wall time (training + evaluation, summed over seeds).
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from mdrlbt.experiment.claims import MODES, ClaimCheck
from mdrlbt.experiment.results import UnitResult, write_text_atomic
from mdrlbt.experiment.table import ExperimentTable

if TYPE_CHECKING:
    from rich.table import Table

COLUMNS = (
    "exp",
    "model",
    "paper_score",
    "paper_time",
    "paper_steps",
    *(f"{what}_{mode}{part}" for what in ("score", "time") for mode in MODES
      for part in ("", "_spread")),
    "seeds_done",
    "seeds",
    "episodes",
    "trained_steps",
    "budget",
    "train_seconds",
    "eval_seconds",
)  # fmt: skip


@dataclass(frozen=True)
class TableLine:
    values: dict[str, Any]
    """Column -> value (``None``: no value)."""


def _over_seeds(means: list[float]) -> tuple[float | None, float | None]:
    if not means:
        return None, None
    spread = float(np.std(means, ddof=1)) if len(means) > 1 else None
    return float(np.mean(means)), spread


def table_lines(
    table: ExperimentTable, results: dict[tuple[str, int], UnitResult]
) -> list[TableLine]:
    lines = []
    for row in table.rows:
        seeds = table.seeds(row)
        done = [results[(row.id, seed)] for seed in seeds if (row.id, seed) in results]
        values: dict[str, Any] = {
            "exp": row.experiment,
            "model": row.model,
            "paper_score": row.paper.score,
            "paper_time": row.paper.time,
            "paper_steps": row.paper.steps,
        }
        for what in ("score", "time"):
            for mode in MODES:
                means = [
                    float((getattr(r, mode) or r.greedy)[f"{what}_mean"]) for r in done
                ]  # a tree without policies plays the same episodes either way
                mean, spread = _over_seeds(means)
                values[f"{what}_{mode}"], values[f"{what}_{mode}_spread"] = mean, spread
        values |= {
            "seeds_done": len(done),
            "seeds": len(seeds),
            "episodes": sum(r.greedy["episodes"] for r in done) if done else None,
            "trained_steps": min(r.trained_steps for r in done) if done else None,
            "budget": done[0].config["steps"] if done else None,
            "train_seconds": sum(r.train_seconds for r in done) if done else None,
            "eval_seconds": sum(r.eval_seconds for r in done) if done else None,
        }
        lines.append(TableLine({"row": row.id, **values}))
    return lines


def _number(value: Any, digits: int = 2) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def _steps(value: Any) -> str:
    """Step counts as the paper writes them (``1e7``, ``3e7``) from a million up, else with
    thousands separators, so a column never mixes ``1e5`` with ``120,000``."""
    if value is None or value == 0:
        return "-"
    exponent = len(str(int(value))) - 1
    mantissa = value / 10**exponent
    if exponent >= 6 and abs(mantissa - round(mantissa)) < 1e-9:
        return f"{round(mantissa)}e{exponent}"
    return f"{int(value):,}"


def _minutes(seconds: Any) -> str:
    return "-" if seconds is None else f"{seconds / 60:.1f}"


HEADERS = (
    "Exp",
    "Model",
    "Paper S",
    "Paper T",
    "Paper train",
    "S greedy",
    "S stochastic",
    "T greedy",
    "T stochastic",
    "Seeds",
    "Train",
    "Wall (min)",
)


def _mean_spread(mean: Any, spread: Any) -> str:
    if mean is None:
        return "-"
    return f"{mean:.2f}" if spread is None else f"{mean:.2f} ± {spread:.2f}"


def display_cells(line: TableLine) -> list[str]:
    v = line.values
    wall = None
    if v["eval_seconds"] is not None:
        wall = (v["train_seconds"] or 0.0) + v["eval_seconds"]
    cells = [
        str(v["exp"]),
        str(v["model"]),
        _number(v["paper_score"], 4),
        _number(v["paper_time"], 4),
        _steps(v["paper_steps"]),
    ]
    for what in ("score", "time"):
        for mode in MODES:
            cells.append(_mean_spread(v[f"{what}_{mode}"], v[f"{what}_{mode}_spread"]))
    seeds = f"{v['seeds_done']}/{v['seeds']}" if v["seeds_done"] else "-"
    return [*cells, seeds, _steps(v["trained_steps"]), _minutes(wall)]


def claim_lines(checks: list[ClaimCheck]) -> list[str]:
    return [f"{check.claim.text}: {check.verdict} ({check.detail})" for check in checks]


def claim_json(check: ClaimCheck) -> dict[str, Any]:
    modes = {
        mode: {
            "holds": result.holds,
            "verdict": result.verdict,
            "comparisons": [
                {
                    "row": c.row,
                    "other": c.other,
                    "metric": c.metric,
                    "difference": c.interval.estimate,
                    "low": c.interval.low,
                    "high": c.interval.high,
                }
                for c in result.comparisons
            ],
        }
        for mode, result in check.modes.items()
    }
    return {
        "text": check.claim.text,
        "kind": check.claim.kind,
        "verdict": check.verdict,
        "missing": check.missing,
        "modes": modes,
    }


def rich_table(title: str, lines: list[TableLine]) -> Table:
    from rich.table import Table

    table = Table(title=title)
    for index, header in enumerate(HEADERS):
        table.add_column(header, justify="left" if index < 2 else "right")
    for line in lines:
        table.add_row(*display_cells(line))
    return table


def markdown(title: str, lines: list[TableLine], checks: list[ClaimCheck], note: str) -> str:
    out = [f"# {title}", "", note, ""]
    out.append("| " + " | ".join(HEADERS) + " |")
    out.append("|" + "|".join("---" if i < 2 else "---:" for i in range(len(HEADERS))) + "|")
    out += ["| " + " | ".join(display_cells(line)) + " |" for line in lines]
    if checks:
        out += ["", "## The paper's claims", ""]
        out += [f"- {line}" for line in claim_lines(checks)]
    return "\n".join(out) + "\n"


def csv_text(lines: list[TableLine]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["row", *COLUMNS])
    for line in lines:
        writer.writerow(
            ["" if line.values[c] is None else line.values[c] for c in ["row", *COLUMNS]]
        )
    return buffer.getvalue()


def json_text(lines: list[TableLine], checks: list[ClaimCheck]) -> str:
    document = {
        "rows": [line.values for line in lines],
        "claims": [claim_json(check) for check in checks],
    }
    return json.dumps(document, indent=2) + "\n"


def write_tables(
    out: Path, stem: str, title: str, lines: list[TableLine], checks: list[ClaimCheck], note: str
) -> list[Path]:
    written = []
    for suffix, text in (
        (".md", markdown(title, lines, checks, note)),
        (".csv", csv_text(lines)),
        (".json", json_text(lines, checks)),
    ):
        path = out / f"{stem}{suffix}"
        write_text_atomic(path, text)
        written.append(path)
    return written
