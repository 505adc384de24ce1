"""Ticks per second of one 10-node tree in mdrlbt and in py_trees 2.6, in the same run.

The tree (both libraries, same shape and the same leaf pattern):

    Fallback root
      Sequence guard      Condition(c1: S,F)   Action(a1: R,S)     Action(a2: S)
      Sequence work       Condition(c2: F,S)   Action(a3: R,R,S)   Action(a4: F,S)
      Action fallback_leaf (S)

Leaves cycle through their pattern, one entry per tick, so every tick visits a different mix
of RUNNING, SUCCESS and FAILURE paths. Rounds alternate between the two libraries; the
medians are printed with their ratio. py_trees is ticked with ``root.tick_once()`` (no
``BehaviourTree`` wrapper, no visitors), its fastest path. Also times
``Blueprint.instantiate()`` for 1000 instances.

Run: ``python bench/bench_tick.py [--ticks N] [--rounds R]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import py_trees

from mdrlbt.bt import ActionNode, ConditionNode, Status
from mdrlbt.bt.registry import Category, NodeType, PortSpec
from mdrlbt.bt.status import FAILURE, RUNNING, SUCCESS
from mdrlbt.compiler import compile_tree
from mdrlbt.testing import document, node, scripted_registry

PATTERNS = {
    "c1": "S,F",
    "a1": "R,S",
    "a2": "S",
    "c2": "F,S",
    "a3": "R,R,S",
    "a4": "F,S",
    "fallback_leaf": "S",
}
_OURS = {"S": SUCCESS, "F": FAILURE, "R": RUNNING}
_THEIRS = {
    "S": py_trees.common.Status.SUCCESS,
    "F": py_trees.common.Status.FAILURE,
    "R": py_trees.common.Status.RUNNING,
}


class CyclingAction(ActionNode):
    """Returns its pattern's statuses in turn (what a user's leaf would look like)."""

    __slots__ = ("_pattern", "_index")

    def setup(self) -> None:
        self._pattern = [_OURS[c] for c in self.get_input("pattern").split(",")]
        self._index = 0

    def tick(self) -> Status:
        pattern = self._pattern
        status = pattern[self._index % len(pattern)]
        self._index += 1
        return status


class CyclingCondition(CyclingAction, ConditionNode):
    __slots__ = ()


class PyTreesCycling(py_trees.behaviour.Behaviour):
    def __init__(self, name: str, pattern: str) -> None:
        super().__init__(name)
        self._pattern = [_THEIRS[c] for c in pattern.split(",")]
        self._index = 0

    def update(self) -> py_trees.common.Status:
        status = self._pattern[self._index % len(self._pattern)]
        self._index += 1
        return status


def our_blueprint():  # noqa: ANN201
    registry = scripted_registry()
    pattern_port = (PortSpec("pattern", str),)
    registry.add(NodeType("CyclingAction", Category.ACTION, pattern_port, factory=CyclingAction))
    registry.add(
        NodeType("CyclingCondition", Category.CONDITION, pattern_port, factory=CyclingCondition)
    )

    def leaf(name: str) -> object:
        kind = "CyclingCondition" if name.startswith("c") else "CyclingAction"
        return node(kind, name=name, pattern=PATTERNS[name])

    root = node(
        "Fallback",
        node("Sequence", leaf("c1"), leaf("a1"), leaf("a2"), name="guard"),
        node("Sequence", leaf("c2"), leaf("a3"), leaf("a4"), name="work"),
        leaf("fallback_leaf"),
        name="root",
    )
    return compile_tree(document(root), registry)


def their_tree() -> py_trees.behaviour.Behaviour:
    def leaf(name: str) -> PyTreesCycling:
        return PyTreesCycling(name, PATTERNS[name])

    guard = py_trees.composites.Sequence("guard", memory=True)
    guard.add_children([leaf("c1"), leaf("a1"), leaf("a2")])
    work = py_trees.composites.Sequence("work", memory=True)
    work.add_children([leaf("c2"), leaf("a3"), leaf("a4")])
    root = py_trees.composites.Selector("root", memory=True)
    root.add_children([guard, work, leaf("fallback_leaf")])
    return root


def ticks_per_second(tick, ticks: int) -> float:  # noqa: ANN001
    start = time.perf_counter()
    for _ in range(ticks):
        tick()
    return ticks / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ticks", type=int, default=20000)
    parser.add_argument("--rounds", type=int, default=7)
    args = parser.parse_args()

    blueprint = our_blueprint()
    ours = blueprint.instantiate()
    theirs = their_tree()
    theirs.setup_with_descendants()
    ours_rates: list[float] = []
    theirs_rates: list[float] = []
    build_times: list[float] = []
    for _ in range(args.rounds):
        ours_rates.append(ticks_per_second(ours.tick_once, args.ticks))
        theirs_rates.append(ticks_per_second(theirs.tick_once, args.ticks // 10))
        start = time.perf_counter()
        blueprint.instantiate_many(1000)
        build_times.append(time.perf_counter() - start)
    ours_median = statistics.median(ours_rates)
    theirs_median = statistics.median(theirs_rates)
    print(f"mdrlbt    {ours_median:12,.0f} ticks/s  (10-node tree, median of {args.rounds})")
    print(f"py_trees  {theirs_median:12,.0f} ticks/s")
    print(f"ratio     {ours_median / theirs_median:12.1f} x")
    build_ms = statistics.median(build_times) * 1000
    print(f"instantiate() 1000 instances in {build_ms:.1f} ms ({build_ms:.1f} us each)")


if __name__ == "__main__":
    main()
