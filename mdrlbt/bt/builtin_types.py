"""Declarations of BehaviorTree.CPP's standard nodes: names, ports (with BT.CPP's defaults
from each node's ``providedPorts()``), child counts and the classes that run them.

The list is that of ``BehaviorTreeFactory``'s constructor (``src/bt_factory.cpp``, v4.x
master) except ManualSelector (interactive, needs a terminal; registered by BT.CPP only when
built with ncurses). A port that BT.CPP reads only when it is given (Switch cases) defaults to
None, meaning "no value"."""

from __future__ import annotations

from mdrlbt.bt import (
    branches,
    decorators,
    entry_updates,
    fallbacks,
    leaves,
    loops,
    parallel,
    sequences,
    subtree,
    timing,
)
from mdrlbt.bt.registry import (
    Category,
    Direction,
    NodeType,
    PortSpec,
    Registry,
)
from mdrlbt.bt.script_ports import ScriptCode
from mdrlbt.bt.status import Status


def _control(
    name: str,
    factory: type,
    *ports: PortSpec,
    description: str,
    children: tuple[int, int | None] = (1, None),
) -> NodeType:
    low, high = children
    return NodeType(name, Category.CONTROL, ports, low, high, factory, description)


def _switch(cases: int) -> NodeType:
    ports = [PortSpec("variable", str, default=None, description="The value to match.")]
    ports += [
        PortSpec(f"case_{i}", str, default=None, description=f"Value that selects child {i}.")
        for i in range(1, cases + 1)
    ]
    return _control(
        f"Switch{cases}",
        branches.Switch,
        *ports,
        description=f"Ticks the child whose case equals variable; child {cases + 1} otherwise.",
        children=(cases + 1, cases + 1),
    )


def _loop(name: str, factory: type, element: str) -> NodeType:
    return _decorator(
        name,
        factory,
        PortSpec(
            "queue", str, Direction.INOUT, description=f"{element} values, 'a;b;c' or {{key}}."
        ),
        PortSpec(
            "if_empty",
            Status,
            default=Status.SUCCESS,
            description="Status to return if the queue is empty: SUCCESS, FAILURE, SKIPPED.",
        ),
        PortSpec("value", object, Direction.OUTPUT, default=None, description="Current element."),
        description="Ticks the child once per element of a queue.",
    )


def _entry_port() -> PortSpec:
    return PortSpec("entry", object, description="The entry to watch, {key} or key.")


def _decorator(name: str, factory: type, *ports: PortSpec, description: str) -> NodeType:
    return NodeType(name, Category.DECORATOR, ports, 1, 1, factory, description)


def _leaf(
    name: str, factory: type, *ports: PortSpec, description: str, condition: bool = False
) -> NodeType:
    category = Category.CONDITION if condition else Category.ACTION
    return NodeType(name, category, ports, 0, 0, factory, description)


BUILTIN_TYPES: tuple[NodeType, ...] = (
    _control("Sequence", sequences.Sequence, description="Children in order until one fails."),
    _control(
        "AsyncSequence",
        sequences.AsyncSequence,
        description="A Sequence that yields after each child that succeeded at once.",
    ),
    _control(
        "SequenceWithMemory",
        sequences.SequenceWithMemory,
        description="A Sequence that resumes at the failed child.",
    ),
    _control(
        "ReactiveSequence",
        sequences.ReactiveSequence,
        description="A Sequence that re-checks earlier children every tick.",
    ),
    _control("Fallback", fallbacks.Fallback, description="Children in order until one succeeds."),
    _control(
        "AsyncFallback",
        fallbacks.AsyncFallback,
        description="A Fallback that yields after each child that failed at once.",
    ),
    _control(
        "ReactiveFallback",
        fallbacks.ReactiveFallback,
        description="A Fallback that re-checks earlier children every tick.",
    ),
    _control(
        "Parallel",
        parallel.Parallel,
        PortSpec("success_count", int, default=-1, description="Successes needed; -1: all."),
        PortSpec("failure_count", int, default=1, description="Failures that end it."),
        description="All children every tick until enough succeed or fail.",
    ),
    _control(
        "ParallelAll",
        parallel.ParallelAll,
        PortSpec("max_failures", int, default=1, description="Failures that make it fail."),
        description="All children until every one completed.",
    ),
    _control(
        "IfThenElse",
        branches.IfThenElse,
        description="If child 1 succeeds tick child 2, else child 3 (or FAILURE).",
        children=(2, 3),
    ),
    _control(
        "WhileDoElse",
        branches.WhileDoElse,
        description="Every tick: child 1 decides between child 2 and child 3.",
        children=(2, 3),
    ),
    _control(
        "TryCatch",
        branches.TryCatch,
        PortSpec(
            "catch_on_halt",
            bool,
            default=False,
            description="Tick the catch child when halted during the try block.",
        ),
        description="The first children as a Sequence; if one fails, the last child.",
        children=(2, None),
    ),
    *(_switch(cases) for cases in range(2, 7)),
    _decorator("Inverter", decorators.Inverter, description="SUCCESS <-> FAILURE."),
    _decorator("ForceSuccess", decorators.ForceSuccess, description="Completed -> SUCCESS."),
    _decorator("ForceFailure", decorators.ForceFailure, description="Completed -> FAILURE."),
    _decorator(
        "KeepRunningUntilFailure",
        decorators.KeepRunningUntilFailure,
        description="Restarts the child after each SUCCESS.",
    ),
    _decorator(
        "RetryUntilSuccessful",
        decorators.RetryUntilSuccessful,
        PortSpec("num_attempts", int, description="Attempts; -1: forever."),
        description="Ticks a failing child again.",
    ),
    _decorator(
        "Repeat",
        decorators.Repeat,
        PortSpec("num_cycles", int, description="Repetitions; -1: forever."),
        description="Ticks a succeeding child again.",
    ),
    _decorator(
        "RunOnce",
        decorators.RunOnce,
        PortSpec("then_skip", bool, default=True, description="Skip after the first run."),
        description="Runs the child once.",
    ),
    _decorator(
        "Precondition",
        decorators.Precondition,
        PortSpec("if", ScriptCode, description="Script that must hold to tick the child."),
        PortSpec("else", Status, default=Status.FAILURE, description="Status otherwise."),
        description="Ticks the child only if a script holds.",
    ),
    _decorator(
        "Timeout",
        timing.Timeout,
        PortSpec("msec", int, description="Milliseconds the child may stay RUNNING."),
        description="Halts a child RUNNING for too long.",
    ),
    _decorator(
        "Delay",
        timing.Delay,
        PortSpec("delay_msec", int, description="Milliseconds to wait."),
        description="Waits, then ticks the child.",
    ),
    _loop("LoopInt", loops.LoopInt, "Integer"),
    _loop("LoopBool", loops.LoopBool, "Boolean"),
    _loop("LoopDouble", loops.LoopDouble, "Number"),
    _loop("LoopString", loops.LoopString, "Text"),
    _decorator(
        "SkipUnlessUpdated",
        entry_updates.SkipUnlessUpdated,
        _entry_port(),
        description="Ticks the child only if the entry was written since the last check.",
    ),
    _decorator(
        "WaitValueUpdate",
        entry_updates.WaitValueUpdate,
        _entry_port(),
        description="RUNNING until the entry is written, then ticks the child.",
    ),
    _leaf(
        "WasEntryUpdated",
        entry_updates.WasEntryUpdated,
        _entry_port(),
        description="SUCCESS if the entry was written since the last check.",
        condition=True,
    ),
    _leaf(
        "UnsetBlackboard",
        leaves.UnsetBlackboard,
        PortSpec("key", str, description="Key of the entry to remove."),
        description="Removes a blackboard entry's value.",
    ),
    _leaf("AlwaysSuccess", leaves.AlwaysSuccess, description="Returns SUCCESS."),
    _leaf("AlwaysFailure", leaves.AlwaysFailure, description="Returns FAILURE."),
    _leaf(
        "SetBlackboard",
        leaves.SetBlackboard,
        PortSpec("value", object, description="Text, or {key} to copy an entry."),
        PortSpec("output_key", object, Direction.INOUT, description="Entry to write."),
        description="Writes a blackboard entry.",
    ),
    _leaf(
        "Sleep",
        timing.Sleep,
        PortSpec("msec", int, description="Milliseconds to stay RUNNING."),
        description="RUNNING for a while, then SUCCESS.",
    ),
    _leaf(
        "Script",
        leaves.ScriptNode,
        PortSpec("code", ScriptCode, description="Script to run."),
        description="Runs a script.",
    ),
    _leaf(
        "ScriptCondition",
        leaves.ScriptConditionNode,
        PortSpec("code", ScriptCode, description="Script that must hold."),
        description="SUCCESS if a script holds.",
        condition=True,
    ),
    NodeType(
        "SubTree",
        Category.SUBTREE,
        (
            PortSpec("ID", str, description="The tree to include."),
            PortSpec("_autoremap", bool, default=False, description="Share every entry."),
        ),
        0,
        0,
        subtree.SubTreeNode,
        "Includes another tree, with its own blackboard.",
    ),
)


def register_builtins(registry: Registry) -> None:
    for node_type in BUILTIN_TYPES:
        registry.add(node_type, replace=True)
