"""A tree instance: the root node, its blackboard, the scenario's context and a clock.

The compiled blueprint's ``instantiate()`` builds these; every node reaches its tree
as ``node.tree``. ``clock`` is a zero-argument callable returning seconds; Timeout, Delay and
Sleep read it. The default is ``time.monotonic`` (wall time, as BehaviorTree.CPP); a
scenario passes its simulated time, tests and ``mdrlbt tick --period-ms`` pass a
:class:`~mdrlbt.bt.clock.ManualClock`.

Ticking follows BehaviorTree.CPP's ``Tree::tickRoot``: when the root completes (SUCCESS or
FAILURE) its status is reset to IDLE, so its preconditions are checked again on the next
tick. A node that finished a child synchronously and wants the tree ticked again at once
(RetryUntilSuccessful, Repeat, SequenceWithMemory, AsyncSequence, AsyncFallback) calls
``tree.emit_wake_up()`` and returns RUNNING: :meth:`Tree.tick_once` then ticks the root again
in the same call (BT.CPP's ``tickOnce``), :meth:`Tree.tick_exactly_once` does not.

A tree can be *parked*: a leaf that returns RUNNING below a path of nodes that only pass
RUNNING up (``passes_running``; the blueprint marks such leaves ``may_park``) calls
:meth:`Tree.park` with its waker, an object that can tell for many trees at once when that
leaf's next tick would differ. Until then a tick of the tree would repeat the last one
exactly (the same statuses, the same request to the waker), so whoever ticks many trees (the
episode loop) may leave a parked tree alone and have its waker renew the request instead.
``waker`` is set by the last pass of :meth:`tick_once` only.

Ticking is recursive (a parent calls its child), so a very deep tree needs a deep Python
stack: ``Tree`` raises ``sys.getrecursionlimit()`` to fit its depth when built (Python 3.11+
runs Python-to-Python calls without using the C stack, so this is safe for deep trees).
"""

from __future__ import annotations

import sys
from typing import Any

from mdrlbt.bt.ascii_tree import ascii_tree
from mdrlbt.bt.blackboard import Blackboard
from mdrlbt.bt.clock import Clock, ManualClock, wall_clock
from mdrlbt.bt.node import TreeNode
from mdrlbt.bt.status import FAILURE, IDLE, RUNNING, SUCCESS, Status

__all__ = ["Clock", "ManualClock", "Tree", "ensure_stack_for_depth"]

_FRAMES_PER_LEVEL = 4
_SPARE_FRAMES = 2000


def ensure_stack_for_depth(depth: int) -> None:
    """Let ticking and halting a tree ``depth`` levels deep recurse without RecursionError."""
    needed = depth * _FRAMES_PER_LEVEL + _SPARE_FRAMES
    if sys.getrecursionlimit() < needed:
        sys.setrecursionlimit(needed)


class Tree:
    """An executable tree; see the module docstring."""

    __slots__ = (
        "root", "nodes", "blackboard", "context", "clock", "name", "depth", "woken", "waker",
    )  # fmt: skip

    def __init__(
        self,
        blackboard: Blackboard,
        context: Any = None,
        clock: Clock | None = None,
        name: str = "main",
    ) -> None:
        self.blackboard = blackboard
        self.context = context
        self.clock: Clock = clock if clock is not None else wall_clock
        self.name = name
        self.root: TreeNode = None  # type: ignore[assignment]  # set by instantiate()
        self.nodes: list[TreeNode] = []
        self.depth = 0
        self.woken = False
        self.waker: Any = None
        """Who can tell when the parked tree must be ticked again; None: not parked."""

    def emit_wake_up(self) -> None:
        """Ask for the root to be ticked again at once (BT.CPP's ``emitWakeUpSignal``)."""
        self.woken = True

    def park(self, waker: Any) -> None:
        """Called by a ``may_park`` leaf returning RUNNING: ``waker`` knows when its next tick
        would change anything (see the module docstring)."""
        self.waker = waker

    def _finish(self, status: Status) -> Status:
        if status is SUCCESS or status is FAILURE:
            self.root.status = IDLE
        return status

    def tick_exactly_once(self) -> Status:
        """Tick the root exactly once (BT.CPP's ``tickExactlyOnce``)."""
        self.waker = None
        return self._finish(self.root.execute_tick())

    def tick_once(self) -> Status:
        """Tick the root, and again at once while it is RUNNING after a node asked for a
        wake-up (BT.CPP's ``tickOnce``)."""
        # written out (no helper calls): every copy's tree runs this on every control step
        root = self.root
        self.waker = None
        status = root.execute_tick()
        while status is RUNNING and self.woken:
            self.woken = False
            self.waker = None
            status = root.execute_tick()
        if status is SUCCESS or status is FAILURE:
            root.status = IDLE
        return status

    def tick_while_running(self, max_ticks: int) -> Status:
        """:meth:`tick_once` until the root is not RUNNING or ``max_ticks`` ticks were made
        (BT.CPP's ``tickWhileRunning``, with the number of ticks bounded)."""
        status = RUNNING
        for _ in range(max_ticks):
            status = self.tick_once()
            if status is not RUNNING:
                break
        return status

    def halt(self) -> None:
        """Halt every RUNNING node (the root first, recursively) and reset all to IDLE."""
        root = self.root
        self.waker = None
        if root.status is RUNNING:
            root.halt()
        for node in self.nodes:
            node.status = IDLE

    def render(self, statuses: bool = True) -> str:
        return ascii_tree(self.root, statuses=statuses)

    def __str__(self) -> str:
        return self.render()
