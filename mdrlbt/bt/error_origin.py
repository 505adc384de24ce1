"""Which node a runtime error came from, so a command can report it at that node's place in
the tree file (``mdrlbt tick``).

Only trees instantiated to report origins pay for it: their nodes are made from a subclass
(:func:`reporting_origin`, one per class) whose ``execute_tick`` and ``halt`` mark a
runtime error passing through them with the node. The innermost node marks it first: the
nodes above it, through which it then passes, leave the mark as it is.
"""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING

from mdrlbt.bt.errors import TickError
from mdrlbt.bt.ports import ConversionError
from mdrlbt.bt.status import Status

if TYPE_CHECKING:
    from mdrlbt.bt.node import TreeNode

RUNTIME_ERRORS = (TickError, ConversionError)
"""What a node raises while ticking on bad values (not on bugs): these name the node."""


def _mark(error: Exception, node: object) -> None:
    if getattr(error, "origin", None) is None:
        error.origin = node  # type: ignore[attr-defined]


class _OriginMixin:
    __slots__ = ()

    def execute_tick(self) -> Status:
        try:
            return super().execute_tick()  # type: ignore[misc]
        except RUNTIME_ERRORS as error:
            _mark(error, self)
            raise

    def halt(self) -> None:
        try:
            super().halt()  # type: ignore[misc]
        except RUNTIME_ERRORS as error:
            _mark(error, self)
            raise


@cache
def reporting_origin(node_class: type) -> type:
    """``node_class`` extended to mark the runtime errors it raises with itself."""
    return type(
        node_class.__name__,
        (_OriginMixin, node_class),
        {"__slots__": (), "__module__": node_class.__module__},
    )


def error_origin(error: BaseException) -> TreeNode | None:
    """The node that raised ``error`` in a tree that reports origins, else ``None``."""
    return getattr(error, "origin", None)
