"""Sequence, Fallback (plain, reactive, with memory) and Parallel, tick by tick, against
BehaviorTree.CPP v4's rules. Leaves are scripted: ``S``/``F``/``R`` per tick; events show
which leaf was ticked (``a:S``) or halted (``a:halt``)."""

from __future__ import annotations

import pytest

from mdrlbt.testing import document, node, run_ticks


def leaf(name: str, statuses: str, **attrs: str):  # noqa: ANN201
    return node("Scripted", name=name, statuses=statuses, **attrs)


CASES = [
    (
        "sequence resumes at the running child",
        node("Sequence", leaf("a", "S"), leaf("b", "R,S"), leaf("c", "S")),
        [("RUNNING", ["a:S", "b:R"]), ("SUCCESS", ["b:S", "c:S"])],
    ),
    (
        "sequence restarts from the first child after a failure",
        node("Sequence", leaf("a", "S"), leaf("b", "F,S"), leaf("c", "S")),
        [("FAILURE", ["a:S", "b:F"]), ("SUCCESS", ["a:S", "b:S", "c:S"])],
    ),
    (
        "sequence halts nothing that is not running",
        node("Sequence", leaf("a", "F")),
        [("FAILURE", ["a:F"])],
    ),
    (
        "sequence with memory resumes at the failed child",
        node("SequenceWithMemory", leaf("a", "S"), leaf("b", "F,S"), leaf("c", "S")),
        [("FAILURE", ["a:S", "b:F"]), ("SUCCESS", ["b:S", "c:S"])],
    ),
    (
        "reactive sequence ticks earlier children again",
        node("ReactiveSequence", leaf("a", "S"), leaf("b", "R")),
        [("RUNNING", ["a:S", "b:R"]), ("RUNNING", ["a:S", "b:R"])],
    ),
    (
        "reactive sequence halts the running child when an earlier one fails",
        node("ReactiveSequence", leaf("a", "S,F"), leaf("b", "R")),
        [("RUNNING", ["a:S", "b:R"]), ("FAILURE", ["a:F", "b:halt"])],
    ),
    (
        "reactive sequence halts the running child when an earlier one becomes running",
        node("ReactiveSequence", leaf("a", "S,R"), leaf("b", "R")),
        [("RUNNING", ["a:S", "b:R"]), ("RUNNING", ["a:R", "b:halt"])],
    ),
    (
        "fallback resumes at the running child",
        node("Fallback", leaf("a", "F"), leaf("b", "R,S"), leaf("c", "S")),
        [("RUNNING", ["a:F", "b:R"]), ("SUCCESS", ["b:S"])],
    ),
    (
        "fallback fails when every child fails",
        node("Fallback", leaf("a", "F"), leaf("b", "F")),
        [("FAILURE", ["a:F", "b:F"])],
    ),
    (
        "reactive fallback halts the running child when an earlier one succeeds",
        node("ReactiveFallback", leaf("a", "F,S"), leaf("b", "R")),
        [("RUNNING", ["a:F", "b:R"]), ("SUCCESS", ["a:S", "b:halt"])],
    ),
    (
        "halting propagates through nested controls",
        node(
            "ReactiveSequence",
            leaf("guard", "S,F"),
            node("Sequence", leaf("a", "S"), node("Fallback", leaf("b", "R"))),
        ),
        [("RUNNING", ["guard:S", "a:S", "b:R"]), ("FAILURE", ["guard:F", "b:halt"])],
    ),
    (
        "parallel waits for all by default and does not re-tick completed children",
        node("Parallel", leaf("a", "S"), leaf("b", "R,S"), leaf("c", "S")),
        [("RUNNING", ["a:S", "b:R", "c:S"]), ("SUCCESS", ["b:S"])],
    ),
    (
        "parallel success_count=1 succeeds at the first success and halts the running",
        node("Parallel", leaf("a", "R"), leaf("b", "S"), leaf("c", "R"), success_count="1"),
        [("SUCCESS", ["a:R", "b:S", "a:halt"])],
    ),
    (
        "parallel success_count=-2 needs children-1 successes",
        node("Parallel", leaf("a", "S"), leaf("b", "R"), leaf("c", "S"), success_count="-2"),
        [("SUCCESS", ["a:S", "b:R", "c:S", "b:halt"])],
    ),
    (
        "parallel failure_count=1 (default) fails at the first failure",
        node("Parallel", leaf("a", "R"), leaf("b", "F"), leaf("c", "R")),
        [("FAILURE", ["a:R", "b:F", "a:halt"])],
    ),
    (
        "parallel failure_count=-1 fails only when every child failed",
        node(
            "Parallel",
            leaf("a", "F"),
            leaf("b", "F"),
            leaf("c", "R,F"),
            success_count="1",
            failure_count="-1",
        ),
        [("RUNNING", ["a:F", "b:F", "c:R"]), ("FAILURE", ["c:F"])],
    ),
    (
        "parallel all runs every child to completion, then counts failures",
        node("ParallelAll", leaf("a", "F"), leaf("b", "R,S")),
        [("RUNNING", ["a:F", "b:R"]), ("FAILURE", ["b:S"])],
    ),
    (
        "parallel all with max_failures=2 tolerates one failure",
        node("ParallelAll", leaf("a", "F"), leaf("b", "R,S"), max_failures="2"),
        [("RUNNING", ["a:F", "b:R"]), ("SUCCESS", ["b:S"])],
    ),
]


@pytest.mark.parametrize(("title", "root", "expected"), CASES, ids=[c[0] for c in CASES])
def test_ticks(title: str, root, expected: list[tuple[str, list[str]]]) -> None:  # noqa: ANN001
    log, drawing = run_ticks(document(root), len(expected))
    print(title, drawing, sep="\n")
    assert log == expected


def test_children_and_root_reset_to_idle_after_completion() -> None:
    """BT.CPP's ``Tree::tickRoot`` resets a completed root, its parent resets every child."""
    root = node("Sequence", leaf("a", "S"), node("Fallback", leaf("b", "F"), leaf("c", "S")))
    log, drawing = run_ticks(document(root), 1)
    print(drawing)
    assert log == [("SUCCESS", ["a:S", "b:F", "c:S"])]
    assert drawing == "\n".join(
        [
            "[-] Sequence",
            "    --> Scripted 'a'",
            "    [-] Fallback",
            "        --> Scripted 'b'",
            "        --> Scripted 'c'",
        ]
    )


def test_running_statuses_are_drawn() -> None:
    root = node("Sequence", leaf("a", "S"), leaf("b", "R"), name="root")
    _log, drawing = run_ticks(document(root), 1)
    assert drawing == "\n".join(
        [
            "[-] Sequence 'root' [RUNNING]",
            "    --> Scripted 'a' [SUCCESS]",
            "    --> Scripted 'b' [RUNNING]",
        ]
    )
