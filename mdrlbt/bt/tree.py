"""A tree instance: the root node, its blackboard, the scenario's context and a clock.

``Blueprint.instantiate()`` (``mdrlbt.compiler``) builds these; every node reaches its tree
as ``node.tree``. ``clock`` is a zero-argument callable returning seconds; Timeout, Delay and
Sleep read it. The default is ``time.monotonic`` (wall time, as BehaviorTree.CPP); a
scenario passes its simulated time, tests pass a manual clock.

Ticking is recursive (a parent calls its child), so a very deep tree needs a deep Python
stack: ``Tree`` raises ``sys.getrecursionlimit()`` to fit its depth when built (Python 3.11+
runs Python-to-Python calls without using the C stack, so this is safe for deep trees).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import Any

from mdrlbt.bt.blackboard import Blackboard
from mdrlbt.bt.node import TreeNode
from mdrlbt.bt.render import render_tree
from mdrlbt.bt.status import IDLE, RUNNING, Status

Clock = Callable[[], float]
_FRAMES_PER_LEVEL = 4
_SPARE_FRAMES = 2000


def ensure_stack_for_depth(depth: int) -> None:
    """Let ticking and halting a tree ``depth`` levels deep recurse without RecursionError."""
    needed = depth * _FRAMES_PER_LEVEL + _SPARE_FRAMES
    if sys.getrecursionlimit() < needed:
        sys.setrecursionlimit(needed)


class ManualClock:
    """A clock a test or a simulation advances by hand: ``clock.advance(0.5)``."""

    __slots__ = ("now",)

    def __init__(self, start: float = 0.0) -> None:
        self.now = start

    def __call__(self) -> float:
        return self.now

    def advance(self, seconds: float) -> None:
        self.now += seconds


class Tree:
    """An executable tree; see the module docstring."""

    __slots__ = ("root", "nodes", "blackboard", "context", "clock", "name", "depth")

    def __init__(
        self,
        blackboard: Blackboard,
        context: Any = None,
        clock: Clock | None = None,
        name: str = "main",
    ) -> None:
        self.blackboard = blackboard
        self.context = context
        self.clock: Clock = clock if clock is not None else time.monotonic
        self.name = name
        self.root: TreeNode = None  # type: ignore[assignment]  # set by instantiate()
        self.nodes: list[TreeNode] = []
        self.depth = 0

    def tick_once(self) -> Status:
        """Tick the root once and return its status."""
        return self.root.execute_tick()

    def tick_while_running(self, max_ticks: int) -> Status:
        """Tick until the root is not RUNNING or ``max_ticks`` ticks were made."""
        status = RUNNING
        for _ in range(max_ticks):
            status = self.root.execute_tick()
            if status is not RUNNING:
                break
        return status

    def halt(self) -> None:
        """Halt every RUNNING node (the root first, recursively) and reset all to IDLE."""
        root = self.root
        if root.status is RUNNING:
            root.halt()
        for node in self.nodes:
            node.status = IDLE

    def render(self, statuses: bool = True) -> str:
        return render_tree(self.root, statuses=statuses)

    def __str__(self) -> str:
        return self.render()
