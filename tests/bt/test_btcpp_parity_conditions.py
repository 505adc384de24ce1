"""Tick-by-tick parity with BehaviorTree.CPP's gtests of pre/post-conditions, skipping and
subtree remapping (tests/gtest_preconditions.cpp, gtest_skipping.cpp, gtest_subtree.cpp).
BT.CPP's counting test leaves (TestA ...) are scripted leaves returning SUCCESS; a leaf that
was ticked shows up as ``name:S`` in the tick's events."""

from __future__ import annotations

import pytest

from mdrlbt.testing import run_xml


def xml(body: str, *subtrees: str) -> str:
    return (
        '<root BTCPP_format="4" main_tree_to_execute="MainTree">'
        f'<BehaviorTree ID="MainTree">{body}</BehaviorTree>{"".join(subtrees)}</root>'
    )


def leaf(name: str, statuses: str = "S", **conditions: str) -> str:
    attributes = "".join(f' {key}="{value}"' for key, value in conditions.items())
    return f'<Scripted name="{name}" statuses="{statuses}"{attributes}/>'


CASES = [
    (
        "gtest_preconditions Preconditions.Basic",
        xml(
            '<Sequence><Script code="A:=1"/>'
            + leaf("TestA", _successIf="A==1")
            + leaf("TestB", _successIf="A==2")
            + "<Fallback>"
            + leaf("TestC", _failureIf="A==1")
            + leaf("TestD", _failureIf="A!=1")
            + "</Fallback></Sequence>"
        ),
        {},
        [("SUCCESS", ["TestB:S", "TestD:S"])],
    ),
    (
        "gtest_preconditions PreconditionsDecorator.Integers",
        xml(
            '<Sequence><Script code="A:=1; B:=1; C:=3"/>'
            f'<Precondition if="A==B" else="FAILURE">{leaf("TestA")}</Precondition>'
            f'<Precondition if="A==C" else="SUCCESS">{leaf("TestB")}</Precondition>'
            f'<Precondition if="A!=C" else="FAILURE">{leaf("TestC")}</Precondition>'
            "</Sequence>"
        ),
        {},
        [("SUCCESS", ["TestA:S", "TestC:S"])],
    ),
    (
        "gtest_preconditions Preconditions.Issue533",
        xml(
            "<Sequence>"
            + leaf("A", _skipIf="A!=1")
            + leaf("B", _skipIf="A!=2", _onSuccess="A=1")
            + leaf("C", _skipIf="A!=3", _onSuccess="A=2")
            + "</Sequence>"
        ),
        {"A": 3},
        [("SUCCESS", ["C:S"]), ("SUCCESS", ["B:S"]), ("SUCCESS", ["A:S"])],
    ),
    (
        "gtest_skipping SkippingLogic.Sequence",
        xml(
            '<Sequence><Script code="A:=1"/>'
            + leaf("TestA", _successIf="A==2", _failureIf="A!=1", _skipIf="A==1")
            + leaf("TestB")
            + "</Sequence>"
        ),
        {},
        [("SUCCESS", ["TestB:S"])],
    ),
    (
        "gtest_skipping SkippingLogic.SkipAll",
        xml(
            "<Sequence>"
            + leaf("TestA", _skipIf="A==1")
            + leaf("TestB", _skipIf="A&lt;2")
            + leaf("TestC", _skipIf="A&gt;0")
            + "</Sequence>"
        ),
        {"A": 1},
        [("SKIPPED", [])],
    ),
    (
        "gtest_skipping SkippingLogic.SkipSubtree",
        xml(
            '<Sequence>{a}<Script code="data := true"/><SubTree ID="sub" _skipIf="data"/>'
            "</Sequence>".format(a=leaf("ActionA")),
            f'<BehaviorTree ID="sub">{leaf("ActionB")}</BehaviorTree>',
        ),
        {},
        [("SUCCESS", ["ActionA:S"])],
    ),
    (
        "gtest_skipping SkippingLogic.SkippingReactiveSequence (not skipped)",
        xml(
            '<ReactiveSequence><Script code=" value:=50 "/>'
            + leaf("TestA", _skipIf="value &lt; 25")
            + leaf("async", "R,S")
            + "</ReactiveSequence>"
        ),
        {},
        [("RUNNING", ["TestA:S", "async:R"]), ("SUCCESS", ["TestA:S", "async:S"])],
    ),
    (
        "gtest_skipping SkippingLogic.SkippingReactiveSequence (skipped)",
        xml(
            '<ReactiveSequence><Script code=" value:=10 "/>'
            + leaf("TestA", _skipIf="value &lt; 25")
            + leaf("async", "R,S")
            + "</ReactiveSequence>"
        ),
        {},
        [("RUNNING", ["async:R"]), ("SUCCESS", ["async:S"])],
    ),
    (
        "gtest_skipping SkippingLogic.ReactiveSingleChild",
        xml('<ReactiveSequence><AlwaysSuccess _skipIf=" flag==false "/></ReactiveSequence>'),
        {"flag": True},
        [("SUCCESS", []), ("SUCCESS", [])],
    ),
    (
        "a completed root is reset, so its preconditions are checked on the next tick",
        xml(leaf("a", _failureIf="A==1", _onFailure="A=0")),
        {"A": 1},
        [("FAILURE", []), ("SUCCESS", ["a:S"])],
    ),
]


@pytest.mark.parametrize(("title", "tree", "board", "expected"), CASES, ids=[c[0] for c in CASES])
def test_btcpp_condition_ticks(title: str, tree: str, board: dict, expected: list) -> None:
    log, built = run_xml(tree, len(expected), board)
    print(title, built.render(), sep="\n")
    assert log == expected


def test_while_false_halts_a_running_node_and_runs_on_halted() -> None:
    """gtest_preconditions Preconditions.WhileCallsOnHalt."""
    tree_xml = xml("<Sequence>" + leaf("K", "R", _while="A==1", _onHalted="B=69") + "</Sequence>")
    log, tree = run_xml(tree_xml, 1, {"A": 1, "B": 0})
    assert log == [("RUNNING", ["K:R"])]
    tree.blackboard["A"] = 0
    assert tree.tick_once().name == "SKIPPED"
    assert tree.context.take() == ["K:halt"]
    assert tree.blackboard["B"] == 69


def test_on_success_runs_before_post_and_post_skips_running() -> None:
    """TreeNode::checkPostConditions: _onSuccess, then _post, only when completed."""
    tree_xml = xml(leaf("a", "R,S", _onSuccess="x := 1", _post="x := x * 10"))
    _, tree = run_xml(tree_xml, 1, {"x": 5})
    assert tree.blackboard["x"] == 5
    tree.tick_once()
    assert tree.blackboard["x"] == 10


def test_a_control_whose_children_were_all_skipped_stays_running_as_in_btcpp() -> None:
    """BT.CPP's Sequence sets RUNNING before ticking and ``executeTick`` does not store
    SKIPPED, so the skipped Sequence is RUNNING; its parent halts it on reset (_onHalted)."""
    tree_xml = xml(
        '<Sequence><Sequence name="inner" _onHalted="halted := true">'
        + leaf("a", _skipIf="true")
        + "</Sequence>"
        + leaf("b", "R,S")
        + "</Sequence>"
    )
    log, tree = run_xml(tree_xml, 1, {"halted": False})
    assert log == [("RUNNING", ["b:R"])]
    inner = tree.root.children[0]
    assert inner.status.name == "RUNNING"
    assert tree.tick_once().name == "SUCCESS"
    assert tree.blackboard["halted"] is True


def test_subtree_port_remapping_writes_the_parent_entry() -> None:
    """gtest_subtree SubTree.GoodRemapping: a remapped port is the parent's entry."""
    tree_xml = xml(
        '<SubTree ID="Sub" target="{goal}"/>',
        '<BehaviorTree ID="Sub"><Script code="target := 42"/></BehaviorTree>',
    )
    log, tree = run_xml(tree_xml, 1)
    assert log == [("SUCCESS", [])]
    assert tree.blackboard["goal"] == 42


def test_subtree_autoremap_shares_entries_but_not_private_ones() -> None:
    """gtest_subtree SubTree.SubtreeIssue592-style _autoremap: public keys are shared."""
    tree_xml = xml(
        '<SubTree ID="Sub" _autoremap="true"/>',
        '<BehaviorTree ID="Sub"><Script code="shared := 1; _private := 2"/></BehaviorTree>',
    )
    _, tree = run_xml(tree_xml, 1)
    assert tree.blackboard["shared"] == 1
    assert "_private" not in tree.blackboard
