"""Load an experiment table file safely, with every problem at file:line:col.

The YAML is read by ruamel's round-trip loader (plain mappings, sequences and scalars, with
the position of every key and value); explicit tags are refused, so nothing in the file can
run code. After the schema (``ExperimentTable``), references are checked: row ids are
unique, ``after`` / ``init_from`` / claims name rows of the table, dependencies have no
cycle, tree files exist and parse, ``init_from`` names a brain of the row's tree, and a tree
with learning nodes has a training budget.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap
from ruamel.yaml.error import MarkedYAMLError

from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, SourcePos
from mdrlbt.experiment.table import Claim, Defaults, ExperimentTable, PaperValues, Row
from mdrlbt.experiment.table_checks import check_references
from mdrlbt.sim.task_loader import did_you_mean, position_of

Loc = tuple[str | int, ...]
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
        return (self.path.parent / row.tree).resolve()


def _dotted(loc: Loc) -> str:
    return ".".join(str(part) for part in loc) if loc else "<top level>"


def _error(pos: SourcePos, message: str, hint: str = "", code: str = "") -> DiagnosticError:
    return DiagnosticError([Diagnostic(pos, message, hint, code)])


def _tags(node: Any, loc: Loc, file: str, root: Any) -> list[Diagnostic]:
    found: list[Diagnostic] = []
    tag = getattr(getattr(node, "tag", None), "value", None)
    if tag is not None:
        tag = tag.replace("tag:yaml.org,2002:", "!!")
        found.append(
            Diagnostic(
                position_of(root, loc, file),
                f"{_dotted(loc)}: YAML tag {tag!r} is not allowed",
                "write plain values: mappings, lists, numbers and strings",
                "table-yaml-tag",
            )
        )
    if isinstance(node, dict):
        for part, child in node.items():
            found += _tags(child, (*loc, part), file, root)
    elif isinstance(node, list):
        for index, child in enumerate(node):
            found += _tags(child, (*loc, index), file, root)
    return found


def _valid_keys(loc: Loc) -> list[str]:
    """Keys allowed where ``loc`` points (the last named section decides)."""
    model: type[BaseModel] = ExperimentTable
    for part in loc:
        model = SECTION_MODELS.get(str(part), model)
    return list(model.model_fields)


def _schema_diagnostics(error: ValidationError, root: Any, file: str) -> list[Diagnostic]:
    found = []
    for problem in error.errors():
        loc = tuple(part for part in problem["loc"] if not str(part).startswith("function-"))
        kind = problem["type"]
        if kind == "extra_forbidden":
            where = loc[:-1]
            message = f"unknown key {loc[-1]!r} in {_dotted(where)}"
            hint = did_you_mean(str(loc[-1]), _valid_keys(where))
            pos = position_of(root, loc, file, key=True)
        elif kind == "missing":
            message = f"missing key {loc[-1]!r} in {_dotted(loc[:-1])}"
            hint, pos = "", position_of(root, loc[:-1], file)
        else:
            message = f"{_dotted(loc)}: {problem['msg'].removeprefix('Value error, ')}"
            hint, pos = "", position_of(root, loc, file)
        found.append(Diagnostic(pos, message, hint, f"table-{kind}"))
    return found


def _parse(path: Path) -> Any:
    file = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        reason = getattr(error, "strerror", None) or str(error)
        raise _error(
            SourcePos(file, 1, 1), f"cannot read table file: {reason}", "", "table-io"
        ) from None
    try:
        root = YAML(typ="rt").load(text)
    except MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        problem = (error.problem or error.context or "invalid YAML").strip()
        raise _error(
            SourcePos(file, line, column), f"invalid YAML: {problem}", "", "yaml"
        ) from None
    if not isinstance(root, CommentedMap):
        raise _error(
            SourcePos(file, 1, 1),
            "a table file must be a mapping of keys to values",
            "start with 'mdrlbt_experiment: 1'",
            "table-shape",
        )
    return root


def load_table(path: str | Path) -> LoadedTable:
    """Read and check a table file; ``DiagnosticError`` with every problem found."""
    path = Path(path)
    root = _parse(path)
    problems = _tags(root, (), str(path), root)
    if problems:
        raise DiagnosticError(problems)
    try:
        table = ExperimentTable.model_validate(root)
    except ValidationError as error:
        raise DiagnosticError(_by_place(_schema_diagnostics(error, root, str(path)))) from None
    loaded = LoadedTable(table, path, root)
    problems = check_references(loaded)
    if problems:
        raise DiagnosticError(_by_place(problems))
    return loaded


def _by_place(problems: list[Diagnostic]) -> list[Diagnostic]:
    return sorted(problems, key=lambda d: (d.pos.line, d.pos.column))
