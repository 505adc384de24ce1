"""Decorators without timers, as BehaviorTree.CPP v4 ticks them (``src/decorators/*.cpp``,
``include/behaviortree_cpp/decorators/*.h``). Each resets its child when the child
completes. A SKIPPED child makes the decorator return SKIPPED (KeepRunningUntilFailure
returns RUNNING, as BT.CPP's ``return status()``); the decorator keeps the RUNNING status it
set before ticking the child, as in BT.CPP.

RetryUntilSuccessful and Repeat tick a child that completed at once again on the next tick,
not in the same one: they return RUNNING and ask the tree for a wake-up, so
``Tree.tick_once`` ticks the whole tree again at once (BT.CPP's ``emitWakeUpSignal``).

One deliberate deviation: a Precondition that is halted while its child runs checks its
``if`` again on the next tick (BT.CPP keeps ``_children_running`` across a halt, so a halted
Precondition would tick its child without checking the condition).
"""

from __future__ import annotations

from typing import ClassVar

from mdrlbt.bt.gated import GatedDecorator
from mdrlbt.bt.in_order import child_returned_idle
from mdrlbt.bt.node import DecoratorNode
from mdrlbt.bt.script_ports import bind_script
from mdrlbt.bt.status import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS, Status


class Inverter(DecoratorNode):
    __slots__ = ()
    passes_running = True

    def execute_tick(self) -> Status:
        self.status = RUNNING
        status = self.child.execute_tick()
        if status is SUCCESS or status is FAILURE:
            self.reset_child()
            status = FAILURE if status is SUCCESS else SUCCESS
        elif status is IDLE:
            raise child_returned_idle(self)  # type: ignore[arg-type]
        if status is not SKIPPED:
            self.status = status
        return status


class ForceSuccess(DecoratorNode):
    __slots__ = ()
    passes_running = True
    forced = SUCCESS

    def execute_tick(self) -> Status:
        self.status = RUNNING
        status = self.child.execute_tick()
        if status is SUCCESS or status is FAILURE:
            self.reset_child()
            status = self.forced
        if status is not SKIPPED:
            self.status = status
        return status


class ForceFailure(ForceSuccess):
    __slots__ = ()
    forced = FAILURE


class KeepRunningUntilFailure(DecoratorNode):
    """SUCCESS of the child becomes RUNNING (the child restarts next tick); FAILURE ends it."""

    __slots__ = ()
    passes_running = True

    def execute_tick(self) -> Status:
        self.status = RUNNING
        status = self.child.execute_tick()
        if status is FAILURE:
            self.reset_child()
            self.status = FAILURE
            return FAILURE
        if status is SUCCESS:
            self.reset_child()
        return RUNNING


class CountedLoop(DecoratorNode):
    """Ticks the child again each time it returns ``repeats_on``, up to the count in port
    ``limit_port`` (-1: forever), then returns ``repeats_on``; the other completion ends the
    loop with it. BT.CPP's RetryNode reads ``num_attempts`` again after each FAILURE (a child
    may have changed it); its RepeatNode reads ``num_cycles`` once per tick."""

    __slots__ = ("_limit_port", "_count")
    passes_running = True  # the count only moves when the child completes
    limit_port: ClassVar[str]
    repeats_on: ClassVar[Status]
    ends_on: ClassVar[Status]
    rereads_limit: ClassVar[bool]

    def setup(self) -> None:
        self._limit_port = self.ports[self.limit_port]
        self._count = 0

    def execute_tick(self) -> Status:
        limit = self._limit_port.get()
        again = self._count < limit or limit == -1
        self.status = RUNNING
        child = self.child
        repeats_on = self.repeats_on
        ends_on = self.ends_on
        while again:
            previous = child.status
            status = child.execute_tick()
            if status is repeats_on:
                self._count += 1
                if self.rereads_limit:
                    limit = self._limit_port.get()
                again = self._count < limit or limit == -1
                self.reset_child()
                if previous is IDLE and again:
                    self.tree.emit_wake_up()
                    return RUNNING
            elif status is ends_on:
                self._count = 0
                self.reset_child()
                self.status = ends_on
                return ends_on
            elif status is RUNNING:
                return RUNNING
            elif status is SKIPPED:
                self.reset_child()  # the count is kept, as BT.CPP does
                return SKIPPED
            else:
                raise child_returned_idle(self)  # type: ignore[arg-type]
        self._count = 0
        self.status = repeats_on
        return repeats_on

    def halt(self) -> None:
        self._count = 0
        DecoratorNode.halt(self)


class RetryUntilSuccessful(CountedLoop):
    """Ticks the child again after each FAILURE, up to ``num_attempts`` (-1: forever)."""

    __slots__ = ()
    limit_port = "num_attempts"
    repeats_on = FAILURE
    ends_on = SUCCESS
    rereads_limit = True


class Repeat(CountedLoop):
    """Ticks the child again after each SUCCESS, ``num_cycles`` times (-1: forever); a
    FAILURE of the child ends it with FAILURE."""

    __slots__ = ()
    limit_port = "num_cycles"
    repeats_on = SUCCESS
    ends_on = FAILURE
    rereads_limit = False


class RunOnce(DecoratorNode):
    """Runs the child until it completes once; afterwards returns SKIPPED (``then_skip``,
    default) or the status the child returned, forever."""

    __slots__ = ("_then_skip_port", "_done", "_result")
    passes_running = True  # its port is read only once the child has completed

    def setup(self) -> None:
        self._then_skip_port = self.ports["then_skip"]
        self._done = False
        self._result = IDLE

    def execute_tick(self) -> Status:
        if self._done:
            if self._then_skip_port.get():
                return SKIPPED
            self.status = self._result
            return self._result
        self.status = RUNNING
        status = self.child.execute_tick()
        if status is SUCCESS or status is FAILURE:
            self._done = True
            self._result = status
            self.reset_child()
        if status is not SKIPPED:
            self.status = status
        return status


class Precondition(GatedDecorator):
    """Ticks the child only if the ``if`` script holds (checked until the child starts
    RUNNING, then not again until it completes); otherwise returns ``else`` (FAILURE)."""

    __slots__ = ("_condition", "_else_port")

    def setup(self) -> None:
        GatedDecorator.setup(self)
        self._condition = bind_script(self, "if")
        self._else_port = self.ports["else"]

    def execute_tick(self) -> Status:
        otherwise = self._else_port.get()
        if not self._started and not self._condition.holds():
            if otherwise is not SKIPPED:
                self.status = otherwise
            return otherwise
        return self.tick_started_child()
