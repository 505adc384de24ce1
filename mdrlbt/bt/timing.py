"""Nodes that wait: Timeout, Delay and Sleep (BT.CPP ``timeout_node.cpp``,
``delay_node.cpp``, ``sleep_node.cpp``).

BT.CPP runs timers on a thread; here time is read from the tree's clock
(``self.tree.clock()``, seconds, see :mod:`mdrlbt.bt.clock`) on each tick, so simulated time
drives them and a run is reproducible. A deadline counts as reached when
``clock() - start >= msec / 1000``. A timer fires between ticks, never during the tick that
starts it: BT.CPP's timer thread cannot run before the starting tick checks it, so a Delay
of 0 ms returns RUNNING on its first tick and ticks its child on the next, as in BT.CPP. The
wake-up BT.CPP's timers emit (ticking the tree again as soon as they fire) has no
counterpart: the next tick comes when the caller ticks.
"""

from __future__ import annotations

from mdrlbt.bt.gated import GatedDecorator
from mdrlbt.bt.node import ActionNode
from mdrlbt.bt.status import FAILURE, IDLE, RUNNING, SUCCESS, Status


class Timeout(GatedDecorator):
    """Halts the child and returns FAILURE when it has been RUNNING for ``msec`` or longer
    (checked at the start of each tick, before ticking the child)."""

    __slots__ = ("_msec_port", "_deadline")

    def setup(self) -> None:
        GatedDecorator.setup(self)
        self._msec_port = self.ports["msec"]
        self._deadline = 0.0

    def execute_tick(self) -> Status:
        clock = self.tree.clock
        msec = self._msec_port.get()
        if not self._started:
            self._started = True
            self.status = RUNNING
            self._deadline = clock() + msec / 1000.0 if msec > 0 else -1.0
        elif self._deadline >= 0.0 and self.child.status is RUNNING and clock() >= self._deadline:
            self.reset_child()
            self._started = False
            self.status = FAILURE
            return FAILURE
        return self.tick_started_child()


class Delay(GatedDecorator):
    """Returns RUNNING on its first tick and until ``delay_msec`` have passed, then ticks the
    child (from the tick on which the delay has elapsed) until it completes."""

    __slots__ = ("_msec_port", "_deadline")

    def setup(self) -> None:
        GatedDecorator.setup(self)
        self._msec_port = self.ports["delay_msec"]
        self._deadline = 0.0

    def execute_tick(self) -> Status:
        clock = self.tree.clock
        if not self._started:
            self._started = True
            self.status = RUNNING
            self._deadline = clock() + self._msec_port.get() / 1000.0
            return RUNNING
        if clock() < self._deadline:
            return RUNNING
        return self.tick_started_child()


class Sleep(ActionNode):
    """RUNNING until ``msec`` have passed since its first tick, then SUCCESS."""

    __slots__ = ("_msec_port", "_deadline")

    def setup(self) -> None:
        self._msec_port = self.ports["msec"]
        self._deadline = 0.0

    def tick(self) -> Status:
        if self.status is IDLE:
            msec = self._msec_port.get()
            if msec <= 0:
                return SUCCESS
            self._deadline = self.tree.clock() + msec / 1000.0
            return RUNNING
        return SUCCESS if self.tree.clock() >= self._deadline else RUNNING
