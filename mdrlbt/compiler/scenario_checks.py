"""Checks of a tree against the scenario it names, without MuJoCo (``mdrlbt validate``).

The document checks know node types and ports; these know the scenario too: they read its
task.yaml (``mdrlbt.sim.scenario_catalog``, no MuJoCo) and report, each at its place in
the tree file with the valid choices: an unknown scenario (a built-in name, or a path read
from the tree file's folder: ``scenario_task_file``); a scenario node's task, item or
object (and each name of ``SetNearest``'s list) that the scenario does not have; a
``Learn`` node's goal and target; a brain's observation groups and action space;
path-finding nodes beside continuous brains; brains whose buffers cannot fit in memory.
``scenario_checks`` runs them all, with the text checks of the scenario's scene
(``mdrlbt validate`` and ``eval``); ``check_scenario_names`` and
``check_navigation_actions`` also serve training.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path
from typing import Protocol

from mdrlbt.compiler.memory_checks import memory_problems
from mdrlbt.compiler.scenario_needs import brain_shapes, missing_scenario_problem
from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, SourcePos
from mdrlbt.dsl.model import Attribute, NodeDoc, TreeDocument
from mdrlbt.dsl.names import choices_hint
from mdrlbt.sim.node_types import SCENARIO_NODE_TYPES
from mdrlbt.sim.scenario_catalog import (
    GOAL_PREDICATES,
    NameTable,
    find_task_file,
    scenario_names,
    split_names,
    unknown_scenario_hint,
)
from mdrlbt.sim.scene_file import scene_text_problems
from mdrlbt.sim.task_loader import load_task

_NAMED_PORTS = ("task", "item", "object")
_LIST_PORTS = {"objects": "object"}
"""Ports holding comma-separated names, and the kind of each name."""
_SCENARIO_KINDS = {
    node_type.name: tuple(
        p.name for p in node_type.ports if p.name in _NAMED_PORTS or p.name in _LIST_PORTS
    )
    for node_type in SCENARIO_NODE_TYPES
}
LEARN_KIND = "Learn"


class Names(Protocol):
    """The name tables a scenario node may refer to (``NameTable`` or ``TaskRules``)."""

    @property
    def object_names(self) -> tuple[str, ...]: ...

    @property
    def task_names(self) -> tuple[str, ...]: ...

    @property
    def item_names(self) -> tuple[str, ...]: ...


def _choices(names: Names, kind: str) -> tuple[str, ...]:
    if kind == "task":
        return names.task_names
    if kind == "item":
        return names.item_names
    return names.object_names


def _is_reference(value: str) -> bool:
    return value.strip().startswith("{")


def _listed(attribute: Attribute) -> Iterator[tuple[SourcePos, str]]:
    """Each comma-separated name of a list port, at its own column."""
    for offset, name in split_names(attribute.value):
        yield attribute.pos_at(offset), name


def check_scenario_names(doc: TreeDocument, names: Names, scenario: str) -> list[Diagnostic]:
    """A diagnostic for every scenario node port naming nothing of ``scenario``."""
    problems: list[Diagnostic] = []
    for node in doc.walk():
        for port in _SCENARIO_KINDS.get(node.kind, ()):
            attribute = node.attrs.get(port)
            if attribute is None or _is_reference(attribute.value):
                continue
            kind = _LIST_PORTS.get(port, port)
            choices = _choices(names, kind)
            given = (
                list(_listed(attribute))
                if port in _LIST_PORTS
                else [(attribute.pos, attribute.value)]
            )
            for pos, name in given:
                if name in choices:
                    continue
                hint = (
                    choices_hint(name, choices, sort=True)
                    if choices
                    else f"{scenario} has no {kind}s"
                )
                problems.append(
                    Diagnostic(
                        pos,
                        f"{node.kind}: {kind} {name!r} is not in scenario {scenario}",
                        hint,
                        code="scenario-name",
                    )
                )
    return problems


_GOAL_TARGETS = {
    "reach": lambda names: (names.reach_targets, "an object a task reaches"),
    "task": lambda names: (names.task_names, "a task"),
    "hold": lambda names: (names.item_names, "an item"),
}
"""What each goal predicate that takes a target may name, and how a message says it."""


def _goal_problem(node: NodeDoc, names: NameTable) -> Diagnostic | None:
    goal, target = node.attrs.get("goal"), node.attrs.get("target")
    predicate = goal.value if goal is not None else ""
    if predicate == "" or predicate == "complete" or _is_reference(predicate):
        return None
    if predicate not in GOAL_PREDICATES:
        return Diagnostic(
            goal.pos if goal is not None else node.pos,
            f"Learn: unknown goal {predicate!r}",
            choices_hint(predicate, GOAL_PREDICATES, sort=True),
            code="learning-goal",
        )
    aim = target.value if target is not None else ""
    if _is_reference(aim):
        return None
    choices, what = _GOAL_TARGETS[predicate](names)
    if aim in choices:
        return None
    return Diagnostic(
        target.pos if target is not None else node.pos,
        f"Learn: goal {predicate!r} needs {what} of scenario {names.scenario} as its target, "
        f"got {aim!r}",
        choices_hint(aim, choices, sort=True),
        code="learning-goal",
    )


def check_learning_names(doc: TreeDocument, names: NameTable) -> list[Diagnostic]:
    """``Learn`` goals and targets, and the brains' observation groups and action spaces."""
    problems = [
        found
        for node in doc.walk()
        if node.kind == LEARN_KIND and (found := _goal_problem(node, names)) is not None
    ]
    for brain in doc.brains.values():
        groups = brain.settings.get("observations")
        for index, group in enumerate(groups if isinstance(groups, list) else []):
            if isinstance(group, str) and group not in names.observation_groups:
                pos = brain.key_pos.get(f"observations.{index}", brain.key_pos.get("observations"))
                problems.append(
                    Diagnostic(
                        pos or brain.pos,
                        f"brain '{brain.name}': unknown observation group {group!r}",
                        choices_hint(group, names.observation_groups, sort=True),
                        code="brain-observations",
                    )
                )
        actions = brain.settings.get("actions")
        if isinstance(actions, str) and actions not in names.action_spaces:
            problems.append(
                Diagnostic(
                    brain.key_pos.get("actions", brain.pos),
                    f"brain '{brain.name}': unknown action space {actions!r}",
                    choices_hint(actions, names.action_spaces, sort=True),
                    code="brain-actions",
                )
            )
    return problems


NAVIGATING_KINDS = ("MoveTo", "SetNearest")
"""Scenario nodes that find paths on the navigation grid and steer with the move4 actions."""


def check_navigation_actions(doc: TreeDocument) -> list[Diagnostic]:
    """Path-finding nodes steer with the four discrete moves: a tree whose brains act
    continuously (``thrust_turn``) has no navigator for them."""
    continuous = [
        name for name, brain in doc.brains.items() if brain.settings.get("actions") == "thrust_turn"
    ]
    if not continuous:
        return []
    return [
        Diagnostic(
            node.pos,
            f"{node.kind} steers with the move4 actions, but brain '{continuous[0]}' acts in "
            "thrust_turn: the tree's actions are all of one space",
            f"give brain '{continuous[0]}' 'actions: move4', or leave {node.kind} out",
            code="scenario-actions",
        )
        for node in doc.walk()
        if node.kind in NAVIGATING_KINDS
    ]


def scenario_task_file(doc: TreeDocument) -> Path:
    """The task file of the scenario ``doc`` names: a built-in scenario's name, or a path
    read from the tree file's folder (as includes are). ``DiagnosticError`` at the
    ``scenario`` value if it names none or nothing that exists."""
    if doc.scenario is None:
        raise DiagnosticError([missing_scenario(doc, scenario_names())])
    found = find_task_file(doc.scenario, Path(doc.path).parent)
    if found is None:
        raise DiagnosticError([unknown_scenario(doc)])
    return found


def scenario_checks(doc: TreeDocument, task_file: Path | None = None) -> list[Diagnostic]:
    """Every problem of ``doc`` against the scenario it names (or the one of ``task_file``:
    a run directory's copy of a tree names its scenario from the original's folder), in
    file order (scenario and learning nodes in a tree naming none; names the scenario lacks;
    brains whose buffers cannot fit in memory); problems of the scenario's own files are
    reported there."""
    if doc.scenario is None:
        missing = missing_scenario_problem(doc)
        return [] if missing is None else [missing]
    try:
        task = load_task(task_file if task_file is not None else scenario_task_file(doc))
    except DiagnosticError as error:
        return list(error.diagnostics)
    names = NameTable.of(task.config)
    found = check_scenario_names(doc, names, names.scenario) + check_learning_names(doc, names)
    found += check_navigation_actions(doc)
    found += memory_problems(doc, brain_shapes(doc, task.config), n_envs=0)
    in_tree = sorted(found, key=lambda d: (d.pos.file, d.pos.line, d.pos.column))
    return scene_text_problems(task) + in_tree


def missing_scenario(doc: TreeDocument, valid: list[str]) -> Diagnostic:
    return Diagnostic(
        doc.pos,
        "the tree names no scenario to run in",
        "add 'scenario: NAME' at the top (valid: " + ", ".join(valid) + ")",
        code="scenario",
    )


_SCENARIO_VALUE = re.compile(r"""^\s*scenario\s*:\s*|\bscenario\s*=\s*["']""")


def _scenario_pos(doc: TreeDocument) -> SourcePos:
    """Where the scenario's name is written (the document model keeps no position for it)."""
    try:
        lines = Path(doc.path).read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError):
        return doc.pos
    for number, line in enumerate(lines, start=1):
        found = _SCENARIO_VALUE.search(line)
        if found:
            return SourcePos(doc.pos.file, number, found.end() + 1)
    return doc.pos


def unknown_scenario(doc: TreeDocument) -> Diagnostic:
    name = doc.scenario or ""
    return Diagnostic(
        _scenario_pos(doc),
        f"unknown scenario {name!r}",
        unknown_scenario_hint(name, Path(doc.path).parent),
        code="scenario",
    )
