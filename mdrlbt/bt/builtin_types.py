"""Declarations of BehaviorTree.CPP's standard nodes: names, ports (with BT.CPP's defaults
from each node's ``providedPorts()``), child counts and the classes that run them."""

from __future__ import annotations

from mdrlbt.bt import decorators, fallbacks, leaves, parallel, sequences, subtree, timing
from mdrlbt.bt.registry import (
    _DEFAULT,
    Category,
    Direction,
    NodeType,
    PortSpec,
    Registry,
)
from mdrlbt.bt.script_ports import ScriptCode
from mdrlbt.bt.status import Status


def _control(name: str, factory: type, *ports: PortSpec, description: str) -> NodeType:
    return NodeType(name, Category.CONTROL, ports, 1, None, factory, description)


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


register_builtins(_DEFAULT)
