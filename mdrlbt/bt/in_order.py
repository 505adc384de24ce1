"""The loops that Sequence and Fallback (and their async, memory and reactive forms) share,
as BehaviorTree.CPP v4 ticks them (``src/controls/sequence_node.cpp``,
``fallback_node.cpp``, ``sequence_with_memory_node.cpp``, ``reactive_sequence.cpp``,
``reactive_fallback.cpp``).

A Fallback is a Sequence with SUCCESS and FAILURE swapped, so each loop is written once and
parameterized by ``stops_on`` (the child status that ends the tick with that status: FAILURE
for a Sequence, SUCCESS for a Fallback) and ``passes_on`` (the status that moves on to the
next child and, once all children have returned it or SKIPPED, ends the tick with it).
See :mod:`mdrlbt.bt.sequences` for SKIPPED children and wake-ups.
"""

from __future__ import annotations

from typing import ClassVar

from mdrlbt.bt.errors import TickError
from mdrlbt.bt.node import ControlNode
from mdrlbt.bt.status import IDLE, RUNNING, SKIPPED, Status


def child_returned_idle(node: ControlNode) -> TickError:
    return TickError(f"{node.label}: a child returned IDLE (a child must never return IDLE)")


class InOrderControl(ControlNode):
    """Ticks children in order and resumes at the RUNNING child. A child returning
    ``stops_on`` ends the tick with it: the index goes back to the first child, or, with
    ``restarts_on_stop`` off (SequenceWithMemory), stays at that child. With ``asynchronous``
    the node yields (RUNNING plus a wake-up) after each child that returned ``passes_on`` at
    once (from IDLE)."""

    __slots__ = ("_index", "_skipped")
    passes_running = True
    stops_on: ClassVar[Status]
    passes_on: ClassVar[Status]
    asynchronous: ClassVar[bool] = False
    restarts_on_stop: ClassVar[bool] = True

    def setup(self) -> None:
        self._index = 0
        self._skipped = 0

    def execute_tick(self) -> Status:
        children = self.children
        count = len(children)
        stops_on = self.stops_on
        passes_on = self.passes_on
        if self.status is IDLE:
            self._skipped = 0
        self.status = RUNNING
        while self._index < count:
            child = children[self._index]
            previous = child.status
            status = child.execute_tick()
            if status is RUNNING:
                return RUNNING
            if status is stops_on:
                if self.restarts_on_stop:
                    self.halt_children(0)
                    self._index = 0
                else:
                    self.halt_children(self._index)
                self.status = stops_on
                return stops_on
            self._index += 1
            if status is passes_on:
                if self.asynchronous and previous is IDLE and self._index < count:
                    self.tree.emit_wake_up()
                    return RUNNING
            elif status is SKIPPED:
                self._skipped += 1
            else:
                raise child_returned_idle(self)
        return self.finish_pass(count, passes_on)

    def finish_pass(self, counted: int, passed: Status) -> Status:
        """End a tick after the last child: reset all children and the loop state, and
        return SKIPPED when all ``counted`` children were skipped, else ``passed``."""
        all_skipped = self._skipped == counted
        self.halt_children(0)
        self._index = 0
        self._skipped = 0
        if all_skipped:
            return SKIPPED
        self.status = passed
        return passed

    def halt(self) -> None:
        self._index = 0
        self._skipped = 0
        ControlNode.halt(self)


class ReactiveControl(ControlNode):
    """Restarts from the first child on every tick. A RUNNING child halts all the others; a
    child returning ``stops_on`` resets them all and ends the tick with it; a SKIPPED child is
    reset so it can be skipped again."""

    __slots__ = ()
    stops_on: ClassVar[Status]
    passes_on: ClassVar[Status]

    def execute_tick(self) -> Status:
        self.status = RUNNING
        all_skipped = True
        children = self.children
        stops_on = self.stops_on
        passes_on = self.passes_on
        for index, child in enumerate(children):
            status = child.execute_tick()
            if status is RUNNING:
                for other in children:
                    if other is not child:
                        if other.status is RUNNING:
                            other.halt()
                        other.status = IDLE
                return RUNNING
            if status is stops_on:
                self.halt_children(0)
                self.status = stops_on
                return stops_on
            if status is SKIPPED:
                self.halt_child(index)
            elif status is passes_on:
                all_skipped = False
            else:
                raise child_returned_idle(self)
        self.halt_children(0)
        if all_skipped:
            return SKIPPED
        self.status = passes_on
        return passes_on
