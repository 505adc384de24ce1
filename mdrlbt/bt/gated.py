"""Decorators that pass a gate (a timer, a script condition, an entry's version) before they
start their child, and do not check it again until the child completes (BT.CPP's
``TimeoutNode``, ``DelayNode``, ``PreconditionNode`` and ``EntryUpdatedDecorator`` each keep
such a flag: ``timer_started_``, ``delay_started_``, ``_children_running``,
``still_executing_child_``)."""

from __future__ import annotations

from mdrlbt.bt.node import DecoratorNode
from mdrlbt.bt.status import FAILURE, SKIPPED, SUCCESS, Status


class GatedDecorator(DecoratorNode):
    """``_started`` is True from the tick that passes the gate until the child completes;
    a halt clears it (and halts the child)."""

    __slots__ = ("_started",)

    def setup(self) -> None:
        self._started = False

    def tick_started_child(self) -> Status:
        """Tick the child; when it completes, clear ``_started`` and reset the child. The
        status is stored unless SKIPPED (BT.CPP's ``executeTick`` stores every other one)."""
        self._started = True
        status = self.child.execute_tick()
        if status is SUCCESS or status is FAILURE:
            self._started = False
            self.reset_child()
        if status is not SKIPPED:
            self.status = status
        return status

    def halt(self) -> None:
        self._started = False
        DecoratorNode.halt(self)
