"""Decorators, timers and pre/post-condition scripts, tick by tick, against BT.CPP v4."""

from __future__ import annotations

import pytest

from mdrlbt.bt.status import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS
from mdrlbt.compiler import compile_tree
from mdrlbt.testing import Recorder, document, node, run_ticks, scripted_registry


def leaf(name: str, statuses: str, **attrs: str):  # noqa: ANN201
    return node("Scripted", name=name, statuses=statuses, **attrs)


CASES = [
    ("inverter swaps success", node("Inverter", leaf("a", "S")), [("FAILURE", ["a:S"])]),
    ("inverter swaps failure", node("Inverter", leaf("a", "F")), [("SUCCESS", ["a:F"])]),
    ("inverter keeps running", node("Inverter", leaf("a", "R")), [("RUNNING", ["a:R"])]),
    ("force success", node("ForceSuccess", leaf("a", "F")), [("SUCCESS", ["a:F"])]),
    ("force failure", node("ForceFailure", leaf("a", "S")), [("FAILURE", ["a:S"])]),
    (
        "retry ticks a failing child again within the same tick",
        node("RetryUntilSuccessful", leaf("a", "F,F,S"), num_attempts="3"),
        [("SUCCESS", ["a:F", "a:F", "a:S"])],
    ),
    (
        "retry gives up after num_attempts failures",
        node("RetryUntilSuccessful", leaf("a", "F"), num_attempts="2"),
        [("FAILURE", ["a:F", "a:F"])],
    ),
    (
        "retry returns running and resumes the attempt count",
        node("RetryUntilSuccessful", leaf("a", "F,R,F,F"), num_attempts="3"),
        [("RUNNING", ["a:F", "a:R"]), ("FAILURE", ["a:F", "a:F"])],
    ),
    (
        "repeat ticks a succeeding child num_cycles times",
        node("Repeat", leaf("a", "S"), num_cycles="3"),
        [("SUCCESS", ["a:S", "a:S", "a:S"])],
    ),
    (
        "repeat stops at the first failure",
        node("Repeat", leaf("a", "S,F"), num_cycles="3"),
        [("FAILURE", ["a:S", "a:F"])],
    ),
    (
        "keep running until failure",
        node("KeepRunningUntilFailure", leaf("a", "S,S,F")),
        [("RUNNING", ["a:S"]), ("RUNNING", ["a:S"]), ("FAILURE", ["a:F"])],
    ),
    (
        "run once then skips",
        node("Sequence", node("RunOnce", leaf("a", "R,S")), leaf("b", "S")),
        [("RUNNING", ["a:R"]), ("SUCCESS", ["a:S", "b:S"]), ("SUCCESS", ["b:S"])],
    ),
    (
        "run once with then_skip=false repeats the child's status",
        node("RunOnce", leaf("a", "F"), then_skip="false"),
        [("FAILURE", ["a:F"]), ("FAILURE", [])],
    ),
    (
        "precondition false returns else without ticking the child",
        node("Precondition", leaf("a", "S"), if_="1 > 2", else_="SUCCESS"),
        [("SUCCESS", [])],
    ),
    (
        "precondition true ticks the child",
        node("Precondition", leaf("a", "S"), if_="1 < 2"),
        [("SUCCESS", ["a:S"])],
    ),
]


@pytest.mark.parametrize(("title", "root", "expected"), CASES, ids=[c[0] for c in CASES])
def test_decorator_ticks(title: str, root, expected) -> None:  # noqa: ANN001
    log, drawing = run_ticks(document(root), len(expected))
    print(title, drawing, sep="\n")
    assert log == expected


TIMED = [
    (
        "timeout halts a child running for msec and fails",
        node("Timeout", leaf("a", "R"), msec="1000"),
        [0.0, 0.5, 0.5],
        [("RUNNING", ["a:R"]), ("RUNNING", ["a:R"]), ("FAILURE", ["a:halt"])],
    ),
    (
        "timeout passes a completion before the deadline through",
        node("Timeout", leaf("a", "R,S"), msec="1000"),
        [0.0, 0.999],
        [("RUNNING", ["a:R"]), ("SUCCESS", ["a:S"])],
    ),
    (
        "timeout restarts its timer for the next run",
        node("Timeout", leaf("a", "S,R"), msec="100"),
        [0.0, 5.0, 0.05],
        [("SUCCESS", ["a:S"]), ("RUNNING", ["a:R"]), ("RUNNING", ["a:R"])],
    ),
    (
        "delay waits delay_msec before ticking the child",
        node("Delay", leaf("a", "S"), delay_msec="500"),
        [0.0, 0.4, 0.1],
        [("RUNNING", []), ("RUNNING", []), ("SUCCESS", ["a:S"])],
    ),
    (
        "sleep runs for msec then succeeds",
        node("Sleep", msec="200"),
        [0.0, 0.1, 0.1],
        [("RUNNING", []), ("RUNNING", []), ("SUCCESS", [])],
    ),
    (
        "a reactive parent halts a sleeping timeout",
        node("ReactiveFallback", leaf("stop", "F,S"), node("Timeout", leaf("a", "R"), msec="10")),
        [0.0, 0.001],
        [("RUNNING", ["stop:F", "a:R"]), ("SUCCESS", ["stop:S", "a:halt"])],
    ),
]


@pytest.mark.parametrize(("title", "root", "steps", "expected"), TIMED, ids=[c[0] for c in TIMED])
def test_timed_ticks(title: str, root, steps: list[float], expected) -> None:  # noqa: ANN001
    log, drawing = run_ticks(document(root), len(expected), clock_steps=steps)
    print(title, drawing, sep="\n")
    assert log == expected


CONDITIONS = [
    (
        "_skipIf skips the node and the sequence moves on",
        node("Sequence", leaf("a", "S", _skipIf="true"), leaf("b", "S")),
        [("SUCCESS", ["b:S"])],
    ),
    (
        "a sequence whose children are all skipped is skipped",
        node("Sequence", leaf("a", "S", _skipIf="true"), leaf("b", "S", _skipIf="1")),
        [("SKIPPED", [])],
    ),
    (
        "a skipped sequence is passed over by its fallback parent",
        node(
            "Fallback",
            node("Sequence", leaf("a", "S", _skipIf="true")),
            leaf("b", "F"),
        ),
        [("FAILURE", ["b:F"])],
    ),
    (
        "_failureIf is checked before _successIf",
        node("Sequence", leaf("a", "S", _failureIf="true", _successIf="true")),
        [("FAILURE", [])],
    ),
    (
        "_successIf completes the node without ticking it",
        node("Sequence", leaf("a", "F", _successIf="true"), leaf("b", "S")),
        [("SUCCESS", ["b:S"])],
    ),
    (
        "_skipIf false ticks the node",
        node("Sequence", leaf("a", "S", _skipIf="false")),
        [("SUCCESS", ["a:S"])],
    ),
    (
        "preconditions are not checked again while the node is running",
        node(
            "ReactiveSequence",
            node("Script", code="n += 1"),
            leaf("a", "R,R,S", _failureIf="n > 1"),
        ),
        [("RUNNING", ["a:R"]), ("RUNNING", ["a:R"]), ("SUCCESS", ["a:S"])],
    ),
]


@pytest.mark.parametrize(("title", "root", "expected"), CONDITIONS, ids=[c[0] for c in CONDITIONS])
def test_condition_ticks(title: str, root, expected) -> None:  # noqa: ANN001
    log, drawing = run_ticks(document(root), len(expected), blackboard={"n": 0})
    print(title, drawing, sep="\n")
    assert log == expected


def instance(root):  # noqa: ANN001, ANN201
    recorder = Recorder()
    tree = compile_tree(document(root), scripted_registry()).instantiate(context=recorder)
    return tree, recorder


def test_while_false_halts_a_running_node_and_skips_it() -> None:
    tree, recorder = instance(leaf("a", "R", _while="on", _onHalted="halted := true"))
    tree.blackboard["on"] = True
    assert tree.tick_once() is RUNNING
    tree.blackboard["on"] = False
    assert tree.tick_once() is SKIPPED
    assert recorder.take() == ["a:R", "a:halt"]
    assert tree.root.status is IDLE
    assert tree.blackboard["halted"] is True


def test_while_false_on_an_idle_node_skips_it_without_ticking() -> None:
    tree, recorder = instance(node("Sequence", leaf("a", "S", _while="false"), leaf("b", "S")))
    assert tree.tick_once() is SUCCESS
    assert recorder.take() == ["b:S"]


@pytest.mark.parametrize(
    ("statuses", "expected"),
    [("S", {"ok": 1, "post": 1}), ("F", {"bad": 1, "post": 1}), ("R", {})],
)
def test_post_conditions_run_on_completion(statuses: str, expected: dict[str, int]) -> None:
    scripts = {"_onSuccess": "ok := 1", "_onFailure": "bad := 1", "_post": "post := 1"}
    tree, _recorder = instance(leaf("a", statuses, **scripts))
    tree.tick_once()
    assert tree.blackboard.as_dict() == expected


def test_on_halted_runs_when_a_parent_halts_the_node() -> None:
    root = node("ReactiveSequence", leaf("g", "S,F"), leaf("a", "R", _onHalted="halted := 1"))
    tree, recorder = instance(root)
    tree.tick_once()
    assert "halted" not in tree.blackboard
    assert tree.tick_once() is FAILURE
    assert recorder.take() == ["g:S", "a:R", "g:F", "a:halt"]
    assert tree.blackboard["halted"] == 1


def test_tree_halt_halts_running_nodes_and_resets_all() -> None:
    tree, recorder = instance(node("Sequence", leaf("a", "S"), leaf("b", "R")))
    tree.tick_once()
    tree.halt()
    assert recorder.take() == ["a:S", "b:R", "b:halt"]
    assert [n.status for n in tree.nodes] == [IDLE, IDLE, IDLE]
