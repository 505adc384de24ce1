"""Where a brain's observations come from: one ``Observer`` per kind of requesting node.

Nodes that share a brain may observe differently (three ``Learn`` nodes of one navigator brain
each see their own target), so a brain keeps the observer of every slot and gathers the rows
of one batch observer by observer, each with one numpy call over all the copies it serves.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np


class Observer(Protocol):
    """Writes the observation rows of the given copies: ``out[i] = obs(copies[i])``."""

    size: int

    def gather(self, copies: np.ndarray, out: np.ndarray) -> None: ...


class ArrayObserver:
    """Rows of a ``[copies, size]`` array the world keeps up to date (tests, simple worlds)."""

    def __init__(self, rows: np.ndarray) -> None:
        self.rows = rows
        self.size = int(rows.shape[1])

    def gather(self, copies: np.ndarray, out: np.ndarray) -> None:
        np.take(self.rows, copies, axis=0, out=out)


class EmptyObserver:
    """No observation of the world (an option node that sees only which children are left)."""

    size = 0

    def gather(self, copies: np.ndarray, out: np.ndarray) -> None:
        return
