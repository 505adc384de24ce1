"""The scenarios on disk and the names each one defines, without MuJoCo.

``mdrlbt validate`` checks a tree against its scenario in well under a second, so the lookup
of a scenario's ``task.yaml`` and the tables of names a tree may use (objects, tasks, items,
goal targets, observation groups, action spaces) live here, apart from the simulator: this
module reads the task file (ruamel + pydantic) and imports neither mujoco nor torch.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, SourcePos
from mdrlbt.sim.task_config import TaskConfig
from mdrlbt.sim.task_loader import OBSERVATION_GROUPS, load_task

SCENARIOS_DIR = Path(__file__).resolve().parents[2] / "scenarios"
ACTION_SPACES = ("move4", "thrust_turn")
"""What ``World.set_actions`` takes: four discrete moves (forward, backward, turn left, turn
right), or continuous [thrust, turn] in [-1, 1]."""
GOAL_PREDICATES = ("reach", "task", "hold", "complete")
"""Goals of a ``Learn`` node: reach an object (the task that reaches it), finish a task by
name, hold an item, or complete every task the episode requires; an empty goal never holds
(the learning layer's ``training.sim_binding`` implements them)."""

NAME_SEPARATOR = ","
"""Between the names of a list port (``SetNearest``'s ``objects``)."""


def split_names(text: str) -> list[tuple[int, str]]:
    """``(offset, name)`` of each comma-separated name of ``text``, spaces trimmed."""
    found, start = [], 0
    for part in text.split(NAME_SEPARATOR):
        found.append((start + len(part) - len(part.lstrip()), part.strip()))
        start += len(part) + len(NAME_SEPARATOR)
    return found


def scenario_names() -> list[str]:
    return sorted(p.parent.name for p in SCENARIOS_DIR.glob("*/task.yaml"))


def find_task_file(scenario: str | Path) -> Path | None:
    """The task.yaml of a scenario name (``fire_rescue_1``), a folder or a task file."""
    given = Path(scenario)
    if given.is_file():
        return given
    if (given / "task.yaml").is_file():
        return given / "task.yaml"
    named = SCENARIOS_DIR / str(scenario) / "task.yaml"
    return named if named.is_file() else None


def task_path(scenario: str | Path) -> Path:
    """``find_task_file``, or ``DiagnosticError`` listing the valid scenario names."""
    found = find_task_file(scenario)
    if found is not None:
        return found
    raise DiagnosticError(
        [
            Diagnostic(
                SourcePos(str(scenario), 1, 1),
                f"unknown scenario {str(scenario)!r}",
                "valid: " + ", ".join(scenario_names()),
                code="scenario",
            )
        ]
    )


@dataclass(frozen=True)
class NameTable:
    """Every name a tree may give for one scenario, in task.yaml order."""

    scenario: str
    object_names: tuple[str, ...]
    task_names: tuple[str, ...]
    item_names: tuple[str, ...]
    reach_targets: tuple[str, ...]
    """Objects some task reaches: the targets of a ``reach`` goal."""
    observation_groups: tuple[str, ...] = OBSERVATION_GROUPS
    action_spaces: tuple[str, ...] = ACTION_SPACES

    @classmethod
    def of(cls, config: TaskConfig) -> NameTable:
        reached = {task.reach for task in config.tasks.values()}
        return cls(
            scenario=config.scenario,
            object_names=tuple(config.objects),
            task_names=tuple(config.tasks),
            item_names=tuple(config.item_names()),
            reach_targets=tuple(name for name in config.objects if name in reached),
        )


def name_table(scenario: str | Path) -> NameTable:
    """The names of a scenario; ``DiagnosticError`` if it is unknown or its task file is bad."""
    return NameTable.of(load_task(task_path(scenario)).config)
