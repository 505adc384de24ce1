"""Compiler diagnostics, each pinned to its text and position (file:line:col).

Documents come from ``mdrlbt.testing.document``: node k (pre-order) is on line k + 1,
attributes follow ``<Kind`` on their node's line, an attribute's column is where its value
starts."""

from __future__ import annotations

import re

import pytest

from mdrlbt.compiler import check, compile_tree
from mdrlbt.dsl.diagnostics import DiagnosticError
from mdrlbt.testing import document, node, scripted_registry

OK = node("AlwaysSuccess")

CASES = [
    (
        "unknown node type with a suggestion",
        node("Sequence", node("Sequense", OK)),
        {},
        ["tree.xml:3:1: error: unknown node type 'Sequense' (did you mean 'Sequence'?)"],
    ),
    (
        "unknown node type without a suggestion",
        node("Zzyzx"),
        {},
        [
            "tree.xml:2:1: error: unknown node type 'Zzyzx' "
            "(register it with @register_node or declare it in TreeNodesModel)"
        ],
    ),
    (
        "decorator with two children",
        node("Inverter", OK, node("AlwaysFailure")),
        {},
        ["tree.xml:2:1: error: Inverter takes exactly one child, got 2"],
    ),
    (
        "decorator without a child",
        node("Inverter"),
        {},
        ["tree.xml:2:1: error: Inverter takes exactly one child, got 0"],
    ),
    (
        "leaf with a child",
        node("AlwaysSuccess", node("AlwaysFailure")),
        {},
        ["tree.xml:2:1: error: AlwaysSuccess takes no children, got 1"],
    ),
    (
        "composite without children",
        node("Sequence"),
        {},
        ["tree.xml:2:1: error: Sequence needs at least 1 child, got 0"],
    ),
    (
        "unknown port with a suggestion",
        node("RetryUntilSuccessful", OK, num_attempt="3"),
        {},
        [
            "tree.xml:2:1: error: RetryUntilSuccessful: missing required port 'num_attempts' "
            '(add num_attempts="...": Attempts; -1: forever.)',
            "tree.xml:2:36: error: RetryUntilSuccessful: unknown port 'num_attempt' "
            "(did you mean 'num_attempts'? valid ports: 'num_attempts')",
        ],
    ),
    (
        "port on a node without ports",
        node("Sequence", OK, speed="3"),
        {},
        ["tree.xml:2:18: error: Sequence: unknown port 'speed' (it takes no ports)"],
    ),
    (
        "missing required port",
        node("Timeout", OK),
        {},
        [
            "tree.xml:2:1: error: Timeout: missing required port 'msec' "
            '(add msec="...": Milliseconds the child may stay RUNNING.)'
        ],
    ),
    (
        "integer port given a word",
        node("RetryUntilSuccessful", OK, num_attempts="three"),
        {},
        [
            "tree.xml:2:37: error: RetryUntilSuccessful: port 'num_attempts' "
            "expects an integer, got 'three'"
        ],
    ),
    (
        "boolean port",
        node("RunOnce", OK, then_skip="yes"),
        {},
        [
            "tree.xml:2:21: error: RunOnce: port 'then_skip' expects a boolean "
            "(true or false), got 'yes'"
        ],
    ),
    (
        "status port",
        node("Precondition", OK, if_="true", else_="MAYBE"),
        {},
        [
            "tree.xml:2:31: error: Precondition: port 'else' expects one of "
            "SUCCESS, FAILURE, RUNNING, SKIPPED, got 'MAYBE'"
        ],
    ),
    (
        "blackboard references are accepted for any port",
        node("RetryUntilSuccessful", OK, num_attempts="{tries}"),
        {},
        [],
    ),
    (
        "script syntax error at its column",
        node("Script", code="x := 1 +* 2"),
        {},
        [
            "tree.xml:2:23: error: Script: script in port 'code': "
            "expected a value, a name or '(', found '*'"
        ],
    ),
    (
        "precondition script syntax error",
        node("AlwaysSuccess", _skipIf="a &&"),
        {},
        [
            "tree.xml:2:29: error: AlwaysSuccess: script in '_skipIf': "
            "expected a value, a name or '(', found end of script"
        ],
    ),
    (
        "parallel success_count beyond its children",
        node("Parallel", OK, OK, success_count="3"),
        {},
        [
            "tree.xml:2:26: error: Parallel: success_count 3 exceeds the number of children "
            "(2) (use a value from -3 to 2; -1 means all children)"
        ],
    ),
    (
        "parallel negative failure_count beyond its children",
        node("Parallel", OK, OK, failure_count="-4"),
        {},
        [],
    ),
    (
        "parallel all max_failures beyond its children",
        node("ParallelAll", OK, max_failures="2"),
        {},
        [
            "tree.xml:2:28: error: ParallelAll: max_failures 2 exceeds the number of children "
            "(1) (use a value from -2 to 1; -1 means all children)"
        ],
    ),
    (
        "unknown subtree ID",
        node("SubTree", ID="Grasp"),
        {"Grab": OK},
        [
            "tree.xml:2:14: error: SubTree: no tree with ID 'Grasp' "
            "(did you mean 'Grab'? trees in this file: 'main', 'Grab')"
        ],
    ),
    (
        "subtree recursion through two trees",
        node("SubTree", ID="A"),
        {"A": node("Sequence", node("SubTree", ID="B")), "B": node("SubTree", ID="A")},
        [
            "tree.xml:5:1: error: SubTree 'A' includes itself: A -> B -> A "
            "(a tree cannot contain itself; break the cycle)"
        ],
    ),
    (
        "subtree including itself",
        node("SubTree", ID="main"),
        {},
        [
            "tree.xml:2:1: error: SubTree 'main' includes itself: main -> main "
            "(a tree cannot contain itself; break the cycle)"
        ],
    ),
    (
        "every problem in one run, in file order",
        node(
            "Sequence",
            node("Timeout", OK),
            node("Repeat", OK, num_cycles="x"),
            node("Bogus"),
        ),
        {},
        [
            "tree.xml:3:1: error: Timeout: missing required port 'msec' "
            '(add msec="...": Milliseconds the child may stay RUNNING.)',
            "tree.xml:5:21: error: Repeat: port 'num_cycles' expects an integer, got 'x'",
            "tree.xml:7:1: error: unknown node type 'Bogus' "
            "(register it with @register_node or declare it in TreeNodesModel)",
        ],
    ),
]


@pytest.mark.parametrize(("title", "root", "trees", "expected"), CASES, ids=[c[0] for c in CASES])
def test_diagnostics(title: str, root, trees, expected: list[str]) -> None:  # noqa: ANN001
    diagnostics = check(document(root, trees), scripted_registry())
    assert [str(d) for d in diagnostics] == expected


def test_compile_tree_raises_every_diagnostic() -> None:
    doc = document(node("Sequence", node("Timeout", OK), node("Bogus")))
    with pytest.raises(DiagnosticError) as caught:
        compile_tree(doc)
    assert [d.code for d in caught.value.diagnostics] == ["port.missing", "node.unknown_type"]


def test_main_tree_must_exist() -> None:
    doc = document(OK)
    doc.main_tree = "mian"
    assert [str(d) for d in check(doc)] == [
        "tree.xml:1:1: error: no tree named 'mian' to execute "
        "(did you mean 'main'? trees in this file: 'main')"
    ]


def test_multiline_script_error_points_into_the_right_line() -> None:
    doc = document(node("Script", code="a := 1;\nb := (2"))
    assert [str(d) for d in check(doc)] == [
        "tree.xml:3:8: error: Script: script in port 'code': expected ')', found end of script"
    ]


def test_node_models_declare_custom_nodes() -> None:
    doc = document(node("Sequence", node("WaveHand", goal="{target}"), node("WaveHand", speed="1")))
    doc.node_models = {
        "WaveHand": {"category": "Action", "ports": {"goal": {"direction": "input"}}}
    }
    assert [str(d) for d in check(doc)] == [
        "tree.xml:4:1: error: WaveHand: missing required port 'goal' (add goal=\"...\")",
        "tree.xml:4:18: error: WaveHand: unknown port 'speed' (valid ports: 'goal')",
    ]


def test_declared_only_nodes_refuse_to_tick() -> None:
    doc = document(node("WaveHand"))
    doc.node_models = {"WaveHand": {"category": "Action", "ports": {}}}
    tree = compile_tree(doc).instantiate()
    message = (
        "WaveHand is declared in TreeNodesModel but no implementation is registered: "
        "register a node class for it with @register_node"
    )
    from mdrlbt.bt.errors import TickError

    with pytest.raises(TickError, match=f"^{re.escape(message)}$"):
        tree.tick_once()
