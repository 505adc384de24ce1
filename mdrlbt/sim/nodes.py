"""Runtime classes of the scenario node types declared in ``mdrlbt.sim.node_types``.

Every node reads its copy of the world through the tree's context, a ``TreeContext`` (a
``CopyView`` that also carries the world's ``Navigator`` and, for learning trees, the copy's
learning runtime). Names given in ports are turned into indices once: at build time when the
port is a constant and the context is known, else at the first tick (a ``{key}`` port is
resolved again whenever its value changes). While ticking, a node reads numpy arrays at
fixed indices; it never looks a name up.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from mdrlbt.bt.node import ActionNode, ConditionNode, TreeNode
from mdrlbt.bt.ports import Constant
from mdrlbt.bt.status import FAILURE, IDLE, RUNNING, SUCCESS, Status
from mdrlbt.sim.copy_view import CopyView

if TYPE_CHECKING:
    from mdrlbt.sim.navigator import Navigator
    from mdrlbt.sim.world import World


class TreeContext(CopyView):
    """What a scenario tree instance of copy ``index`` reaches as ``node.tree.context``."""

    __slots__ = ("navigator", "learning")

    def __init__(
        self, world: World, index: int, navigator: Navigator | None = None, learning: Any = None
    ) -> None:
        super().__init__(world, index)
        self.navigator = navigator
        self.learning = learning

    def clock(self) -> float:
        """The copy's simulated seconds: the clock of its tree (Timeout, Delay, Sleep)."""
        return float(self.world.state.time[self.index])


def _context_of(node: TreeNode) -> TreeContext | None:
    context = node.tree.context
    return context if isinstance(context, CopyView) else None


def _names(kind: str) -> Callable[[World], tuple[str, ...]]:
    if kind == "task":
        return lambda world: world.rules.task_names
    if kind == "item":
        return lambda world: world.rules.item_names
    return lambda world: world.rules.object_names


class _NamedIndex:
    """A port naming a task, item or object of the scenario, as an index into its arrays."""

    __slots__ = ("handle", "names", "port", "text", "index", "constant")

    def __init__(self, node: TreeNode, port: str) -> None:
        self.handle = node.ports[port]
        self.constant = isinstance(self.handle, Constant)
        """A literal name: resolved once (a ``{key}`` port is checked on every tick)."""
        self.names = _names(port)
        self.port = port
        self.text: str | None = None
        self.index = -1

    def resolve(self, node: TreeNode, world: World) -> int:
        text = self.handle.get()
        if text != self.text:
            names = self.names(world)
            if text not in names:
                valid = ", ".join(names)
                raise ValueError(
                    f"{node.label}: {self.port} {text!r} is not in scenario "
                    f"{world.config.scenario} (valid: {valid})"
                )
            self.text, self.index = text, names.index(text)
        return self.index


class _ScenarioLeaf:
    """Shared set-up of the scenario leaves: the copy index and the resolved port."""

    __slots__ = ()
    port_name = "object"

    def setup(self: Any) -> None:
        self.named = _NamedIndex(self, self.port_name)
        self.copy = -1
        self.item = -1
        context = _context_of(self)
        if context is not None and self.named.constant:
            self.bind(context)

    def bind(self: Any, context: TreeContext) -> None:
        """Resolve the port and fetch the arrays this node reads (after setup or a reset)."""
        self.copy = context.index
        self.item = self.named.resolve(self, context.world)
        self.fetch(context)

    def current(self: Any) -> int:
        """The resolved index, binding first if needed (a ``{key}`` port re-resolves)."""
        if self.copy < 0 or not self.named.constant:
            context = _context_of(self)
            if context is None:
                raise RuntimeError(
                    f"{self.label} needs a scenario: build its tree with a TreeContext "
                    "(mdrlbt.run.prepare does) as the context"
                )
            self.bind(context)
        return self.item


class _FlagCondition(_ScenarioLeaf, ConditionNode):
    """SUCCESS while ``flags[copy, index]`` is true."""

    __slots__ = ("named", "copy", "item", "flags")

    def fetch(self, context: TreeContext) -> None:
        self.flags = self.array(context.world)

    def array(self, world: World) -> Any:
        raise NotImplementedError

    def tick(self) -> Status:
        index = self.current()
        return SUCCESS if self.flags[self.copy, index] else FAILURE


class TaskDone(_FlagCondition):
    __slots__ = ()
    port_name = "task"

    def array(self, world: World) -> Any:
        return world.state.done


class TaskRequired(_FlagCondition):
    __slots__ = ()
    port_name = "task"

    def array(self, world: World) -> Any:
        return world.state.required


class Holding(_FlagCondition):
    __slots__ = ()
    port_name = "item"

    def array(self, world: World) -> Any:
        return world.state.holding


class ObjectVisible(_FlagCondition):
    __slots__ = ()

    def array(self, world: World) -> Any:
        return world.state.visible


class Near(_ScenarioLeaf, ConditionNode):
    """SUCCESS while the object is visible and within ``radius`` metres of the agent."""

    __slots__ = ("named", "copy", "item", "radius", "world")

    def setup(self) -> None:
        self.radius = self.ports["radius"]
        _ScenarioLeaf.setup(self)

    def fetch(self, context: TreeContext) -> None:
        self.world = context.world

    def tick(self) -> Status:
        index = self.current()
        world, copy = self.world, self.copy
        if not world.state.visible[copy, index]:
            return FAILURE
        ox, oy = world.state.object_xy[copy, index]
        ax, ay = world.agent_xy[copy]
        return SUCCESS if math.hypot(ox - ax, oy - ay) <= self.radius.get() else FAILURE


class SetTarget(_ScenarioLeaf, ActionNode):
    """Points the copy's ``target`` observation at the object; SUCCESS."""

    __slots__ = ("named", "copy", "item", "world")

    def fetch(self, context: TreeContext) -> None:
        self.world = context.world

    def tick(self) -> Status:
        self.world.set_target(self.copy, self.current())
        return SUCCESS


class MoveTo(_ScenarioLeaf, ActionNode):
    """Goes to the object along the shortest path around the walls, keeping out of places
    the scenario's rules forbid for now (see ``mdrlbt.sim.navigator``).

    FAILURE at once when the object is not visible (absent, or used up) or cannot be
    reached; then RUNNING while moving; SUCCESS when the agent comes within the object's
    reach radius or the object is used up on the way (the world marks the task done on the
    step the agent reaches it); FAILURE if it becomes unreachable.

    While it keeps RUNNING, its tick only asks the navigator again (a ``{key}`` object is
    read again, but nothing writes the blackboard of a tree that waits), so a MoveTo under
    nodes that pass RUNNING up parks its tree: the navigator (``Navigator.wake``) says when
    the tree must be ticked again.
    """

    __slots__ = (
        "named", "copy", "item", "navigator", "reach2", "visible", "object_xy", "agent_xy",
        "unreachable", "world", "may_park",
    )  # fmt: skip
    can_park = True

    def setup(self) -> None:
        self.may_park = False
        _ScenarioLeaf.setup(self)

    def fetch(self, context: TreeContext) -> None:
        if context.navigator is None:
            raise RuntimeError(
                f"{self.label} needs a Navigator in its TreeContext (mdrlbt.run.prepare makes one)"
            )
        world = context.world
        self.navigator = context.navigator
        self.reach2 = float(world.rules.reach_radius[self.item]) ** 2
        self.visible = world.state.visible
        self.object_xy = world.state.object_xy
        self.agent_xy = world.agent_xy
        self.unreachable = context.navigator.unreachable
        self.world = world

    def tick(self) -> Status:
        index = self.current()
        copy = self.copy
        if self.status is not RUNNING:
            if not self.visible[copy, index] or not self.navigator.can_reach(copy, index):
                return FAILURE
            self.world.set_target(copy, index)
            self.unreachable[copy] = False
        elif not self.visible[copy, index]:
            return SUCCESS
        elif self.unreachable[copy]:
            return FAILURE
        goal, agent = self.object_xy, self.agent_xy
        dx = goal[copy, index, 0] - agent[copy, 0]
        dy = goal[copy, index, 1] - agent[copy, 1]
        if dx * dx + dy * dy <= self.reach2:
            return SUCCESS
        self.navigator.request(copy, index)
        if self.may_park:
            self.tree.park(self.navigator)
        return RUNNING

    def halt(self) -> None:
        if self.status is RUNNING and self.copy >= 0:
            self.navigator.cancel(self.copy)
        self.status = IDLE
