"""Node base classes: what every node of a tree instance is, and what custom leaves subclass.

A parent ticks a child with ``child.execute_tick()``, which runs the node's ``tick()`` and
records the status (a ``SKIPPED`` result leaves the node ``IDLE``, as BehaviorTree.CPP's
``TreeNode::executeTick``). Built-in controls and decorators implement ``execute_tick``
directly (one call per node visit); leaves implement ``tick``.

Writing a leaf (the scenario and learning nodes do this)::

    @register_node(category=Category.CONDITION, ports=(PortSpec("radius", float, default=1.0),))
    class NearTarget(ConditionNode):
        def setup(self) -> None:             # once per instance, after ports are bound
            self.radius = self.input("radius")   # a handle: .get() each tick, no lookup

        def tick(self) -> Status:
            world = self.tree.context          # whatever the scenario passed to instantiate
            return SUCCESS if world.distance() < self.radius.get() else FAILURE

Attributes every node has: ``name``, ``kind`` (its registered type), ``status``,
``children`` (empty for leaves), ``tree`` (the :class:`mdrlbt.bt.tree.Tree`: ``context``,
``clock``, ``blackboard``), ``blackboard`` (this node's scope: a subtree's own blackboard),
``ports`` (port name -> handle, see :mod:`mdrlbt.bt.ports`).

Halting: a parent halts a RUNNING child with ``halt_child``: ``child.halt()`` then the child's
status becomes IDLE. ``halt()`` of a control halts its running children first. A leaf that
holds resources overrides ``halt()`` (and calls ``super().halt()``); a
:class:`StatefulActionNode` implements ``on_start``/``on_running``/``on_halted`` instead.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, ClassVar

from mdrlbt.bt.ports import EntryOutput, PortHandle
from mdrlbt.bt.registry import Category
from mdrlbt.bt.status import IDLE, RUNNING, SKIPPED, Status

if TYPE_CHECKING:
    from mdrlbt.bt.blackboard import Blackboard
    from mdrlbt.bt.tree import Tree

__all__ = [
    "ActionNode",
    "ConditionNode",
    "ControlNode",
    "DecoratorNode",
    "LeafNode",
    "StatefulActionNode",
    "TreeNode",
]


class TreeNode:
    """Base of every node. Subclasses implement ``tick()`` (leaves) or ``execute_tick()``."""

    __slots__ = ("name", "kind", "status", "children", "tree", "blackboard", "ports")
    category: ClassVar[Category] = Category.ACTION
    passes_running: ClassVar[bool] = False
    """Re-ticked while its running child stays RUNNING, the node only ticks that child again
    and returns RUNNING, reading nothing but its ports and blackboard (no clock): under a
    path of such nodes a parked leaf decides the whole tick (:meth:`Tree.park`). Only a
    tree's own nodes write its blackboard, and a parked tree's nodes do not tick."""
    can_park: ClassVar[bool] = False
    """A leaf whose tick while RUNNING its waker can repeat for every copy at once; the
    blueprint sets its ``may_park`` when every node above it ``passes_running``."""

    def __init__(
        self,
        name: str,
        kind: str,
        tree: Tree,
        blackboard: Blackboard,
        ports: dict[str, PortHandle],
        children: list[TreeNode],
    ) -> None:
        self.name = name
        self.kind = kind
        self.status = IDLE
        self.children = children
        self.tree = tree
        self.blackboard = blackboard
        self.ports = ports
        self.setup()

    def setup(self) -> None:
        """Called once per instance after ports are bound: fetch port handles here."""

    def tick(self) -> Status:
        raise NotImplementedError(f"{type(self).__name__} must implement tick()")

    def execute_tick(self) -> Status:
        status = self.tick()
        if status is not SKIPPED:
            self.status = status
        return status

    def halt(self) -> None:
        self.status = IDLE

    # -- ports -----------------------------------------------------------------------
    def input(self, port: str) -> PortHandle:
        """The handle of ``port``: call ``.get()`` on it while ticking."""
        return self.ports[port]

    def output(self, port: str) -> EntryOutput:
        handle = self.ports[port]
        if not isinstance(handle, EntryOutput):
            raise TypeError(f"port {port!r} of {self.kind} is not an output port")
        return handle

    def get_input(self, port: str) -> Any:
        """The value of ``port`` (a lookup by name: prefer ``input()`` in ``setup``)."""
        return self.ports[port].get()

    def set_output(self, port: str, value: Any) -> None:
        self.output(port).set(value)

    @property
    def label(self) -> str:
        """``Kind 'name'`` (or just ``Kind`` when the name is the kind), for messages."""
        return self.kind if self.name == self.kind else f"{self.kind} {self.name!r}"

    def __repr__(self) -> str:
        return f"<{self.label} {self.status.name}>"


class LeafNode(TreeNode):
    __slots__ = ()


class ActionNode(LeafNode):
    """A leaf that does something; ``tick()`` returns SUCCESS, FAILURE or RUNNING."""

    __slots__ = ()
    category = Category.ACTION


class ConditionNode(LeafNode):
    """A leaf that checks something; ``tick()`` returns SUCCESS or FAILURE, never RUNNING."""

    __slots__ = ()
    category = Category.CONDITION


class StatefulActionNode(ActionNode):
    """BT.CPP's StatefulActionNode: ``on_start`` on the first tick, ``on_running`` after,
    ``on_halted`` when a parent halts it while RUNNING."""

    __slots__ = ()

    def on_start(self) -> Status:
        raise NotImplementedError

    def on_running(self) -> Status:
        raise NotImplementedError

    def on_halted(self) -> None:
        """Clean up when halted while RUNNING."""

    def tick(self) -> Status:
        if self.status is IDLE:
            return self.on_start()
        return self.on_running()

    def halt(self) -> None:
        if self.status is RUNNING:
            self.on_halted()
        self.status = IDLE


class ControlNode(TreeNode):
    """A node with one or more children (BT.CPP ``ControlNode``)."""

    __slots__ = ()
    category = Category.CONTROL

    def halt_child(self, index: int) -> None:
        child = self.children[index]
        if child.status is RUNNING:
            child.halt()
        child.status = IDLE

    def halt_children(self, first: int = 0) -> None:
        """Halt the RUNNING children from ``first`` on and reset all of them to IDLE
        (BT.CPP's ``haltChildren(first)``; ``resetChildren()`` is ``halt_children(0)``)."""
        children = self.children
        for index in range(first, len(children)):
            child = children[index]
            if child.status is RUNNING:
                child.halt()
            child.status = IDLE

    reset_children = halt_children

    def halt(self) -> None:
        self.halt_children(0)
        self.status = IDLE


class DecoratorNode(TreeNode):
    """A node with exactly one child, ``self.child``."""

    __slots__ = ("child",)
    category = Category.DECORATOR

    def __init__(
        self,
        name: str,
        kind: str,
        tree: Tree,
        blackboard: Blackboard,
        ports: dict[str, PortHandle],
        children: list[TreeNode],
    ) -> None:
        self.child = children[0]
        super().__init__(name, kind, tree, blackboard, ports, children)

    def reset_child(self) -> None:
        child = self.child
        if child.status is RUNNING:
            child.halt()
        child.status = IDLE

    halt_child = reset_child

    def halt(self) -> None:
        self.reset_child()
        self.status = IDLE
