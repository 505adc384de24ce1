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
from mdrlbt.dsl.names import choices_hint
from mdrlbt.package_data import scenarios_dir
from mdrlbt.sim.task_config import TaskConfig
from mdrlbt.sim.task_loader import OBSERVATION_GROUPS, load_task

SCENARIOS_DIR = scenarios_dir()
"""The built-in scenarios: the checkout's folder, or an installed wheel's package data."""


@dataclass(frozen=True)
class ActionShape:
    """An action space a brain may name: ``size`` discrete choices, or ``size`` continuous
    values each in ``[-bound, bound]``."""

    discrete: bool
    size: int
    bound: float = 1.0


ACTION_SPACES = {"move4": ActionShape(True, 4), "thrust_turn": ActionShape(False, 2)}
"""What ``World.set_actions`` takes: four discrete moves (forward, backward, turn left, turn
right), or continuous [thrust, turn] in [-1, 1]. Estimates made without the simulator read
it as it is; the run path turns it into the learners' ``ActionSpace`` (``run.scenario``)."""
GOAL_PREDICATES = ("reach", "task", "hold", "complete")
"""Goals of a ``Learn`` node: reach an object (the task that reaches it), finish a task by
name, hold an item, or complete every task the episode requires; an empty goal never holds
(``mdrlbt.run.scenario`` implements them)."""

WAYPOINT_SIZE = 5
"""Values per object of the ``waypoint`` and ``waypoints`` groups (``mdrlbt.sim.waypoints``)."""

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


def is_scenario_path(scenario: str | Path) -> bool:
    """Whether ``scenario`` is a path (it holds a ``/`` or starts with ``.``) rather than the
    name of a built-in scenario: a folder ``./fire_rescue_1/`` in the working directory never
    stands in for the built-in ``fire_rescue_1``."""
    text = str(scenario)
    return "/" in text or text.startswith(".")


def find_task_file(scenario: str | Path, base: str | Path | None = None) -> Path | None:
    """The task.yaml of a built-in scenario's name (``fire_rescue_1``), or of a path to a
    scenario folder or a task file; a relative path is read from ``base`` (the folder of
    the tree file naming it), or from the working directory without one."""
    if not is_scenario_path(scenario):
        named = SCENARIOS_DIR / str(scenario) / "task.yaml"
        return named if named.is_file() else None
    given = Path(scenario)
    if base is not None and not given.is_absolute():
        given = Path(base) / given
    # anything but a folder is the task file itself, and a folder's task.yaml whatever it is:
    # reading it says what is wrong with it (a device, a folder) at its own name
    if given.exists() and not given.is_dir():
        return given
    if (given / "task.yaml").exists():
        return given / "task.yaml"
    return None


def unknown_scenario_hint(scenario: str | Path, base: str | Path | None = None) -> str:
    """What a user who named a scenario that is not there should know."""
    if not is_scenario_path(scenario):
        return choices_hint(str(scenario), scenario_names(), sort=True)
    given = Path(scenario)
    where = Path(base) / given if base is not None and not given.is_absolute() else given
    return (
        f"no folder with a task.yaml (nor a task file) at {where}; a relative path is read "
        "from the tree file's folder; built-in scenarios: " + ", ".join(scenario_names())
    )


def task_path(scenario: str | Path, base: str | Path | None = None) -> Path:
    """``find_task_file``, or ``DiagnosticError`` listing the valid scenario names."""
    found = find_task_file(scenario, base)
    if found is not None:
        return found
    raise DiagnosticError(
        [
            Diagnostic(
                SourcePos(str(scenario), 1, 1),
                f"unknown scenario {str(scenario)!r}",
                unknown_scenario_hint(scenario, base),
                code="scenario",
            )
        ]
    )


def group_sizes(ray_width: int, items: int, tasks: int, objects: int) -> dict[str, int]:
    """The size of each observation group (``mdrlbt.sim.observations`` lists their contents)."""
    return {
        "rays": ray_width,
        "self": 7 + items,
        "target": 4,
        "tasks": 2 * tasks,
        "targets": 4 * objects,
        "waypoint": WAYPOINT_SIZE,
        "waypoints": WAYPOINT_SIZE * objects,
    }


def task_group_sizes(config: TaskConfig) -> dict[str, int]:
    """``group_sizes`` of a scenario from its task file alone (``mdrlbt validate``): a fan
    of ``2 * rays_per_direction + 1`` rays, as ``rays.ray_offsets`` casts."""
    rays = config.rays
    width = (2 * rays.rays_per_direction + 1) * (len(rays.detectable_tags) + 2)
    return group_sizes(width, len(config.item_names()), len(config.tasks), len(config.objects))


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
    action_spaces: tuple[str, ...] = tuple(ACTION_SPACES)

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


def name_table(task_file: Path) -> NameTable:
    """The names of the scenario of ``task_file``; ``DiagnosticError`` if it is bad."""
    return NameTable.of(load_task(task_file).config)
