"""Errors raised while a tree runs (bad input is reported before, by the compiler)."""

from __future__ import annotations


class TickError(RuntimeError):
    """A node could not be ticked: a script read an unset entry, a port held a value of the
    wrong type, a learning node was ticked outside training, ... The message names the node."""
