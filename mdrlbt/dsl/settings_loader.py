"""Load a YAML settings file (a scenario's ``task.yaml``, an experiment table) safely into a
pydantic model, with every problem at file:line:col.

The YAML is parsed by ruamel's round-trip loader, which builds only plain mappings,
sequences and scalars and keeps every key's and value's position; explicit tags
(``!!python/...`` or any other) are refused, so nothing read from the file can run code.
Schema problems are all reported at once, each at its place in the user's file.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import YAMLError
from ruamel.yaml.events import AliasEvent
from ruamel.yaml.reader import ReaderError

from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, SourcePos
from mdrlbt.dsl.names import choices_hint
from mdrlbt.dsl.source import FileKind, SourceText, read_source
from mdrlbt.dsl.yaml_parse import c_events, has_c_parser, pure_events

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


def load_settings_file(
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


def _yaml_problem(file: str, source: SourceText, error: YAMLError) -> Diagnostic:
    """A parse error at its place: a marked error's mark, a reader error's offset."""
    mark = getattr(error, "problem_mark", None) or getattr(error, "context_mark", None)
    if mark is not None:
        pos = SourcePos(file, mark.line + 1, mark.column + 1)
    else:
        pos = source.pos_at(int(getattr(error, "position", 0) or 0))
    if isinstance(error, ReaderError):
        problem = f"character U+{error.character:04X} is not allowed"
    else:
        problem = getattr(error, "problem", None) or getattr(error, "context", None) or ""
        problem = str(problem).strip() or "invalid YAML"
    return Diagnostic(pos, f"invalid YAML: {problem}", code="yaml")


def _alias_problem(file: str, text: str, kind: YamlFileKind) -> Diagnostic | None:
    """The first alias (``*name``): refused, as in tree files, so that no alias bomb can
    make a few lines expand into gigabytes."""
    events = c_events(text) if has_c_parser() else pure_events(text)
    for event in events:
        if isinstance(event, AliasEvent):
            mark = event.start_mark
            return Diagnostic(
                SourcePos(file, mark.line + 1, mark.column + 1),
                "YAML aliases (*name) are not allowed",
                f"write the value out in full: {kind.name} files hold plain values",
                f"{kind.name}-yaml-alias",
            )
    return None


def _read_mapping(path: Path, kind: YamlFileKind) -> CommentedMap:
    file = str(path)
    files = FileKind(f"a {kind.name} file", f"{kind.name} files", ".yaml", "a .yaml file")
    source = read_source(file, files)
    try:
        root = YAML(typ="rt").load(source.text)  # aliases stay shared references here
        alias = _alias_problem(file, source.text, kind)
    except YAMLError as error:
        raise DiagnosticError([_yaml_problem(file, source, error)]) from None
    except RecursionError:
        message = "invalid YAML: nested too deeply"
        raise DiagnosticError([Diagnostic(SourcePos(file, 1, 1), message, code="yaml")]) from None
    if alias is not None:
        raise DiagnosticError([alias])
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
            hint = choices_hint(str(loc[-1]), kind.valid_keys(where), sort=True)
            pos = position_of(root, loc, file, key=True)
        elif error_type == "missing":
            message = f"missing key {loc[-1]!r} in {dotted(loc[:-1])}"
            hint, pos = "", position_of(root, loc[:-1], file)
        else:
            message = f"{dotted(loc)}: {problem['msg'].removeprefix('Value error, ')}"
            hint, pos = "", position_of(root, loc, file)
        found.append(Diagnostic(pos, message, hint, f"{kind.name}-{error_type}"))
    return found
