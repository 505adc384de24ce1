"""The results table beside the paper's values: rich (terminal), markdown, CSV and JSON.

One line per row of the table file, in its order; a row without a result shows "-".
Columns: experiment, model, the paper's mean score / mean time / training steps, ours
(mean ± std), our training steps and budget, our wall time (training + evaluation).
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from mdrlbt.experiment.claims import ClaimCheck
from mdrlbt.experiment.results import RowResult, write_text_atomic
from mdrlbt.experiment.table import ExperimentTable

if TYPE_CHECKING:
    from rich.table import Table

COLUMNS = (
    "exp",
    "model",
    "paper_score",
    "paper_time",
    "paper_steps",
    "score_mean",
    "score_std",
    "time_mean",
    "time_std",
    "episodes",
    "trained_steps",
    "budget",
    "train_seconds",
    "eval_seconds",
)


@dataclass(frozen=True)
class TableLine:
    values: dict[str, Any]
    """Column -> value (``None``: no value)."""


def table_lines(table: ExperimentTable, results: dict[str, RowResult]) -> list[TableLine]:
    lines = []
    for row in table.rows:
        result = results.get(row.id)
        summary = result.summary if result is not None else {}
        values: dict[str, Any] = {
            "exp": row.experiment,
            "model": row.model,
            "paper_score": row.paper.score,
            "paper_time": row.paper.time,
            "paper_steps": row.paper.steps,
            "score_mean": summary.get("score_mean"),
            "score_std": summary.get("score_std"),
            "time_mean": summary.get("time_mean"),
            "time_std": summary.get("time_std"),
            "episodes": summary.get("episodes"),
            "trained_steps": result.trained_steps if result is not None else None,
            "budget": result.config["steps"] if result is not None else None,
            "train_seconds": result.train_seconds if result is not None else None,
            "eval_seconds": result.eval_seconds if result is not None else None,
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
    "Mean S",
    "Mean T",
    "Train",
    "Wall (min)",
)


def display_cells(line: TableLine) -> list[str]:
    v = line.values
    score = "-" if v["score_mean"] is None else f"{v['score_mean']:.2f} ± {v['score_std']:.2f}"
    duration = "-" if v["time_mean"] is None else f"{v['time_mean']:.2f} ± {v['time_std']:.2f}"
    wall = None
    if v["eval_seconds"] is not None:
        wall = (v["train_seconds"] or 0.0) + v["eval_seconds"]
    return [
        str(v["exp"]),
        str(v["model"]),
        _number(v["paper_score"], 4),
        _number(v["paper_time"], 4),
        _steps(v["paper_steps"]),
        score,
        duration,
        _steps(v["trained_steps"]),
        _minutes(wall),
    ]


def claim_lines(checks: list[ClaimCheck]) -> list[str]:
    return [f"{check.claim.text}: {check.verdict} ({check.detail})" for check in checks]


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
        "claims": [
            {"text": c.claim.text, "holds": c.holds, "verdict": c.verdict, "detail": c.detail}
            for c in checks
        ],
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
