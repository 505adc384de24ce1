"""A warning for loops that never give the tick back: ``Repeat num_cycles="-1"`` (or
``RetryUntilSuccessful num_attempts="-1"``) over a child that completes in the tick it starts.

BehaviorTree.CPP re-ticks such a loop at once after every cycle (``tickOnce`` follows the
wake-up it asks for), so one tick of the tree never returns; this tool does the same, on
purpose. A child that can wait (``Sleep``, ``Delay``, ``MoveTo``, a learning node, any
custom action) returns RUNNING and gives the tick back, so only children made of nodes
that never wait are warned about.
"""

from __future__ import annotations

from mdrlbt.bt.registry import Category
from mdrlbt.compiler.context import CheckContext
from mdrlbt.dsl.diagnostics import Diagnostic, Severity
from mdrlbt.dsl.model import NodeDoc

ENDLESS_LOOPS = {
    "Repeat": ("num_cycles", "SUCCESS", "FAILURE"),
    "RetryUntilSuccessful": ("num_attempts", "FAILURE", "SUCCESS"),
}
"""Loop kinds: the port whose -1 means forever, the child status that loops again, and the
one that ends the loop."""
NEVER_WAITING = frozenset(
    {
        "AlwaysSuccess",
        "AlwaysFailure",
        "Script",
        "SetBlackboard",
        "UnsetBlackboard",
        "Sequence",
        "Fallback",
        "ReactiveSequence",
        "ReactiveFallback",
        "SequenceWithMemory",
        "AsyncSequence",
        "AsyncFallback",
        "IfThenElse",
        "WhileDoElse",
        "TryCatch",
        "Inverter",
        "ForceSuccess",
        "ForceFailure",
        "RunOnce",
        "Precondition",
        "Timeout",
        "SkipUnlessUpdated",
        "Repeat",
        "RetryUntilSuccessful",
        "SubTree",
    }
)
"""Built-in kinds that never return RUNNING unless a node below them does (conditions too)."""


def _never_waits(ctx: CheckContext, node: NodeDoc) -> bool:
    """Whether nothing in ``node``'s subtree (SubTrees expanded) can return RUNNING."""
    stack, seen = [node], set()
    while stack:
        current = stack.pop()
        node_type = ctx.node_type(current.kind)
        if node_type is None or ctx.registry.get(current.kind) is None:
            return False  # a kind declared only in the file: it may wait
        if node_type.category is not Category.CONDITION and current.kind not in NEVER_WAITING:
            return False
        if current.kind == "SubTree":
            subtree = ctx.doc.trees.get(current.attr("ID") or "")
            if subtree is None or id(subtree) in seen:
                return False
            seen.add(id(subtree))
            stack.append(subtree)
        stack.extend(current.children)
    return True


def check_endless_loops(ctx: CheckContext) -> None:
    for node in ctx.doc.walk():
        loop = ENDLESS_LOOPS.get(node.kind)
        if loop is None or len(node.children) != 1:
            continue
        port, again, ends = loop
        attribute = node.attrs.get(port)
        if attribute is None or attribute.value.strip() != "-1":
            continue
        if not _never_waits(ctx, node.children[0]):
            continue
        ctx.diagnostics.append(
            Diagnostic(
                attribute.pos,
                f"{node.kind} {port}=-1 over a child that never returns RUNNING: after each "
                f"{again} it runs the child again within the same tick, so the tick does not "
                f"return until the child returns {ends} (as in BehaviorTree.CPP)",
                f"give {port} a count, or put a node that waits (Sleep, Delay) in the child",
                "loop.endless",
                Severity.WARNING,
            )
        )
