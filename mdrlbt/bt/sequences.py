"""Sequence, ReactiveSequence and SequenceWithMemory, as BehaviorTree.CPP v4 ticks them
(``src/controls/sequence_node.cpp``, ``reactive_sequence.cpp``,
``sequence_with_memory_node.cpp``).

A child returning SKIPPED is passed over; when every child was skipped the node returns
SKIPPED. A node that returns SKIPPED stays IDLE (BT.CPP leaves it RUNNING by accident of
``setStatus(RUNNING)`` before the loop; its parent resets it anyway).
"""

from __future__ import annotations

from mdrlbt.bt.errors import TickError
from mdrlbt.bt.node import ControlNode
from mdrlbt.bt.status import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS, Status


def child_returned_idle(node: ControlNode) -> TickError:
    return TickError(f"{node.label}: a child returned IDLE (a child must never return IDLE)")


class Sequence(ControlNode):
    """Ticks children in order; resumes at the RUNNING child; FAILURE resets it to the first."""

    __slots__ = ("_index", "_skipped")

    def setup(self) -> None:
        self._index = 0
        self._skipped = 0

    def execute_tick(self) -> Status:
        children = self.children
        count = len(children)
        if self.status is IDLE:
            self._skipped = 0
        self.status = RUNNING
        index = self._index
        while index < count:
            status = children[index].execute_tick()
            if status is RUNNING:
                self._index = index
                return RUNNING
            if status is FAILURE:
                self.halt_children(0)
                self._index = 0
                self.status = FAILURE
                return FAILURE
            if status is SKIPPED:
                self._skipped += 1
            elif status is not SUCCESS:
                raise child_returned_idle(self)
            index += 1
        all_skipped = self._skipped == count
        self.halt_children(0)
        self._index = 0
        self._skipped = 0
        if all_skipped:
            self.status = IDLE
            return SKIPPED
        self.status = SUCCESS
        return SUCCESS

    def halt(self) -> None:
        self._index = 0
        self._skipped = 0
        ControlNode.halt(self)


class SequenceWithMemory(ControlNode):
    """Like Sequence, but a FAILURE does not reset the index: the next tick resumes at the
    child that failed (halting it and the later ones first)."""

    __slots__ = ("_index", "_skipped")

    def setup(self) -> None:
        self._index = 0
        self._skipped = 0

    def execute_tick(self) -> Status:
        children = self.children
        count = len(children)
        if self.status is IDLE:
            self._skipped = 0
        self.status = RUNNING
        index = self._index
        while index < count:
            status = children[index].execute_tick()
            if status is RUNNING:
                self._index = index
                return RUNNING
            if status is FAILURE:
                self._index = index
                self.halt_children(index)
                self.status = FAILURE
                return FAILURE
            if status is SKIPPED:
                self._skipped += 1
            elif status is not SUCCESS:
                raise child_returned_idle(self)
            index += 1
        all_skipped = self._skipped == count
        self.halt_children(0)
        self._index = 0
        self._skipped = 0
        if all_skipped:
            self.status = IDLE
            return SKIPPED
        self.status = SUCCESS
        return SUCCESS


class ReactiveSequence(ControlNode):
    """Restarts from the first child on every tick. When a child is RUNNING every other child
    is halted (so a RUNNING later child is halted when an earlier one becomes RUNNING, and
    all are reset when one fails)."""

    __slots__ = ("_running_child",)

    def setup(self) -> None:
        self._running_child = -1

    def execute_tick(self) -> Status:
        if self.status is IDLE:
            self._running_child = -1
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
                if self._running_child == -1:
                    self._running_child = index
                return RUNNING
            if status is FAILURE:
                self.halt_children(0)
                self.status = FAILURE
                return FAILURE
            if status is SKIPPED:
                self.halt_child(index)
            elif status is SUCCESS:
                all_skipped = False
            else:
                raise child_returned_idle(self)
        self.halt_children(0)
        if all_skipped:
            self.status = IDLE
            return SKIPPED
        self.status = SUCCESS
        return SUCCESS

    def halt(self) -> None:
        self._running_child = -1
        ControlNode.halt(self)
