"""Tick-by-tick parity with BehaviorTree.CPP's gtests of its decorators and timed nodes
(tests/gtest_decorator.cpp, gtest_loop.cpp, gtest_updates.cpp, gtest_blackboard.cpp). Timers
run on a manual clock: ``steps[i]`` seconds pass before tick ``i``. Logs as in
test_btcpp_parity_controls.py."""

from __future__ import annotations

import pytest

from mdrlbt.testing import run_xml


def xml(body: str) -> str:
    return f'<root BTCPP_format="4"><BehaviorTree ID="MainTree">{body}</BehaviorTree></root>'


def leaf(name: str, statuses: str) -> str:
    return f'<Scripted name="{name}" statuses="{statuses}"/>'


CASES = [
    (
        "gtest_decorator DeadlineTest.DeadlineTriggeredTest: Timeout halts, FAILURE",
        xml(f'<Timeout msec="300">{leaf("action", "R")}</Timeout>'),
        [0.0, 0.2, 0.2],
        [("RUNNING", ["action:R"]), ("RUNNING", ["action:R"]), ("FAILURE", ["action:halt"])],
    ),
    (
        "gtest_decorator DeadlineTest.DeadlineNotTriggeredTest",
        xml(f'<Timeout msec="300">{leaf("action", "R,S")}</Timeout>'),
        [0.0, 0.2],
        [("RUNNING", ["action:R"]), ("SUCCESS", ["action:S"])],
    ),
    (
        "gtest_decorator RetryTest.RetryTestA: attempts tick again, then FAILURE",
        xml(f'<RetryUntilSuccessful num_attempts="3">{leaf("action", "F")}</RetryUntilSuccessful>'),
        None,
        [("FAILURE", ["action:F", "action:F", "action:F"])],
    ),
    (
        "gtest_decorator RetryTest: success on the second attempt",
        xml(
            f'<RetryUntilSuccessful num_attempts="3">{leaf("action", "F,S")}</RetryUntilSuccessful>'
        ),
        None,
        [("SUCCESS", ["action:F", "action:S"])],
    ),
    (
        "gtest_decorator RepeatTest.RepeatTestA: num_cycles successes",
        xml(f'<Repeat num_cycles="3">{leaf("action", "S")}</Repeat>'),
        None,
        [("SUCCESS", ["action:S", "action:S", "action:S"])],
    ),
    (
        "gtest_decorator RepeatTestAsync: a RUNNING child is resumed, a failure ends it",
        xml(f'<Repeat num_cycles="3">{leaf("action", "R,S,R,F")}</Repeat>'),
        None,
        [
            ("RUNNING", ["action:R"]),
            ("RUNNING", ["action:S", "action:R"]),
            ("FAILURE", ["action:F"]),
        ],
    ),
    (
        "gtest_decorator Decorator.RunOnce: the second run is skipped",
        xml(f"<Sequence><RunOnce>{leaf('once', 'S')}</RunOnce>{leaf('always', 'S')}</Sequence>"),
        None,
        [("SUCCESS", ["once:S", "always:S"]), ("SUCCESS", ["always:S"])],
    ),
    (
        "RunOnce then_skip=false repeats the child's first result",
        xml(
            f'<Sequence><RunOnce then_skip="false">{leaf("once", "F")}</RunOnce>'
            f"{leaf('after', 'S')}</Sequence>"
        ),
        None,
        [("FAILURE", ["once:F"]), ("FAILURE", [])],
    ),
    (
        "Delay: RUNNING on the first tick even with 0 ms, child ticked on the next",
        xml(f'<Delay delay_msec="0">{leaf("action", "S")}</Delay>'),
        [0.0, 0.0],
        [("RUNNING", []), ("SUCCESS", ["action:S"])],
    ),
    (
        "Delay 200 ms at 100 ms per tick",
        xml(f'<Delay delay_msec="200">{leaf("action", "S")}</Delay>'),
        [0.1, 0.1, 0.1],
        [("RUNNING", []), ("RUNNING", []), ("SUCCESS", ["action:S"])],
    ),
    (
        "Sleep 250 ms at 100 ms per tick",
        xml('<Sleep msec="250"/>'),
        [0.1, 0.1, 0.1, 0.1],
        [("RUNNING", []), ("RUNNING", []), ("RUNNING", []), ("SUCCESS", [])],
    ),
    (
        "KeepRunningUntilFailure: SUCCESS restarts the child; a skipped child gives RUNNING",
        xml(f"<KeepRunningUntilFailure>{leaf('action', 'S,K,F')}</KeepRunningUntilFailure>"),
        None,
        [("RUNNING", ["action:S"]), ("RUNNING", ["action:K"]), ("FAILURE", ["action:F"])],
    ),
    (
        "gtest_loop LoopNode static queue: one child tick per element, then if_empty",
        xml('<LoopInt queue="1;2;3" value="{v}"><Script code="total := total + v"/></LoopInt>'),
        None,
        [("RUNNING", []), ("RUNNING", []), ("RUNNING", []), ("SUCCESS", [])],
    ),
    (
        "gtest_loop LoopNode if_empty=FAILURE on an empty queue",
        xml('<LoopString queue="" if_empty="FAILURE">' + leaf("a", "S") + "</LoopString>"),
        None,
        [("FAILURE", [])],
    ),
    (
        "gtest_updates SkipUnlessUpdated: child only after the entry is written",
        xml(
            '<Sequence><SkipUnlessUpdated entry="{x}">'
            + leaf("child", "S")
            + "</SkipUnlessUpdated>"
            + leaf("after", "S")
            + "</Sequence>"
        ),
        None,
        [("SUCCESS", ["child:S", "after:S"]), ("SUCCESS", ["after:S"])],
    ),
    (
        "gtest_updates WaitValueUpdate: RUNNING until the entry is written",
        xml('<WaitValueUpdate entry="{never}">' + leaf("child", "S") + "</WaitValueUpdate>"),
        None,
        [("RUNNING", []), ("RUNNING", [])],
    ),
]


@pytest.mark.parametrize(("title", "tree", "steps", "expected"), CASES, ids=[c[0] for c in CASES])
def test_btcpp_decorator_ticks(title: str, tree: str, steps: list | None, expected: list) -> None:
    log, built = run_xml(tree, len(expected), {"x": 1, "total": 0}, steps)
    print(title, built.render(), sep="\n")
    assert log == expected


def test_loop_writes_each_element_to_value() -> None:
    """gtest_loop: the child sees each element of the queue in turn."""
    tree_xml = xml('<LoopInt queue="1;2;3" value="{v}"><Script code="total += v"/></LoopInt>')
    _, tree = run_xml(tree_xml, 4, {"total": 0})
    assert tree.blackboard["total"] == 6


def test_loop_pops_a_blackboard_queue_in_place() -> None:
    """gtest_loop: a queue held by an entry is consumed."""
    tree_xml = xml('<LoopDouble queue="{q}" value="{v}"><AlwaysSuccess/></LoopDouble>')
    log, tree = run_xml(tree_xml, 3, {"q": [0.5, 1.5]})
    assert [status for status, _ in log] == ["RUNNING", "RUNNING", "SUCCESS"]
    assert list(tree.blackboard["q"]) == []
    assert tree.blackboard["v"] == 1.5


def test_was_entry_updated_sees_each_write_once() -> None:
    """gtest_updates: WasEntryUpdated is SUCCESS once per write of the entry."""
    tree_xml = xml('<WasEntryUpdated entry="{x}"/>')
    log, tree = run_xml(tree_xml, 2, {"x": 1})
    assert [status for status, _ in log] == ["SUCCESS", "FAILURE"]
    tree.blackboard["x"] = 2
    assert tree.tick_once().name == "SUCCESS"


def test_unset_blackboard_removes_the_value() -> None:
    """gtest_blackboard BlackboardTest.Unset: the entry has no value afterwards."""
    tree_xml = xml('<Sequence><UnsetBlackboard key="x"/><WasEntryUpdated entry="x"/></Sequence>')
    log, tree = run_xml(tree_xml, 1, {"x": 1})
    assert log == [("FAILURE", [])]
    assert "x" not in tree.blackboard


def test_retry_yields_between_attempts_when_ticked_exactly_once() -> None:
    """BT.CPP's RetryUntilSuccessful returns RUNNING and wakes the tree after a failure of a
    child that was IDLE; tick_exactly_once shows each attempt as its own tick."""
    tree_xml = xml(
        f'<RetryUntilSuccessful num_attempts="3">{leaf("a", "F")}</RetryUntilSuccessful>'
    )
    log, _ = run_xml(tree_xml, 3, exactly_once=True)
    assert log == [("RUNNING", ["a:F"]), ("RUNNING", ["a:F"]), ("FAILURE", ["a:F"])]
