"""SubTree blackboard scoping (BT.CPP v4): own blackboard, remapped ports share the parent's
entry, ``{=}``, literal values, ``_autoremap``, ``@`` root entries; and very deep trees."""

from __future__ import annotations

import re

import pytest

from mdrlbt.bt.errors import TickError
from mdrlbt.bt.status import FAILURE, SUCCESS
from mdrlbt.compiler import check, compile_tree
from mdrlbt.testing import Recorder, document, node, scripted_registry


def tick_main(main, **trees):  # noqa: ANN001, ANN201
    tree = compile_tree(document(main, trees), scripted_registry()).instantiate(context=Recorder())
    status = tree.tick_once()
    print(tree)
    return status, tree


def script(code: str):  # noqa: ANN201
    return node("Script", code=code)


CASES = [
    (
        "a remapped port is the parent's entry",
        node("Sequence", script("goal := 5"), node("SubTree", ID="Sub", target="{goal}")),
        {"Sub": script("target += 1; local := 1")},
        {"goal": 6},
    ),
    (
        "{=} remaps to the same name",
        node("Sequence", script("goal := 5"), node("SubTree", ID="Sub", goal="{=}")),
        {"Sub": script("goal *= 2")},
        {"goal": 10},
    ),
    (
        "a literal sets the subtree's entry to that text",
        node("SubTree", ID="Sub", target="7"),
        {"Sub": node("SetBlackboard", value="{target}", output_key="@seen")},
        {"seen": "7"},
    ),
    (
        "_autoremap shares every entry but private ones",
        node("SubTree", ID="Sub", _autoremap="true"),
        {"Sub": script("made := 1; _private := 2")},
        {"made": 1},
    ),
    (
        "@key writes the root blackboard from a nested subtree",
        node("SubTree", ID="Outer"),
        {"Outer": node("SubTree", ID="Inner"), "Inner": script("@shared := 3; mine := 4")},
        {"shared": 3},
    ),
]


@pytest.mark.parametrize(
    ("title", "main", "trees", "root_entries"), CASES, ids=[c[0] for c in CASES]
)
def test_subtree_scoping(title: str, main, trees, root_entries) -> None:  # noqa: ANN001
    status, tree = tick_main(main, **trees)
    assert status is SUCCESS
    assert tree.blackboard.as_dict() == root_entries


def test_subtree_ports_of_two_instances_are_separate() -> None:
    main = node(
        "Sequence",
        script("a := 1; b := 10"),
        node("SubTree", ID="Inc", value="{a}"),
        node("SubTree", ID="Inc", value="{b}"),
        node("SubTree", ID="Inc", value="{b}"),
    )
    _status, tree = tick_main(main, Inc=script("value += 1"))
    assert tree.blackboard.as_dict() == {"a": 2, "b": 12}


def test_subtree_status_follows_its_root() -> None:
    status, _tree = tick_main(node("SubTree", ID="Sub"), Sub=node("AlwaysFailure"))
    assert status is FAILURE


def test_reading_an_unset_port_entry_names_the_port() -> None:
    main = node("RetryUntilSuccessful", node("AlwaysFailure"), num_attempts="{tries}")
    with pytest.raises(
        TickError,
        match="^"
        + re.escape("port 'num_attempts' reads blackboard entry 'tries', which has no value yet")
        + "$",
    ):
        tick_main(main)


def test_port_entries_holding_text_are_converted() -> None:
    main = node(
        "Sequence",
        script("tries := '2'"),
        node(
            "RetryUntilSuccessful", node("Scripted", name="a", statuses="F"), num_attempts="{tries}"
        ),
    )
    status, tree = tick_main(main)
    assert status is FAILURE
    assert tree.context.take() == ["a:F", "a:F"]


DEPTH = 10_000


def deep_inverters(depth: int):  # noqa: ANN201
    root = node("AlwaysSuccess")
    for _ in range(depth - 1):
        root = node("Inverter", root)
    return root


def test_a_tree_ten_thousand_levels_deep_checks_builds_and_ticks() -> None:
    doc = document(deep_inverters(DEPTH))
    assert check(doc) == []
    tree = compile_tree(doc).instantiate()
    assert tree.depth == DEPTH
    expected = SUCCESS if (DEPTH - 1) % 2 == 0 else FAILURE
    assert tree.tick_once() is expected
    tree.halt()
    assert tree.render().count("\n") == DEPTH - 1
