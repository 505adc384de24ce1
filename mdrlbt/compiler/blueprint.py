"""Blueprint: a checked document turned into flat build plans, so that making a tree instance
is a loop over prepared records (no parsing, no validation, no recursion).

``nodes`` lists one :class:`NodePlan` per node in post-order (children before parents), with
every SubTree expanded, each with the place in the tree file it was written at; ``scopes``
lists the blackboards to create (index 0 is the root; a SubTree adds one, with its
remappings). Port values are converted and scripts parsed here,
once; ``instantiate`` only binds ``{key}`` ports and script names to the new blackboards.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from mdrlbt.bt.blackboard import Blackboard
from mdrlbt.bt.conditions import ConditionScripts
from mdrlbt.bt.error_origin import reporting_origin
from mdrlbt.bt.ports import Constant, EntryInput, EntryOutput, PortHandle
from mdrlbt.bt.script import Script
from mdrlbt.bt.script_ports import BoundScript
from mdrlbt.bt.tree import Clock, Tree, ensure_stack_for_depth
from mdrlbt.dsl.diagnostics import SourcePos

CONSTANT, INPUT, OUTPUT = 0, 1, 2


@dataclass(frozen=True, slots=True)
class PortPlan:
    name: str
    mode: int  # CONSTANT, INPUT or OUTPUT
    constant: Constant | None = None
    key: str = ""
    value_type: type = object


@dataclass(frozen=True, slots=True)
class ScopePlan:
    parent: int  # index into Blueprint.scopes; -1 for the root blackboard
    autoremap: bool = False
    remaps: tuple[tuple[str, str], ...] = ()  # (key in the subtree, key in the parent)
    literals: tuple[tuple[str, str], ...] = ()  # (key in the subtree, text)


@dataclass(frozen=True, slots=True)
class NodePlan:
    node_class: type
    name: str
    kind: str
    scope: int
    ports: tuple[PortPlan, ...]
    child_count: int
    pos: SourcePos
    """Where the node is written in the tree file (inside the subtree's own tree for the
    nodes of an expanded SubTree)."""
    conditions: tuple[tuple[str, Script], ...] = ()


@dataclass(frozen=True)
class Blueprint:
    """A compiled tree: call :meth:`instantiate` for each copy of the world."""

    name: str
    nodes: tuple[NodePlan, ...]
    scopes: tuple[ScopePlan, ...]
    depth: int
    brains: dict[str, Any]
    parkable: tuple[int, ...] = ()
    """The nodes (indices into ``nodes``) that may park their tree: leaves that ``can_park``,
    with no condition scripts on them or above them, below nodes that all ``passes_running``
    (:func:`parkable_leaves`)."""

    def instantiate(
        self,
        blackboard: Blackboard | None = None,
        context: Any = None,
        clock: Clock | None = None,
        *,
        report_origins: bool = False,
    ) -> Tree:
        """A fresh tree instance. ``blackboard`` becomes its root blackboard (a new one if
        None), ``context`` is reachable from every node as ``node.tree.context``, ``clock``
        returns seconds (default ``time.monotonic``). With ``report_origins`` a runtime error
        names the node that raised it (``mdrlbt.bt.error_origin``; ``tree.nodes[i]`` is
        built from ``nodes[i]``, which says where it is written)."""
        root_blackboard = blackboard if blackboard is not None else Blackboard()
        tree = Tree(root_blackboard, context, clock, self.name)
        blackboards = _make_blackboards(self.scopes, root_blackboard)
        stack: list[Any] = []
        nodes: list[Any] = []
        for plan in self.nodes:
            scope = blackboards[plan.scope]
            ports: dict[str, PortHandle] = {}
            for port in plan.ports:
                if port.mode == CONSTANT:
                    ports[port.name] = port.constant  # type: ignore[assignment]
                elif port.mode == INPUT:
                    ports[port.name] = EntryInput(scope.entry(port.key), port.value_type, port.name)
                else:
                    ports[port.name] = EntryOutput(scope.entry(port.key))
            if plan.child_count:
                children = stack[-plan.child_count :]
                del stack[-plan.child_count :]
            else:
                children = []
            node_class = reporting_origin(plan.node_class) if report_origins else plan.node_class
            node = node_class(plan.name, plan.kind, tree, scope, ports, children)
            if plan.conditions:
                label = node.label
                node.conditions = ConditionScripts(
                    {
                        attribute: BoundScript(script.bind(scope), f"{label} {attribute}")
                        for attribute, script in plan.conditions
                    }
                )
            stack.append(node)
            nodes.append(node)
        for index in self.parkable:
            nodes[index].may_park = True
        tree.root = stack[-1]
        tree.nodes = nodes
        tree.depth = self.depth
        ensure_stack_for_depth(self.depth)
        return tree

    def instantiate_many(
        self, count: int, context_of: Callable[[int], Any] | None = None, clock: Clock | None = None
    ) -> list[Tree]:
        """``count`` instances, instance ``i`` with context ``context_of(i)``."""
        return [
            self.instantiate(context=None if context_of is None else context_of(i), clock=clock)
            for i in range(count)
        ]


def parkable_leaves(plans: tuple[NodePlan, ...]) -> tuple[int, ...]:
    """The leaves of the post-ordered ``plans`` that may park their tree (``Tree.park``)."""
    parent = [-1] * len(plans)
    stack: list[int] = []
    for index, plan in enumerate(plans):
        if plan.child_count:
            for child in stack[-plan.child_count :]:
                parent[child] = index
            del stack[-plan.child_count :]
        stack.append(index)

    def passes(index: int) -> bool:
        plan = plans[index]
        return plan.node_class.passes_running and not plan.conditions

    parkable = []
    for index, plan in enumerate(plans):
        if plan.child_count or not plan.node_class.can_park or plan.conditions:
            continue
        above = parent[index]
        while above >= 0 and passes(above):
            above = parent[above]
        if above < 0:
            parkable.append(index)
    return tuple(parkable)


def _make_blackboards(scopes: tuple[ScopePlan, ...], root: Blackboard) -> list[Blackboard]:
    made: list[Blackboard] = []
    for scope in scopes:
        if scope.parent < 0:
            made.append(root)
            continue
        parent = made[scope.parent]
        child = Blackboard(parent, autoremap=scope.autoremap)
        for key, parent_key in scope.remaps:
            child.remap(key, parent.entry(parent_key))
        for key, text in scope.literals:
            child.entry(key).write(text)
        made.append(child)
    return made
