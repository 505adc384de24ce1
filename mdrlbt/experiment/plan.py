"""Which rows run, in what order, with what budget, and the configuration that decides
whether a finished row's result can be kept (``row_config``)."""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, SourcePos
from mdrlbt.dsl.yaml_model import did_you_mean
from mdrlbt.experiment.table import Row
from mdrlbt.experiment.table_loader import LoadedTable


@dataclass(frozen=True)
class RunOptions:
    out: Path
    budget_scale: float = 1.0
    episodes: int | None = None
    """Evaluation episodes per row; ``None``: the table's ``defaults.episodes``."""
    only: tuple[str, ...] = ()
    """Row ids to run (with the rows they depend on); empty: every row."""


def budget(row: Row, scale: float) -> int:
    """Training steps of ``row``: its ``steps`` times ``scale``, at least 1 when it trains."""
    return max(1, round(row.steps * scale)) if row.steps else 0


def run_order(loaded: LoadedTable, only: Sequence[str]) -> list[Row]:
    """The selected rows and everything they depend on, dependencies first, otherwise in
    table order. ``DiagnosticError`` for an unknown id in ``only``."""
    table = loaded.table
    ids = [row.id for row in table.rows]
    unknown = [name for name in only if name not in ids]
    if unknown:
        raise DiagnosticError(
            [
                Diagnostic(
                    SourcePos(str(loaded.path), 1, 1),
                    f"--only: the table has no row {name!r}",
                    did_you_mean(name, ids),
                    "experiment-only",
                )
                for name in unknown
            ]
        )
    wanted = set(only or ids)
    stack = list(wanted)
    while stack:
        for dependency in table.row(stack.pop()).dependencies():
            if dependency not in wanted:
                wanted.add(dependency)
                stack.append(dependency)
    ordered: list[Row] = []
    placed: set[str] = set()
    while len(ordered) < len(wanted):
        for row in table.rows:
            ready = all(dep in placed for dep in row.dependencies())
            if row.id in wanted and row.id not in placed and ready:
                ordered.append(row)
                placed.add(row.id)
                break
    return ordered


def file_digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def row_config(
    loaded: LoadedTable, row: Row, options: RunOptions, configs: dict[str, dict]
) -> dict:
    """Everything a row's result depends on; a stored result with another config is stale.
    ``configs`` holds the configs of the rows it depends on (a retrained dependency makes
    the row stale too)."""
    defaults = loaded.table.defaults
    return {
        "row": row.id,
        "tree": row.tree,
        "tree_sha256": file_digest(loaded.tree_path(row)),
        "steps": budget(row, options.budget_scale),
        "episodes": options.episodes or defaults.episodes,
        "seed": defaults.seed,
        "eval_seed": defaults.eval_seed,
        "n_envs": defaults.n_envs,
        "eval_envs": defaults.eval_envs,
        "init_from": dict(row.init_from),
        "depends_on": {name: configs[name] for name in row.dependencies()},
    }
