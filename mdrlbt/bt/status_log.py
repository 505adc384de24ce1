"""Every status change of a tree instance, as BehaviorTree.CPP's loggers see them.

BehaviorTree.CPP numbers a tree's nodes as it creates them, depth first from the main
tree's root with every SubTree's nodes right after the SubTree node (``Tree::getUID``, from
1), and its ``StatusChangeLogger`` is called on every change of a node's status, the
transitions to IDLE included when the logger asks for them (``FileLogger2`` does).
:func:`uids_in_order` gives the same numbering; :func:`watch_statuses` makes a tree report
every change of every node to a :class:`StatusLog`.

Nodes of this runtime set ``status`` directly (the hot path has no setter to call), so a
watched tree's nodes are switched to a subclass of their class (one per class, made once)
whose ``status`` is a property that notes each change: only watched trees pay for it, and
an unwatched tree runs exactly as before.
"""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING, Any

from mdrlbt.bt.node import TreeNode
from mdrlbt.bt.status import Status

if TYPE_CHECKING:
    from mdrlbt.bt.tree import Tree

_STATUS_SLOT: Any = TreeNode.status
"""The slot every node keeps its status in (a member descriptor of ``TreeNode``)."""


def uids_in_order(tree: Tree) -> list[TreeNode]:
    """The nodes of ``tree`` in BehaviorTree.CPP's creation order: node ``i`` has uid
    ``i + 1``."""
    ordered: list[TreeNode] = []
    stack = [tree.root]
    while stack:
        node = stack.pop()
        ordered.append(node)
        stack.extend(reversed(node.children))
    return ordered


class StatusLog:
    """Status changes as ``(uid, status)`` pairs in the order they happened, with the mark
    of the step each was made in (``mark``, set by whoever drives the tree)."""

    __slots__ = ("uid_of", "uids", "statuses", "marks", "mark")

    def __init__(self, uid_of: dict[int, int]) -> None:
        self.uid_of = uid_of
        """``id(node)`` -> uid."""
        self.uids: list[int] = []
        self.statuses: list[int] = []
        self.marks: list[int] = []
        self.mark = 0

    def note(self, node: TreeNode, status: Status) -> None:
        self.uids.append(self.uid_of[id(node)])
        self.statuses.append(int(status))
        self.marks.append(self.mark)

    def clear(self) -> None:
        self.uids.clear()
        self.statuses.clear()
        self.marks.clear()

    def __len__(self) -> int:
        return len(self.uids)


_LOGS: dict[int, StatusLog] = {}
"""The log of every watched node, by ``id(node)`` (nodes have slots, no room for more)."""


def _get_status(node: TreeNode) -> Status:
    return _STATUS_SLOT.__get__(node)  # type: ignore[no-any-return]


def _set_status(node: TreeNode, status: Status) -> None:
    if _STATUS_SLOT.__get__(node) is not status:
        _STATUS_SLOT.__set__(node, status)
        _LOGS[id(node)].note(node, status)


@cache
def _watched_class(node_class: type) -> type:
    return type(
        node_class.__name__,
        (node_class,),
        {
            "__slots__": (),
            "__module__": node_class.__module__,
            "status": property(_get_status, _set_status),
        },
    )


def watch_statuses(tree: Tree) -> StatusLog:
    """Make every node of ``tree`` note its status changes in the returned log (uids as
    :func:`uids_in_order`); :func:`unwatch` ends it."""
    nodes = uids_in_order(tree)
    log = StatusLog({id(node): uid for uid, node in enumerate(nodes, start=1)})
    for node in nodes:
        _LOGS[id(node)] = log
        node.__class__ = _watched_class(type(node))
    return log


def unwatch(tree: Tree) -> None:
    """Give ``tree``'s nodes back their own classes; their changes are no longer noted."""
    for node in uids_in_order(tree):
        if _LOGS.pop(id(node), None) is not None:
            node.__class__ = type(node).__mro__[1]
