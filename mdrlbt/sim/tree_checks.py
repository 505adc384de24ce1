"""Checks of a tree against the scenario it names: every task, item and object a scenario
node names must exist in that scenario's task.yaml (the compiler knows node types and
ports, not scenarios, so this runs where a world is built: ``mdrlbt eval``, ``render``)."""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path

from mdrlbt.dsl.diagnostics import Diagnostic, SourcePos
from mdrlbt.dsl.model import NodeDoc, TreeDocument
from mdrlbt.sim.node_types import SCENARIO_NODE_TYPES
from mdrlbt.sim.task_loader import did_you_mean
from mdrlbt.sim.task_rules import TaskRules

_NAMED_PORTS = ("task", "item", "object")
_SCENARIO_KINDS = {
    node_type.name: tuple(p.name for p in node_type.ports if p.name in _NAMED_PORTS)
    for node_type in SCENARIO_NODE_TYPES
}


def _nodes(doc: TreeDocument) -> Iterator[NodeDoc]:
    stack = list(reversed(doc.trees.values()))
    while stack:
        node = stack.pop()
        yield node
        stack.extend(reversed(node.children))


def _choices(rules: TaskRules, port: str) -> tuple[str, ...]:
    if port == "task":
        return rules.task_names
    if port == "item":
        return rules.item_names
    return rules.object_names


def check_scenario_names(doc: TreeDocument, rules: TaskRules, scenario: str) -> list[Diagnostic]:
    """A diagnostic for every scenario node port naming nothing of ``scenario``."""
    problems: list[Diagnostic] = []
    for node in _nodes(doc):
        for port in _SCENARIO_KINDS.get(node.kind, ()):
            attribute = node.attrs.get(port)
            if attribute is None or attribute.value.startswith("{"):
                continue
            choices = _choices(rules, port)
            if attribute.value in choices:
                continue
            if choices:
                hint = did_you_mean(attribute.value, choices)
            else:
                hint = f"scenario {scenario} has no {port}s"
            problems.append(
                Diagnostic(
                    attribute.pos,
                    f"{node.kind}: {port} {attribute.value!r} is not in scenario {scenario}",
                    hint,
                    code="scenario-name",
                )
            )
    return problems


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


def unknown_scenario(doc: TreeDocument, valid: list[str]) -> Diagnostic:
    name = doc.scenario or ""
    return Diagnostic(
        _scenario_pos(doc),
        f"unknown scenario {name!r}",
        did_you_mean(name, valid),
        code="scenario",
    )
