"""Clocks the timed nodes (Timeout, Delay, Sleep) read: a zero-argument callable returning
seconds. BehaviorTree.CPP runs their timers on a thread with wall time; here each timed node
reads ``tree.clock()`` when ticked, so a simulated clock makes a run reproducible.

To tick a tree with a fixed period of simulated time per tick (what ``mdrlbt tick
--period-ms 100`` does)::

    clock = ManualClock()
    tree = blueprint.instantiate(clock=clock)
    for _ in range(ticks):
        clock.advance_ms(100)
        status = tree.tick_once()

or, equivalently, ``tick_periodically(tree, clock, period_ms=100, ticks=ticks)``, which
returns the root status of every tick.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from mdrlbt.bt.status import Status
    from mdrlbt.bt.tree import Tree

Clock = Callable[[], float]
wall_clock: Clock = time.monotonic


class ManualClock:
    """A clock advanced by hand: ``clock.advance(0.5)`` or ``clock.advance_ms(100)``."""

    __slots__ = ("now",)

    def __init__(self, start: float = 0.0) -> None:
        self.now = start

    def __call__(self) -> float:
        return self.now

    def advance(self, seconds: float) -> None:
        self.now += seconds

    def advance_ms(self, milliseconds: float) -> None:
        self.now += milliseconds / 1000.0


def tick_periodically(tree: Tree, clock: ManualClock, period_ms: float, ticks: int) -> list[Status]:
    """Tick ``tree`` ``ticks`` times, advancing ``clock`` by ``period_ms`` before each tick
    (the tree must have been instantiated with ``clock``). Returns each tick's root status."""
    if tree.clock is not clock:
        raise ValueError("tick_periodically: the tree was not instantiated with this clock")
    statuses: list[Status] = []
    for _ in range(ticks):
        clock.advance_ms(period_ms)
        statuses.append(tree.tick_once())
    return statuses
