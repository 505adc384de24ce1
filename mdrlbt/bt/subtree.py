"""SubTree: ticks the root of another tree, which has its own blackboard (BT.CPP v4
``subtree_node.cpp``; remapping rules in :mod:`mdrlbt.bt.blackboard`)."""

from __future__ import annotations

from mdrlbt.bt.node import DecoratorNode
from mdrlbt.bt.registry import Category
from mdrlbt.bt.status import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS, Status


class SubTreeNode(DecoratorNode):
    __slots__ = ()
    category = Category.SUBTREE
    passes_running = True

    def execute_tick(self) -> Status:
        if self.status is IDLE:
            self.status = RUNNING
        status = self.child.execute_tick()
        if status is SUCCESS or status is FAILURE:
            self.reset_child()
        if status is not SKIPPED:
            self.status = status
        return status
