"""Sequence, AsyncSequence, SequenceWithMemory and ReactiveSequence, as BehaviorTree.CPP v4
ticks them (``src/controls/sequence_node.cpp``, ``sequence_with_memory_node.cpp``,
``reactive_sequence.cpp``).

A child returning SKIPPED is passed over; when every child was skipped the node returns
SKIPPED. As in BT.CPP, such a node keeps the RUNNING status it set at the start of its tick
(``TreeNode::executeTick`` stores every status but SKIPPED), so its parent halts it when it
resets its children.

AsyncSequence and SequenceWithMemory return RUNNING after a child that was IDLE succeeded
(unless it was the last one) and ask the tree for a wake-up, so ``Tree.tick_once`` ticks
the tree again at once: the tree stays interruptible between children.

ReactiveSequence ignores BT.CPP's ``throw_if_multiple_running`` switch (off by default in
v4, set through ``ReactiveSequence::EnableException``): two children RUNNING in turn are
allowed, the earlier one is halted.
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
            if status is FAILURE:
                self.halt_children(0)
                self._index = 0
                self.status = FAILURE
                return FAILURE
            self._index += 1
            if status is SUCCESS:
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
        self.status = SUCCESS
        return SUCCESS

    def halt(self) -> None:
        self._index = 0
        self._skipped = 0
        ControlNode.halt(self)


class AsyncSequence(Sequence):
    """A Sequence that yields (RUNNING plus a wake-up) after each child that succeeded at once."""

    __slots__ = ()
    asynchronous = True


class SequenceWithMemory(ControlNode):
    """Like Sequence, but a FAILURE does not reset the index: the next tick resumes at the
    child that failed (halting it and the later ones first). A halt keeps the index too."""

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
        while self._index < count:
            child = children[self._index]
            previous = child.status
            status = child.execute_tick()
            if status is RUNNING:
                return RUNNING
            if status is FAILURE:
                self.halt_children(self._index)
                self.status = FAILURE
                return FAILURE
            self._index += 1
            if status is SUCCESS:
                if previous is IDLE and self._index < count:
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
        self.status = SUCCESS
        return SUCCESS


class ReactiveSequence(ControlNode):
    """Restarts from the first child on every tick. When a child is RUNNING every other child
    is halted (so a RUNNING later child is halted when an earlier one becomes RUNNING, and
    all are reset when one fails); a SKIPPED child is reset so it can be skipped again."""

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
            return SKIPPED
        self.status = SUCCESS
        return SUCCESS
