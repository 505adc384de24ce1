"""Load a scenario's ``task.yaml`` safely into ``TaskConfig``, with file:line:col diagnostics.

The YAML is parsed by ruamel's round-trip loader, which builds only plain mappings,
sequences and scalars and keeps every key's and value's position; explicit tags
(``!!python/...`` or any other) are refused, so nothing read from the file can run code.
Every problem found is reported at once, each at its place in the user's file.
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import MarkedYAMLError

from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, SourcePos
from mdrlbt.sim.task_config import TaskConfig

OBSERVATION_GROUPS = ("rays", "self", "target", "tasks", "targets")
WALL_TAG = "wall"

Loc = tuple[str | int, ...]


@dataclass(frozen=True)
class LoadedTask:
    """A validated task file and the positions of its keys and values."""

    config: TaskConfig
    path: Path
    tree: Any

    @property
    def directory(self) -> Path:
        return self.path.parent

    def pos(self, loc: Loc, *, key: bool = False) -> SourcePos:
        return position_of(self.tree, loc, str(self.path), key=key)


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


def _dotted(loc: Loc) -> str:
    return ".".join(str(p) for p in loc) if loc else "<top level>"


def _tag_problems(node: Any, loc: Loc, file: str, tree: Any) -> list[Diagnostic]:
    found: list[Diagnostic] = []
    tag = getattr(getattr(node, "tag", None), "value", None)
    if tag is not None:
        tag = tag.replace("tag:yaml.org,2002:", "!!")
        found.append(
            Diagnostic(
                position_of(tree, loc, file),
                f"{_dotted(loc)}: YAML tag {tag!r} is not allowed",
                "write plain values: task files hold mappings, lists, numbers and strings",
                code="task-yaml-tag",
            )
        )
    if isinstance(node, dict):
        for child_key, child in node.items():
            found += _tag_problems(child, (*loc, child_key), file, tree)
    elif isinstance(node, list):
        for index, child in enumerate(node):
            found += _tag_problems(child, (*loc, index), file, tree)
    return found


def _model_in(annotation: Any) -> type[BaseModel] | None:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for argument in getattr(annotation, "__args__", ()):
        found = _model_in(argument)
        if found is not None:
            return found
    return None


def _field_names(loc: Loc) -> list[str]:
    """Valid keys of the part of ``TaskConfig`` at ``loc`` (for unknown-key hints)."""
    current: type[BaseModel] = TaskConfig
    for part in loc:
        field = current.model_fields.get(str(part))
        if field is None:
            continue  # an object's or task's own name inside a mapping of them
        found = _model_in(field.annotation)
        if found is None:
            return []
        current = found
    return list(current.model_fields)


def _validation_diagnostics(
    error: ValidationError, loaded_tree: Any, file: str
) -> list[Diagnostic]:
    found = []
    for problem in error.errors():
        loc = tuple(p for p in problem["loc"] if not str(p).startswith("function-"))
        kind = problem["type"]
        if kind == "extra_forbidden":
            where = loc[:-1]
            valid = _field_names(where)
            message = f"unknown key {loc[-1]!r} in {_dotted(where)}"
            hint = did_you_mean(str(loc[-1]), valid)
            pos = position_of(loaded_tree, loc, file, key=True)
        elif kind == "missing":
            message = f"missing key {loc[-1]!r} in {_dotted(loc[:-1])}"
            hint = ""
            pos = position_of(loaded_tree, loc[:-1], file)
        else:
            message = f"{_dotted(loc)}: {problem['msg'].removeprefix('Value error, ')}"
            hint = ""
            pos = position_of(loaded_tree, loc, file)
        found.append(Diagnostic(pos, message, hint, code=f"task-{kind}"))
    return sorted(found, key=lambda d: (d.pos.line, d.pos.column))


def _reference_diagnostics(loaded: LoadedTask) -> list[Diagnostic]:
    """Names that must refer to something: tasks' objects, items' fits, ray tags, groups."""
    config, found = loaded.config, []
    objects = list(config.objects)

    def bad(loc: Loc, message: str, hint: str) -> None:
        found.append(Diagnostic(loaded.pos(loc), message, hint, code="task-reference"))

    for name, task in config.tasks.items():
        if task.reach not in config.objects:
            bad(
                ("tasks", name, "reach"),
                f"tasks.{name}.reach: unknown object {task.reach!r}",
                did_you_mean(task.reach, objects),
            )
        elif task.needs_item and not any(
            task.reach in spec.fits for spec in config.objects.values() if spec.item
        ):
            bad(
                ("tasks", name, "needs_item"),
                f"tasks.{name} needs an item but no item fits {task.reach!r}",
                f"add {task.reach!r} to the fits of an item object",
            )
    for name, spec in config.objects.items():
        for index, target in enumerate(spec.fits):
            if target not in config.objects:
                bad(
                    ("objects", name, "fits", index),
                    f"objects.{name}.fits: unknown object {target!r}",
                    did_you_mean(target, objects),
                )
        if spec.fits and not spec.item:
            bad(
                ("objects", name, "fits"),
                f"objects.{name} has fits but is not an item",
                "add 'item: true' or remove 'fits'",
            )
    tags = {spec.tag for spec in config.objects.values()} | {WALL_TAG}
    for index, tag in enumerate(config.rays.detectable_tags):
        if tag not in tags:
            bad(
                ("rays", "detectable_tags", index),
                f"rays.detectable_tags: no object has tag {tag!r}",
                did_you_mean(tag, sorted(tags)),
            )
    for index, group in enumerate(config.gym.observations):
        if group not in OBSERVATION_GROUPS:
            bad(
                ("gym", "observations", index),
                f"gym.observations: unknown observation group {group!r}",
                did_you_mean(group, OBSERVATION_GROUPS),
            )
    return found


def load_task(path: str | Path) -> LoadedTask:
    """Read and validate a task file; raise ``DiagnosticError`` with every problem found."""
    path = Path(path)
    file = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        reason = getattr(error, "strerror", None) or str(error)
        raise DiagnosticError(
            [Diagnostic(SourcePos(file, 1, 1), f"cannot read task file: {reason}", code="task-io")]
        ) from None
    try:
        tree = YAML(typ="rt").load(text)
    except MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        problem = (error.problem or error.context or "invalid YAML").strip()
        raise DiagnosticError(
            [Diagnostic(SourcePos(file, line, column), f"invalid YAML: {problem}", code="yaml")]
        ) from None
    if not isinstance(tree, CommentedMap):
        raise DiagnosticError(
            [
                Diagnostic(
                    SourcePos(file, 1, 1),
                    "a task file must be a mapping of keys to values",
                    "start with 'scenario: <name>'",
                    code="task-shape",
                )
            ]
        )
    tag_problems = _tag_problems(tree, (), file, tree)
    if tag_problems:
        raise DiagnosticError(tag_problems)
    try:
        config = TaskConfig.model_validate(tree)
    except ValidationError as error:
        raise DiagnosticError(_validation_diagnostics(error, tree, file)) from None
    loaded = LoadedTask(config, path, tree)
    problems = _reference_diagnostics(loaded)
    if problems:
        raise DiagnosticError(problems)
    return loaded
