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

from mdrlbt.bt.in_order import InOrderControl, ReactiveControl
from mdrlbt.bt.node import ControlNode
from mdrlbt.bt.status import FAILURE, SUCCESS


class Sequence(InOrderControl):
    """Ticks children in order; resumes at the RUNNING child; FAILURE resets it to the first."""

    __slots__ = ()
    stops_on = FAILURE
    passes_on = SUCCESS


class AsyncSequence(Sequence):
    """A Sequence that yields (RUNNING plus a wake-up) after each child that succeeded at once."""

    __slots__ = ()
    asynchronous = True


class SequenceWithMemory(InOrderControl):
    """Like Sequence, but a FAILURE does not reset the index: the next tick resumes at the
    child that failed (halting it and the later ones first). A halt keeps the index too."""

    __slots__ = ()
    stops_on = FAILURE
    passes_on = SUCCESS
    asynchronous = True
    restarts_on_stop = False

    def halt(self) -> None:
        ControlNode.halt(self)


class ReactiveSequence(ReactiveControl):
    """Restarts from the first child on every tick. When a child is RUNNING every other child
    is halted (so a RUNNING later child is halted when an earlier one becomes RUNNING, and
    all are reset when one fails); a SKIPPED child is reset so it can be skipped again."""

    __slots__ = ()
    stops_on = FAILURE
    passes_on = SUCCESS
