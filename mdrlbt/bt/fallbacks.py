"""Fallback, AsyncFallback and ReactiveFallback, as BehaviorTree.CPP v4 ticks them
(``src/controls/fallback_node.cpp``, ``reactive_fallback.cpp``): the mirror images of
Sequence, AsyncSequence and ReactiveSequence, with SUCCESS and FAILURE swapped (see
:mod:`mdrlbt.bt.sequences` for SKIPPED children and wake-ups).
"""

from __future__ import annotations

from mdrlbt.bt.in_order import InOrderControl, ReactiveControl
from mdrlbt.bt.status import FAILURE, SUCCESS


class Fallback(InOrderControl):
    """Ticks children in order until one succeeds; resumes at the RUNNING child."""

    __slots__ = ()
    stops_on = SUCCESS
    passes_on = FAILURE


class AsyncFallback(Fallback):
    """A Fallback that yields (RUNNING plus a wake-up) after each child that failed at once."""

    __slots__ = ()
    asynchronous = True


class ReactiveFallback(ReactiveControl):
    """Restarts from the first child on every tick; a RUNNING child halts all the others,
    and a success of any child resets them all."""

    __slots__ = ()
    stops_on = SUCCESS
    passes_on = FAILURE
