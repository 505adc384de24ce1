"""The behavior-tree runtime, the ground floor: BehaviorTree.CPP v4 semantics, ticked with
plain method calls. It owns the statuses, the node base classes, the standard controls,
decorators and leaves, the blackboard, ports, the script language, the tree and its clock,
and the registry of node kinds; it imports nothing else of mdrlbt.

Public names for node authors::

    from mdrlbt.bt import (ActionNode, ConditionNode, StatefulActionNode, ControlNode,
                           DecoratorNode, TreeNode, Status, SUCCESS, FAILURE, RUNNING,
                           SKIPPED, IDLE, Blackboard, Entry, Tree, ManualClock, TickError)

See :mod:`mdrlbt.bt.node` for how to write a leaf and :mod:`mdrlbt.bt.blackboard` for
scoping; the compiler builds trees from documents.
"""

from mdrlbt.bt.ascii_tree import ascii_tree
from mdrlbt.bt.blackboard import UNSET, Blackboard, Entry
from mdrlbt.bt.errors import TickError
from mdrlbt.bt.node import (
    ActionNode,
    ConditionNode,
    ControlNode,
    DecoratorNode,
    LeafNode,
    StatefulActionNode,
    TreeNode,
)
from mdrlbt.bt.status import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS, Status
from mdrlbt.bt.tree import ManualClock, Tree

__all__ = [
    "FAILURE",
    "IDLE",
    "RUNNING",
    "SKIPPED",
    "SUCCESS",
    "UNSET",
    "ActionNode",
    "Blackboard",
    "ConditionNode",
    "ControlNode",
    "DecoratorNode",
    "Entry",
    "LeafNode",
    "ManualClock",
    "StatefulActionNode",
    "Status",
    "TickError",
    "Tree",
    "TreeNode",
    "ascii_tree",
]
