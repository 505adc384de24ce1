"""``mdrlbt tick``: tick a logic-only tree against a manual clock and report every tick.

The tree's clock starts at 0 and moves ``period_ms`` after each tick, so Sleep, Delay and
Timeout behave the same on every run (tick ``n`` happens at ``(n - 1) * period_ms``). An
error the runtime raises while ticking (:class:`~mdrlbt.bt.errors.TickError`: a script
reading an unset entry, a port holding text of the wrong type, a learning node outside
training) ends the run with a diagnostic at the node that raised it.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import TracebackType
from typing import TYPE_CHECKING, Any

from mdrlbt.dsl.diagnostics import Diagnostic

if TYPE_CHECKING:
    from mdrlbt.bt.blackboard import Blackboard
    from mdrlbt.bt.tree import Tree
    from mdrlbt.compiler import Blueprint
    from mdrlbt.dsl.model import NodeDoc, TreeDocument


@dataclass(frozen=True, slots=True)
class TickRecord:
    index: int
    seconds: float
    status: str

    def __str__(self) -> str:
        return f"tick {self.index} (t={self.seconds:.3f} s): {self.status}"

    def as_json(self) -> dict[str, object]:
        return {"tick": self.index, "time": self.seconds, "status": self.status}


def nodes_in_build_order(doc: TreeDocument) -> list[NodeDoc]:
    """The document's nodes in the order ``compile_tree`` builds them (post-order, every
    ``SubTree`` expanded before the SubTree node itself), so index ``i`` is ``tree.nodes[i]``."""
    order: list[NodeDoc] = []
    stack: list[tuple[NodeDoc, bool]] = [(doc.root, False)]
    while stack:
        node, expanded = stack.pop()
        if expanded:
            order.append(node)
            continue
        stack.append((node, True))
        if node.kind == "SubTree":
            subtree = doc.trees.get(node.attr("ID") or "")
            if subtree is not None:
                stack.append((subtree, False))
        else:
            stack.extend((child, False) for child in reversed(node.children))
    return order


def raising_node_index(tree: Tree, traceback: TracebackType | None) -> int | None:
    """The index in ``tree.nodes`` of the innermost node whose method raised."""
    index_of = {id(node): i for i, node in enumerate(tree.nodes)}
    found: int | None = None
    while traceback is not None:
        owner: Any = traceback.tb_frame.f_locals.get("self")
        if owner is not None and id(owner) in index_of:
            found = index_of[id(owner)]
        traceback = traceback.tb_next
    return found


def _error_diagnostic(
    doc: TreeDocument, tree: Tree, record: TickRecord, error: Exception
) -> Diagnostic:
    order = nodes_in_build_order(doc)
    index = raising_node_index(tree, error.__traceback__)
    known = index is not None and len(order) == len(tree.nodes)
    node = order[index] if known and index is not None else doc.root
    return Diagnostic(
        node.pos,
        f"tick {record.index} (t={record.seconds:.3f} s): {error}",
        "the tree stopped here; fix the node or give the entry with --blackboard key=value",
        "tick.runtime",
    )


def run_ticks(
    doc: TreeDocument,
    blueprint: Blueprint,
    blackboard: Blackboard,
    ticks: int,
    period_ms: float,
) -> tuple[list[TickRecord], Diagnostic | None]:
    """Tick the main tree ``ticks`` times; the records of the ticks that completed and the
    diagnostic of the runtime error that stopped the run, if one did."""
    from mdrlbt.bt.errors import TickError
    from mdrlbt.bt.ports import ConversionError
    from mdrlbt.bt.tree import ManualClock

    clock = ManualClock()
    tree = blueprint.instantiate(blackboard=blackboard, clock=clock)
    records: list[TickRecord] = []
    for index in range(1, ticks + 1):
        clock.now = (index - 1) * period_ms / 1000.0
        try:
            status = tree.tick_once()
        except (TickError, ConversionError) as error:
            failed = TickRecord(index, clock.now, "ERROR")
            return records, _error_diagnostic(doc, tree, failed, error)
        records.append(TickRecord(index, clock.now, status.name))
    return records, None
