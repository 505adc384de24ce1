"""Check that no two nodes can drive the agent at the same time.

A node type with ``drives`` set (``Learn``, ``MoveTo``) writes the copy's motion controls on
every tick it runs. A ``Parallel`` or ``ParallelAll`` ticks all its children in one tick, so
two of its branches that each hold such a node would both write the controls in the same
control step and only the last would count. Every other control node runs one child at a
time (the reactive ones halt a later running child before ticking an earlier one), so the
branches of a parallel node are the only place this can happen. SubTrees are followed.
"""

from __future__ import annotations

from mdrlbt.compiler.context import CheckContext, node_label
from mdrlbt.dsl.model import NodeDoc

CONCURRENT_KINDS = frozenset({"Parallel", "ParallelAll"})


def _first_driver(ctx: CheckContext, branch: NodeDoc) -> NodeDoc | None:
    """The first node of ``branch`` (SubTrees expanded) whose type drives the agent."""
    for node in ctx.doc.walk_expanded(branch):
        node_type = ctx.node_type(node.kind)
        if node_type is not None and node_type.drives:
            return node
    return None


def check_concurrent_drivers(ctx: CheckContext) -> None:
    for node in ctx.doc.walk():
        if node.kind not in CONCURRENT_KINDS:
            continue
        first: NodeDoc | None = None
        for branch in node.children:
            driver = _first_driver(ctx, branch)
            if driver is None:
                continue
            if first is None:
                first = driver
                continue
            ctx.error(
                driver.pos,
                f"{node_label(driver)} and {node_label(first)} (line {first.pos.line}) both "
                f"drive the agent and would run at once under {node.kind} (line "
                f"{node.pos.line}); only one node may set the controls at a time",
                "run them one after the other under a Sequence or Fallback, or keep a single "
                f"driving branch in the {node.kind}",
                "tree.concurrent_drivers",
            )
