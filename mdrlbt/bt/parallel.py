"""Parallel and ParallelAll, as BehaviorTree.CPP v4 ticks them (``parallel_node.cpp``,
``parallel_all_node.cpp``).

Parallel ticks every child not yet completed, each tick. It succeeds once ``success_count``
children succeeded and fails once ``failure_count`` children failed (or success became
impossible); then it halts the children still RUNNING. A negative count means
``children + 1 + count`` (``-1`` = all children). Defaults: ``success_count=-1``,
``failure_count=1``. With a negative ``success_count``, skipped children count as successes.
When every child was skipped it returns SKIPPED (and stays RUNNING, as BT.CPP).

ParallelAll ticks every child until all completed, then fails if at least ``max_failures``
failed (negative: ``children + 1 + max_failures``), else succeeds.
"""

from __future__ import annotations

from mdrlbt.bt.errors import TickError
from mdrlbt.bt.in_order import child_returned_idle
from mdrlbt.bt.node import ControlNode
from mdrlbt.bt.status import FAILURE, RUNNING, SKIPPED, SUCCESS, Status


def resolve_count(count: int, children: int) -> int:
    """BT.CPP's ``successThreshold()``: a negative count counts from the number of children."""
    return max(children + count + 1, 0) if count < 0 else count


class Parallel(ControlNode):
    __slots__ = ("_success_port", "_failure_port", "_completed", "_successes", "_failures")

    def setup(self) -> None:
        self._success_port = self.ports["success_count"]
        self._failure_port = self.ports["failure_count"]
        self._completed = [False] * len(self.children)
        self._successes = 0
        self._failures = 0

    def _clear(self) -> None:
        completed = self._completed
        for index in range(len(completed)):
            completed[index] = False
        self._successes = 0
        self._failures = 0

    def execute_tick(self) -> Status:
        children = self.children
        count = len(children)
        success_count = self._success_port.get()
        required_success = resolve_count(success_count, count)
        required_failure = resolve_count(self._failure_port.get(), count)
        if count < required_success:
            raise TickError(
                f"{self.label}: success_count {required_success} exceeds the number of "
                f"children ({count}): it can never succeed"
            )
        if count < required_failure:
            raise TickError(
                f"{self.label}: failure_count {required_failure} exceeds the number of "
                f"children ({count}): it can never fail"
            )
        self.status = RUNNING
        completed = self._completed
        skipped = 0
        for index in range(count):
            if not completed[index]:
                status = children[index].execute_tick()
                if status is SKIPPED:
                    skipped += 1
                elif status is SUCCESS:
                    completed[index] = True
                    self._successes += 1
                elif status is FAILURE:
                    completed[index] = True
                    self._failures += 1
                elif status is not RUNNING:
                    raise child_returned_idle(self)
            if self._successes >= required_success or (
                success_count < 0 and self._successes + skipped >= required_success
            ):
                return self._finish(SUCCESS)
            if count - self._failures < required_success or self._failures == required_failure:
                return self._finish(FAILURE)
        if skipped == count:
            return SKIPPED
        return RUNNING

    def _finish(self, status: Status) -> Status:
        self._clear()
        self.halt_children(0)
        self.status = status
        return status

    def halt(self) -> None:
        self._clear()
        ControlNode.halt(self)


class ParallelAll(ControlNode):
    __slots__ = ("_max_failures_port", "_completed", "_done", "_failures")

    def setup(self) -> None:
        self._max_failures_port = self.ports["max_failures"]
        self._completed = [False] * len(self.children)
        self._done = 0
        self._failures = 0

    def _clear(self) -> None:
        completed = self._completed
        for index in range(len(completed)):
            completed[index] = False
        self._done = 0
        self._failures = 0

    def execute_tick(self) -> Status:
        children = self.children
        count = len(children)
        failure_threshold = resolve_count(self._max_failures_port.get(), count)
        if count < failure_threshold:
            raise TickError(
                f"{self.label}: max_failures {failure_threshold} exceeds the number of "
                f"children ({count}): it can never fail"
            )
        self.status = RUNNING
        completed = self._completed
        skipped = 0
        for index in range(count):
            if completed[index]:
                continue
            status = children[index].execute_tick()
            if status is SUCCESS:
                completed[index] = True
                self._done += 1
            elif status is FAILURE:
                completed[index] = True
                self._done += 1
                self._failures += 1
            elif status is SKIPPED:
                skipped += 1
            elif status is not RUNNING:
                raise child_returned_idle(self)
        if skipped == count:
            return SKIPPED
        if skipped + self._done >= count:
            self.halt_children(0)
            result = FAILURE if self._failures >= failure_threshold else SUCCESS
            self._clear()
            self.status = result
            return result
        return RUNNING

    def halt(self) -> None:
        self._clear()
        ControlNode.halt(self)
