"""Fallback, AsyncFallback and ReactiveFallback, as BehaviorTree.CPP v4 ticks them
(``src/controls/fallback_node.cpp``, ``reactive_fallback.cpp``): the mirror images of
Sequence, AsyncSequence and ReactiveSequence, with SUCCESS and FAILURE swapped (see
:mod:`mdrlbt.bt.sequences` for SKIPPED children and wake-ups).
"""

from __future__ import annotations

from mdrlbt.bt.node import ControlNode
from mdrlbt.bt.sequences import child_returned_idle
from mdrlbt.bt.status import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS, Status


class Fallback(ControlNode):
    """Ticks children in order until one succeeds; resumes at the RUNNING child."""

    __slots__ = ("_index", "_skipped")
    asynchronous = False

    def setup(self) -> None:
        self._index = 0
        self._skipped = 0

    def execute_tick(self) -> Status:
        children = self.children
        count = len(children)
        if self.status is IDLE:
            self._skipped = 0
        self.status = RUNNING
        while self._index < count:
            child = children[self._index]
            previous = child.status
            status = child.execute_tick()
            if status is RUNNING:
                return RUNNING
            if status is SUCCESS:
                self.halt_children(0)
                self._index = 0
                self.status = SUCCESS
                return SUCCESS
            self._index += 1
            if status is FAILURE:
                if self.asynchronous and previous is IDLE and self._index < count:
                    self.tree.emit_wake_up()
                    return RUNNING
            elif status is SKIPPED:
                self._skipped += 1
            else:
                raise child_returned_idle(self)
        all_skipped = self._skipped == count
        self.halt_children(0)
        self._index = 0
        self._skipped = 0
        if all_skipped:
            return SKIPPED
        self.status = FAILURE
        return FAILURE

    def halt(self) -> None:
        self._index = 0
        self._skipped = 0
        ControlNode.halt(self)


class AsyncFallback(Fallback):
    """A Fallback that yields (RUNNING plus a wake-up) after each child that failed at once."""

    __slots__ = ()
    asynchronous = True


class ReactiveFallback(ControlNode):
    """Restarts from the first child on every tick; a RUNNING child halts all the others,
    and a success of any child resets them all."""

    __slots__ = ()

    def execute_tick(self) -> Status:
        self.status = RUNNING
        all_skipped = True
        children = self.children
        for index, child in enumerate(children):
            status = child.execute_tick()
            if status is RUNNING:
                for other in children:
                    if other is not child:
                        if other.status is RUNNING:
                            other.halt()
                        other.status = IDLE
                return RUNNING
            if status is SUCCESS:
                self.halt_children(0)
                self.status = SUCCESS
                return SUCCESS
            if status is SKIPPED:
                self.halt_child(index)
            elif status is FAILURE:
                all_skipped = False
            else:
                raise child_returned_idle(self)
        self.halt_children(0)
        if all_skipped:
            return SKIPPED
        self.status = FAILURE
        return FAILURE
