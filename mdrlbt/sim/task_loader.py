"""Load a scenario's ``task.yaml`` safely into ``TaskConfig``, with file:line:col diagnostics.

Parsing, tag refusal and schema diagnostics are those of
:func:`mdrlbt.dsl.settings_loader.load_settings_file`;
this module adds the task's own reference checks. Every problem found is reported at once,
each at its place in the user's file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, SourcePos
from mdrlbt.dsl.names import choices_hint
from mdrlbt.dsl.settings_loader import (
    Loc,
    YamlFileKind,
    load_settings_file,
    position_of,
)
from mdrlbt.sim.task_config import TaskConfig

OBSERVATION_GROUPS = ("rays", "self", "target", "tasks", "targets", "waypoint", "waypoints")
WALL_TAG = "wall"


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
                choices_hint(task.reach, objects, sort=True),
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
                    choices_hint(target, objects, sort=True),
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
                choices_hint(tag, tags, sort=True),
            )
    for index, group in enumerate(config.gym.observations):
        if group not in OBSERVATION_GROUPS:
            bad(
                ("gym", "observations", index),
                f"gym.observations: unknown observation group {group!r}",
                choices_hint(group, OBSERVATION_GROUPS, sort=True),
            )
    return found


def _placement_diagnostics(loaded: LoadedTask) -> list[Diagnostic]:
    """Every randomly placed footprint (the agent's and each random object's) must fit in
    the placement region, or no position can ever be drawn for it."""
    config, found = loaded.config, []
    footprints = [("the agent", config.agent.radius)] + [
        (f"object {name!r}", spec.radius)
        for name, spec in config.objects.items()
        if spec.placement == "random"
    ]
    placement = config.placement
    diagonal = math.dist((placement.x[0], placement.y[0]), (placement.x[1], placement.y[1]))
    if len(footprints) > 1 and placement.min_agent_distance >= diagonal:
        found.append(
            Diagnostic(
                loaded.pos(("placement", "min_agent_distance")),
                f"placement.min_agent_distance: {placement.min_agent_distance:g} m is as far as "
                f"the region reaches ({diagonal:.3g} m corner to corner): no object can be "
                "placed that far from the agent",
                "lower min_agent_distance or widen the placement region",
                code="placement-room",
            )
        )
    widest_name, widest = max(footprints, key=lambda item: item[1])
    for axis in ("x", "y"):
        low, high = getattr(config.placement, axis)
        if high - low > 2 * widest:
            continue
        found.append(
            Diagnostic(
                loaded.pos(("placement", axis)),
                f"placement.{axis}: the region [{low:g}, {high:g}] has no room for {widest_name} "
                f"(radius {widest:g} m needs more than {2 * widest:g} m)",
                "widen the placement region or make the footprints smaller",
                code="placement-room",
            )
        )
    return found


TASK_FILE = YamlFileKind(
    "task",
    shape_hint="start with 'scenario: <name>'",
    tag_hint="write plain values: task files hold mappings, lists, numbers and strings",
    valid_keys=_field_names,
)


def load_task(path: str | Path) -> LoadedTask:
    """Read and validate a task file; raise ``DiagnosticError`` with every problem found."""
    path = Path(path)
    config, tree = load_settings_file(path, TaskConfig, TASK_FILE)
    loaded = LoadedTask(config, path, tree)
    problems = _reference_diagnostics(loaded) + _placement_diagnostics(loaded)
    if problems:
        raise DiagnosticError(problems)
    return loaded
