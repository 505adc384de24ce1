"""Load an experiment table file safely, with every problem at file:line:col.

Parsing, tag refusal and schema diagnostics are those of
:func:`mdrlbt.dsl.settings_loader.load_settings_file`
(ruamel's round-trip loader; no tags, so nothing in the file can run code). After the schema
(``ExperimentTable``), references are checked: row ids are unique, ``after`` / ``init_from``
/ claims name rows of the table, dependencies have no cycle, tree files exist and parse,
``init_from`` names a brain of the row's tree, and a tree with learning nodes has a training
budget.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from mdrlbt.dsl.diagnostics import DiagnosticError, SourcePos
from mdrlbt.dsl.settings_loader import Loc, YamlFileKind, by_place, load_settings_file, position_of
from mdrlbt.experiment.table import Claim, Defaults, ExperimentTable, PaperValues, Row
from mdrlbt.experiment.table_checks import check_references
from mdrlbt.package_data import builtin_path

SECTION_MODELS: dict[str, type[BaseModel]] = {
    "defaults": Defaults,
    "rows": Row,
    "paper": PaperValues,
    "claims": Claim,
}


@dataclass(frozen=True)
class LoadedTable:
    table: ExperimentTable
    path: Path
    tree: Any
    """The parsed YAML, for positions."""

    def pos(self, loc: Loc, *, key: bool = False) -> SourcePos:
        return position_of(self.tree, loc, str(self.path), key=key)

    def tree_path(self, row: Row) -> Path:
        """The row's tree file, relative to the table file; when there is no such file, the
        built-in tree it names (``trees/exp1_bt.yaml``, ``exp1_bt``), as a command's tree
        argument does (``package_data.builtin_path``)."""
        beside = (self.path.parent / row.tree).resolve()
        if beside.exists():
            return beside
        builtin = builtin_path(row.tree)
        return builtin.resolve() if builtin is not None else beside


def _valid_keys(loc: Loc) -> list[str]:
    """Keys allowed where ``loc`` points (the last named section decides)."""
    model: type[BaseModel] = ExperimentTable
    for part in loc:
        model = SECTION_MODELS.get(str(part), model)
    return list(model.model_fields)


TABLE_FILE = YamlFileKind(
    "table",
    shape_hint="start with 'mdrlbt_experiment: 1'",
    tag_hint="write plain values: mappings, lists, numbers and strings",
    valid_keys=_valid_keys,
)


def load_table(path: str | Path) -> LoadedTable:
    """Read and check a table file; ``DiagnosticError`` with every problem found."""
    path = Path(path)
    table, root = load_settings_file(path, ExperimentTable, TABLE_FILE)
    loaded = LoadedTable(table, path, root)
    problems = check_references(loaded)
    if problems:
        raise DiagnosticError(by_place(problems))
    return loaded
