"""The registry holds every node BehaviorTree.CPP v4's factory registers (src/bt_factory.cpp,
ManualSelector excepted), and the compiler checks their child counts and queue literals."""

from __future__ import annotations

import pytest

from mdrlbt.compiler import check
from mdrlbt.node_kinds import default_registry
from mdrlbt.testing import document, node

BTCPP_FACTORY_NODES = [
    "Fallback",
    "AsyncFallback",
    "Sequence",
    "AsyncSequence",
    "SequenceWithMemory",
    "Parallel",
    "ParallelAll",
    "ReactiveSequence",
    "ReactiveFallback",
    "IfThenElse",
    "WhileDoElse",
    "TryCatch",
    "Inverter",
    "RetryUntilSuccessful",
    "KeepRunningUntilFailure",
    "Repeat",
    "Timeout",
    "Delay",
    "RunOnce",
    "ForceSuccess",
    "ForceFailure",
    "AlwaysSuccess",
    "AlwaysFailure",
    "Script",
    "ScriptCondition",
    "SetBlackboard",
    "Sleep",
    "UnsetBlackboard",
    "SubTree",
    "Precondition",
    "Switch2",
    "Switch3",
    "Switch4",
    "Switch5",
    "Switch6",
    "LoopInt",
    "LoopBool",
    "LoopDouble",
    "LoopString",
    "WasEntryUpdated",
    "SkipUnlessUpdated",
    "WaitValueUpdate",
]


@pytest.mark.parametrize("name", BTCPP_FACTORY_NODES)
def test_every_btcpp_builtin_is_registered(name: str) -> None:
    assert name in default_registry()


@pytest.mark.parametrize(
    ("root", "expected"),
    [
        (
            node("IfThenElse", node("AlwaysSuccess")),
            "tree.xml:2:1: IfThenElse needs at least 2 children, got 1",
        ),
        (
            node("WhileDoElse", *[node("AlwaysSuccess")] * 4),
            "tree.xml:2:1: WhileDoElse takes at most 3 children, got 4",
        ),
        (
            node("Switch2", node("AlwaysSuccess"), node("AlwaysSuccess"), variable="{v}"),
            "tree.xml:2:1: Switch2 takes exactly 3 children, got 2",
        ),
        (
            node("LoopInt", node("AlwaysSuccess"), queue="1;x;3"),
            "tree.xml:2:17: LoopInt: port 'queue' element 2 expects an integer, got 'x'",
        ),
    ],
)
def test_builtin_shape_diagnostics(root, expected: str) -> None:  # noqa: ANN001
    diagnostics = check(document(root))
    assert [f"{d.pos.file}:{d.pos.line}:{d.pos.column}: {d.message}" for d in diagnostics] == [
        expected
    ]
