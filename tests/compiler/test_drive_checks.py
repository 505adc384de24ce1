"""Two nodes that drive the agent must not run at once: only the branches of a Parallel or
ParallelAll do, SubTrees included (``mdrlbt.compiler.drive_checks``)."""

from __future__ import annotations

from mdrlbt.bt.node import ActionNode
from mdrlbt.bt.registry import PortSpec, Registry, register_node
from mdrlbt.compiler import check
from mdrlbt.testing import document, node, scripted_registry

OK = node("AlwaysSuccess")


def driving_registry() -> Registry:
    registry = scripted_registry()

    @register_node("Drive", ports=(PortSpec("to", str, default=""),), drives=True,
                   registry=registry)  # fmt: skip
    class Drive(ActionNode):
        """Sets the controls while running."""

    return registry


def messages(root, trees=None) -> list[str]:  # noqa: ANN001
    return [str(d) for d in check(document(root, trees), driving_registry())]


def test_two_driving_branches_of_a_parallel_are_refused() -> None:
    root = node("Parallel", node("Drive", to="a"), node("Sequence", OK, node("Drive", to="b")))
    assert messages(root) == [
        "tree.xml:6:1: error: Drive and Drive (line 3) both drive the agent and would run at "
        "once under Parallel (line 2); only one node may set the controls at a time (run them "
        "one after the other under a Sequence or Fallback, or keep a single driving branch in "
        "the Parallel)"
    ]


def test_every_extra_driving_branch_is_reported_against_the_first() -> None:
    root = node("ParallelAll", node("Drive", name="left"), OK, node("Drive", name="right"),
                node("Inverter", node("Drive", name="back")))  # fmt: skip
    found = messages(root)
    assert len(found) == 2
    assert found[0].startswith("tree.xml:5:1: error: Drive 'right' and Drive 'left' (line 3)")
    assert found[1].startswith("tree.xml:7:1: error: Drive 'back' and Drive 'left' (line 3)")
    assert "under ParallelAll (line 2)" in found[1]


def test_a_driver_reached_through_a_subtree_counts() -> None:
    root = node("Parallel", node("Drive"), node("SubTree", ID="go"))
    found = messages(root, {"go": node("Sequence", OK, node("Drive", name="inner"))})
    assert [d.split(": error: ")[0] for d in found] == ["tree.xml:7:1"]
    assert "Drive 'inner' and Drive (line 3)" in found[0]


def test_one_driver_beside_conditions_and_sequential_drivers_are_fine() -> None:
    one = node("Parallel", node("Drive"), OK, node("AlwaysFailure"))
    sequential = node("Fallback", node("Drive"), node("ReactiveSequence", OK, node("Drive")))
    nested = node("Sequence", node("Parallel", node("Drive"), OK), node("Drive"))
    assert messages(one) == messages(sequential) == messages(nested) == []


def test_recursive_subtrees_do_not_hang_the_check() -> None:
    root = node("Parallel", node("SubTree", ID="loop"), node("Drive"))
    found = messages(root, {"loop": node("Sequence", node("SubTree", ID="loop"))})
    assert all("drive the agent" not in message for message in found)
