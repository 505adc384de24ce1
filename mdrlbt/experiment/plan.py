"""Which rows run, in what order, with what budget, their seeds (``Unit``: one row, one
training seed, one block of the evaluation episodes), and the configuration that decides
whether a finished unit's result can be kept (``unit_config``)."""

from __future__ import annotations

import hashlib
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mdrlbt.compiler.scenario_checks import scenario_task_file
from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, SourcePos
from mdrlbt.dsl.loader import load_document
from mdrlbt.dsl.names import choices_hint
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
                    choices_hint(name, ids, sort=True),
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


def scenario_digest(tree: Path) -> str:
    """SHA-256 over the files of the scenario ``tree`` names (its task file's folder, each
    file's path and bytes in path order): a changed scene or task file changes results."""
    folder = scenario_task_file(load_document(str(tree))).parent
    files = [
        Path(top, name)
        for top, _, names in os.walk(folder)  # symlinked folders are not walked into
        for name in names
    ]
    digest = hashlib.sha256()
    for path in sorted(f for f in files if f.is_file()):  # regular files (no FIFO, no device)
        digest.update(path.relative_to(folder).as_posix().encode() + b"\0")
        with path.open("rb") as handle:
            digest.update(hashlib.file_digest(handle, "sha256").digest())
    return digest.hexdigest()


@dataclass(frozen=True)
class Unit:
    """One training seed of one row: trained (when the row learns) and evaluated on its
    block of the row's episodes."""

    row: Row
    seed: int
    position: int
    """The seed's place among the row's seeds: which block of episodes it plays."""
    seeds: int
    """How many seeds the row has."""

    @property
    def key(self) -> tuple[str, int]:
        return self.row.id, self.seed

    @property
    def name(self) -> str:
        return f"{self.row.id} seed {self.seed}"


def episode_block(episodes: int, position: int, count: int) -> tuple[int, int]:
    """First episode and number of episodes of block ``position`` of ``count``: the
    episodes 0..episodes-1 cut into ``count`` consecutive blocks of nearly equal size."""
    first = position * episodes // count
    return first, (position + 1) * episodes // count - first


def units_of(loaded: LoadedTable, row: Row) -> list[Unit]:
    seeds = loaded.table.seeds(row)
    return [Unit(row, seed, index, len(seeds)) for index, seed in enumerate(seeds)]


def check_episodes(loaded: LoadedTable, rows: Sequence[Row], episodes: int) -> None:
    """Every seed of every row needs at least one episode of its own."""
    most = max((len(loaded.table.seeds(row)) for row in rows), default=1)
    if episodes < most:
        raise DiagnosticError(
            [
                Diagnostic(
                    SourcePos(str(loaded.path), 1, 1),
                    f"--episodes {episodes}: fewer episodes than seeds ({most})",
                    f"give at least {most} episodes: each seed plays its share of them",
                    "experiment-episodes",
                )
            ]
        )


def unit_config(
    loaded: LoadedTable, unit: Unit, options: RunOptions, configs: dict[tuple[str, int], dict]
) -> dict:
    """Everything a unit's result depends on; a stored result with another config is stale.
    ``configs`` holds the configs of the units it depends on (a retrained dependency makes
    it stale too): for ``init_from`` the same seed of the row named, for ``after`` every
    seed of it."""
    defaults = loaded.table.defaults
    row = unit.row
    episodes = options.episodes or defaults.episodes
    first, count = episode_block(episodes, unit.position, unit.seeds)
    depends_on: dict[str, Any] = {}
    for name in row.dependencies():
        if name in row.init_from.values():
            depends_on[name] = configs[(name, unit.seed)]
        else:
            depends_on[name] = [c for key, c in configs.items() if key[0] == name]
    return {
        "row": row.id,
        "tree": row.tree,
        "tree_sha256": file_digest(loaded.tree_path(row)),
        "scenario_sha256": scenario_digest(loaded.tree_path(row)),
        "steps": budget(row, options.budget_scale),
        "seed": unit.seed,
        "episodes": episodes,
        "first_episode": first,
        "block_episodes": count,
        "eval_seed": defaults.eval_seed,
        "n_envs": defaults.n_envs,
        "eval_envs": defaults.eval_envs,
        "checkpoint_every": defaults.checkpoint_every,
        "init_from": dict(row.init_from),
        "depends_on": depends_on,
    }
