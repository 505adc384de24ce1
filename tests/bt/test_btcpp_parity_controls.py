"""Tick-by-tick parity with BehaviorTree.CPP's own gtests of its control nodes
(tests/gtest_sequence.cpp, gtest_fallback.cpp, gtest_reactive.cpp, gtest_parallel.cpp,
gtest_switch.cpp, gtest_if_then_else.cpp, gtest_while_do_else.cpp). Each tree is BT.CPP XML
loaded through the XML loader; BT.CPP's ConditionTestNode / AsyncActionTest leaves are
replaced by the scripted leaf (``statuses``: one letter per tick, S/F/R/K=SKIPPED, the last
repeating). Each log entry is the root status of one ``tick_once`` and the leaf events of
that tick (``name:S`` ticked, ``name:halt`` halted)."""

from __future__ import annotations

import pytest

from mdrlbt.testing import run_xml


def xml(body: str) -> str:
    return f'<root BTCPP_format="4"><BehaviorTree ID="MainTree">{body}</BehaviorTree></root>'


def leaf(name: str, statuses: str) -> str:
    return f'<Scripted name="{name}" statuses="{statuses}"/>'


SWITCH3 = xml(
    '<Switch3 variable="{my_var}" case_1="1" case_2="42" case_3="666">'
    + leaf("action_1", "R")
    + leaf("action_42", "R")
    + leaf("action_666", "R")
    + leaf("action_default", "R")
    + "</Switch3>"
)

CASES = [
    (
        "gtest_sequence SimpleSequenceTest.ConditionTrue",
        xml(f"<Sequence>{leaf('condition', 'S')}{leaf('action', 'R')}</Sequence>"),
        {},
        [("RUNNING", ["condition:S", "action:R"]), ("RUNNING", ["action:R"])],
    ),
    (
        "gtest_sequence SimpleSequenceTest.ConditionTurnToFalse (not re-checked)",
        xml(f"<Sequence>{leaf('condition', 'S,F')}{leaf('action', 'R,S')}</Sequence>"),
        {},
        [("RUNNING", ["condition:S", "action:R"]), ("SUCCESS", ["action:S"])],
    ),
    (
        "gtest_sequence ComplexSequenceTest.ComplexSequenceConditionsTrue",
        xml(
            "<Sequence><Sequence>"
            + leaf("condition_1", "S")
            + leaf("condition_2", "S")
            + "</Sequence>"
            + leaf("action_1", "R")
            + "</Sequence>"
        ),
        {},
        [("RUNNING", ["condition_1:S", "condition_2:S", "action_1:R"])],
    ),
    (
        "gtest_sequence SequenceWithMemoryTest.ConditionTurnToFalse",
        xml(
            f"<SequenceWithMemory>{leaf('condition', 'S,F')}{leaf('action', 'R')}"
            "</SequenceWithMemory>"
        ),
        {},
        [("RUNNING", ["condition:S", "action:R"]), ("RUNNING", ["action:R"])],
    ),
    (
        "gtest_sequence SequenceWithMemoryTest.Action1DoneAction2Running (resumes, no restart)",
        xml(
            "<SequenceWithMemory>"
            + leaf("action_1", "R,S")
            + leaf("action_2", "R,F,S")
            + "</SequenceWithMemory>"
        ),
        {},
        [
            ("RUNNING", ["action_1:R"]),
            ("RUNNING", ["action_1:S", "action_2:R"]),
            ("FAILURE", ["action_2:F"]),
            ("SUCCESS", ["action_2:S"]),
        ],
    ),
    (
        "gtest_fallback SimpleFallbackTest.ConditionTrue",
        xml(f"<Fallback>{leaf('condition', 'S')}{leaf('action', 'R')}</Fallback>"),
        {},
        [("SUCCESS", ["condition:S"])],
    ),
    (
        "gtest_fallback SimpleFallbackTest.ConditionChangeWhileRunning (not re-checked)",
        xml(f"<Fallback>{leaf('condition', 'F,S')}{leaf('action', 'R')}</Fallback>"),
        {},
        [("RUNNING", ["condition:F", "action:R"]), ("RUNNING", ["action:R"])],
    ),
    (
        "gtest_fallback ReactiveFallbackTest.Condition1ToTrue",
        xml(
            "<ReactiveFallback>"
            + leaf("condition_1", "F,S")
            + leaf("condition_2", "F")
            + leaf("action", "R")
            + "</ReactiveFallback>"
        ),
        {},
        [
            ("RUNNING", ["condition_1:F", "condition_2:F", "action:R"]),
            ("SUCCESS", ["condition_1:S", "action:halt"]),
        ],
    ),
    (
        "gtest_reactive ReactiveSequence.RunningChildren (earlier child RUNNING halts later)",
        xml(
            "<ReactiveSequence>"
            + leaf("first", "S,R")
            + leaf("second", "R")
            + "</ReactiveSequence>"
        ),
        {},
        [("RUNNING", ["first:S", "second:R"]), ("RUNNING", ["first:R", "second:halt"])],
    ),
    (
        "gtest_reactive ReactiveSequence condition turns false: FAILURE, action halted",
        xml(
            f"<ReactiveSequence>{leaf('condition', 'S,F')}{leaf('action', 'R')}</ReactiveSequence>"
        ),
        {},
        [("RUNNING", ["condition:S", "action:R"]), ("FAILURE", ["condition:F", "action:halt"])],
    ),
    (
        "gtest_parallel SimpleParallelTest.ConditionsTrue (success_count=3)",
        xml(
            '<Parallel success_count="3" failure_count="1">'
            + leaf("condition_1", "S")
            + leaf("condition_2", "S")
            + leaf("action_1", "R,S")
            + leaf("action_2", "R,R,S")
            + "</Parallel>"
        ),
        {},
        [
            ("RUNNING", ["condition_1:S", "condition_2:S", "action_1:R", "action_2:R"]),
            ("SUCCESS", ["action_1:S", "action_2:halt"]),
        ],
    ),
    (
        "gtest_parallel SimpleParallelTest.Threshold_2 (two failures end it)",
        xml(
            '<Parallel success_count="2" failure_count="2">'
            + leaf("a", "F")
            + leaf("b", "R")
            + leaf("c", "F")
            + leaf("d", "R")
            + "</Parallel>"
        ),
        {},
        [("FAILURE", ["a:F", "b:R", "c:F", "b:halt"])],
    ),
    (
        "gtest_parallel ParallelAll.FailingParallel (max_failures=2)",
        xml(
            '<ParallelAll max_failures="2">'
            + leaf("a", "F")
            + leaf("b", "R,F")
            + leaf("c", "S")
            + "</ParallelAll>"
        ),
        {},
        [("RUNNING", ["a:F", "b:R", "c:S"]), ("FAILURE", ["b:F"])],
    ),
    (
        "gtest_parallel negative success_count counts from the children (-1 = all)",
        xml(
            '<Parallel success_count="-2">'
            + leaf("a", "S")
            + leaf("b", "R")
            + leaf("c", "S")
            + "</Parallel>"
        ),
        {},
        [("SUCCESS", ["a:S", "b:R", "c:S", "b:halt"])],
    ),
    ("gtest_switch SwitchTest.DefaultCase", SWITCH3, {}, [("RUNNING", ["action_default:R"])]),
    ("gtest_switch SwitchTest.Case1", SWITCH3, {"my_var": "1"}, [("RUNNING", ["action_1:R"])]),
    ("gtest_switch SwitchTest.Case2", SWITCH3, {"my_var": "42"}, [("RUNNING", ["action_42:R"])]),
    ("gtest_switch SwitchTest.Case3", SWITCH3, {"my_var": "666"}, [("RUNNING", ["action_666:R"])]),
    (
        "gtest_switch SwitchTest.CaseNone",
        SWITCH3,
        {"my_var": "none"},
        [("RUNNING", ["action_default:R"])],
    ),
    (
        "gtest_switch SwitchTest.CaseSwitchToDefault (a number compares as a number)",
        SWITCH3,
        {"my_var": 42},
        [("RUNNING", ["action_42:R"])],
    ),
    (
        "gtest_if_then_else IfThenElse condition true: then-branch, condition not re-ticked",
        xml(
            "<IfThenElse>"
            + leaf("cond", "S,F")
            + leaf("then", "R,S")
            + leaf("else", "S")
            + "</IfThenElse>"
        ),
        {},
        [("RUNNING", ["cond:S", "then:R"]), ("SUCCESS", ["then:S"])],
    ),
    (
        "gtest_if_then_else IfThenElse two children, condition false: FAILURE",
        xml(f"<IfThenElse>{leaf('cond', 'F')}{leaf('then', 'S')}</IfThenElse>"),
        {},
        [("FAILURE", ["cond:F"])],
    ),
    (
        "gtest_while_do_else WhileDoElseTest.ConditionTrue_DoBranch",
        xml(f"<WhileDoElse>{leaf('cond', 'S')}{leaf('do', 'S')}{leaf('else', 'S')}</WhileDoElse>"),
        {},
        [("SUCCESS", ["cond:S", "do:S"])],
    ),
    (
        "gtest_while_do_else WhileDoElseTest.ConditionChangeDuringRunning (do halted)",
        xml(
            f"<WhileDoElse>{leaf('cond', 'S,F')}{leaf('do', 'R')}{leaf('else', 'R')}</WhileDoElse>"
        ),
        {},
        [("RUNNING", ["cond:S", "do:R"]), ("RUNNING", ["cond:F", "do:halt", "else:R"])],
    ),
    (
        "gtest_while_do_else WhileDoElseTest.ConditionFalse_TwoChildren",
        xml(f"<WhileDoElse>{leaf('cond', 'F')}{leaf('do', 'S')}</WhileDoElse>"),
        {},
        [("FAILURE", ["cond:F"])],
    ),
    (
        "TryCatch: a failing try block runs the catch block, then FAILURE",
        xml(f"<TryCatch>{leaf('a', 'S')}{leaf('b', 'F')}{leaf('catch', 'R,S')}</TryCatch>"),
        {},
        [("RUNNING", ["a:S", "b:F", "catch:R"]), ("FAILURE", ["catch:S"])],
    ),
    (
        "AsyncSequence yields after each child that succeeded at once; tick_once re-ticks",
        xml(
            "<ReactiveSequence>"
            + leaf("guard", "S")
            + "<AsyncSequence>"
            + leaf("a", "S")
            + leaf("b", "S")
            + "</AsyncSequence></ReactiveSequence>"
        ),
        {},
        [("SUCCESS", ["guard:S", "a:S", "guard:S", "b:S"])],
    ),
]


@pytest.mark.parametrize(("title", "tree", "board", "expected"), CASES, ids=[c[0] for c in CASES])
def test_btcpp_control_ticks(title: str, tree: str, board: dict, expected: list) -> None:
    log, built = run_xml(tree, len(expected), board)
    print(title, built.render(), sep="\n")
    assert log == expected


def test_switch_halts_the_running_case_when_the_variable_changes() -> None:
    """gtest_switch SwitchTest.CaseSwitchToDefault: a new match halts the RUNNING case."""
    log, tree = run_xml(SWITCH3, 1, {"my_var": "1"})
    assert log == [("RUNNING", ["action_1:R"])]
    tree.blackboard["my_var"] = "no match"
    assert tree.tick_once().name == "RUNNING"
    assert tree.context.take() == ["action_1:halt", "action_default:R"]


def test_sequence_with_memory_yields_between_synchronous_children() -> None:
    """BT.CPP's SequenceWithMemory returns RUNNING (and wakes the tree) after a child that
    succeeded at once: ``tick_exactly_once`` sees it, ``tick_once`` ticks again at once."""
    tree_xml = xml(f"<SequenceWithMemory>{leaf('a', 'S')}{leaf('b', 'S')}</SequenceWithMemory>")
    log, _ = run_xml(tree_xml, 2, exactly_once=True)
    assert log == [("RUNNING", ["a:S"]), ("SUCCESS", ["b:S"])]
    log, _ = run_xml(tree_xml, 1)
    assert log == [("SUCCESS", ["a:S", "b:S"])]
