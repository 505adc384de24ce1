"""Load a YAML settings file (a scenario's ``task.yaml``, an experiment table) safely into a
pydantic model, with every problem at file:line:col.

The YAML is parsed by ruamel's round-trip loader, which builds only plain mappings,
sequences and scalars and keeps every key's and value's position; explicit tags
(``!!python/...`` or any other) are refused, so nothing read from the file can run code.
Schema problems are all reported at once, each at its place in the user's file.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import MarkedYAMLError

from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, SourcePos

Loc = tuple[str | int, ...]
Model = TypeVar("Model", bound=BaseModel)


@dataclass(frozen=True)
class YamlFileKind:
    """How one kind of file is named in messages and diagnostic codes (``task`` gives
    "cannot read task file" and ``task-io``), with its hints."""

    name: str
    shape_hint: str
    """Given when the file is not a mapping: how such a file starts."""
    tag_hint: str
    valid_keys: Callable[[Loc], list[str]]
    """The keys allowed at a place, for unknown-key hints."""


def did_you_mean(name: str, choices: Sequence[str]) -> str:
    close = difflib.get_close_matches(name, list(choices), n=1, cutoff=0.6)
    listed = ", ".join(sorted(choices))
    return f"did you mean {close[0]!r}? valid: {listed}" if close else f"valid: {listed}"


def position_of(tree: Any, loc: Loc, file: str, *, key: bool = False) -> SourcePos:
    """The position of the value at ``loc`` (or of its key), or of the deepest node found."""
    node, line, column = tree, 0, 0
    for step, part in enumerate(loc):
        is_last = step == len(loc) - 1
        if isinstance(node, CommentedMap) and part in node:
            line, column = node.lc.key(part) if (key and is_last) else node.lc.value(part)
            node = node[part]
        elif isinstance(node, CommentedSeq) and isinstance(part, int) and part < len(node):
            line, column = node.lc.item(part)
            node = node[part]
        else:
            if hasattr(node, "lc") and step == 0:
                line, column = node.lc.line, node.lc.col
            break
    return SourcePos(file, line + 1, column + 1)


def dotted(loc: Loc) -> str:
    return ".".join(str(part) for part in loc) if loc else "<top level>"


def by_place(problems: list[Diagnostic]) -> list[Diagnostic]:
    return sorted(problems, key=lambda d: (d.pos.line, d.pos.column))


def load_yaml_model(
    path: Path, model: type[Model], kind: YamlFileKind
) -> tuple[Model, CommentedMap]:
    """Read, parse and validate ``path``: the model and the parsed tree (for positions).
    Raises ``DiagnosticError``: for an unreadable file, invalid YAML or a file that is not
    a mapping (one diagnostic), for tags (all of them), or for schema problems (all of
    them, in file order)."""
    root = _read_mapping(path, kind)
    file = str(path)
    problems = _tag_problems(root, (), file, root, kind)
    if problems:
        raise DiagnosticError(problems)
    try:
        return model.model_validate(root), root
    except ValidationError as error:
        raise DiagnosticError(by_place(_schema_problems(error, root, file, kind))) from None


def _read_mapping(path: Path, kind: YamlFileKind) -> CommentedMap:
    file = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        reason = getattr(error, "strerror", None) or str(error)
        message = f"cannot read {kind.name} file: {reason}"
        raise DiagnosticError(
            [Diagnostic(SourcePos(file, 1, 1), message, code=f"{kind.name}-io")]
        ) from None
    try:
        root = YAML(typ="rt").load(text)
    except MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        problem = (error.problem or error.context or "invalid YAML").strip()
        raise DiagnosticError(
            [Diagnostic(SourcePos(file, line, column), f"invalid YAML: {problem}", code="yaml")]
        ) from None
    if not isinstance(root, CommentedMap):
        message = f"a {kind.name} file must be a mapping of keys to values"
        raise DiagnosticError(
            [Diagnostic(SourcePos(file, 1, 1), message, kind.shape_hint, f"{kind.name}-shape")]
        )
    return root


def _tag_problems(
    node: Any, loc: Loc, file: str, root: Any, kind: YamlFileKind
) -> list[Diagnostic]:
    found: list[Diagnostic] = []
    tag = getattr(getattr(node, "tag", None), "value", None)
    if tag is not None:
        tag = tag.replace("tag:yaml.org,2002:", "!!")
        found.append(
            Diagnostic(
                position_of(root, loc, file),
                f"{dotted(loc)}: YAML tag {tag!r} is not allowed",
                kind.tag_hint,
                f"{kind.name}-yaml-tag",
            )
        )
    if isinstance(node, dict):
        for part, child in node.items():
            found += _tag_problems(child, (*loc, part), file, root, kind)
    elif isinstance(node, list):
        for index, child in enumerate(node):
            found += _tag_problems(child, (*loc, index), file, root, kind)
    return found


def _schema_problems(
    error: ValidationError, root: Any, file: str, kind: YamlFileKind
) -> list[Diagnostic]:
    found = []
    for problem in error.errors():
        loc = tuple(part for part in problem["loc"] if not str(part).startswith("function-"))
        error_type = problem["type"]
        if error_type == "extra_forbidden":
            where = loc[:-1]
            message = f"unknown key {loc[-1]!r} in {dotted(where)}"
            hint = did_you_mean(str(loc[-1]), kind.valid_keys(where))
            pos = position_of(root, loc, file, key=True)
        elif error_type == "missing":
            message = f"missing key {loc[-1]!r} in {dotted(loc[:-1])}"
            hint, pos = "", position_of(root, loc[:-1], file)
        else:
            message = f"{dotted(loc)}: {problem['msg'].removeprefix('Value error, ')}"
            hint, pos = "", position_of(root, loc, file)
        found.append(Diagnostic(pos, message, hint, f"{kind.name}-{error_type}"))
    return found
