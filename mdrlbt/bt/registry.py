"""Node types by name: what the compiler may build, with typed ports checked at compile time.

Declaring a node type imports nothing heavy, so ``validate`` and ``show`` stay fast: a node
type is a name and ports, and the code that runs it (torch, mujoco) may load only when a
tree is built, through a zero-argument ``factory``.

This module holds the registry every tree is compiled against (``shared_registry()``).
Custom nodes join it with the ``register_node`` decorator, or from another package through
the ``mdrlbt.nodes`` entry-point group (an entry point names a module; importing it
registers); BehaviorTree.CPP's built-in kinds (``builtin_types``, which imports the node
classes and so this module) and the layers above the runtime add theirs to it in one
place, ``mdrlbt.node_kinds``.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

ENTRY_POINT_GROUP = "mdrlbt.nodes"


class Category(StrEnum):
    ACTION = "Action"
    CONDITION = "Condition"
    CONTROL = "Control"
    DECORATOR = "Decorator"
    SUBTREE = "SubTree"


class Direction(StrEnum):
    INPUT = "input"
    OUTPUT = "output"
    INOUT = "inout"


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED: Any = _Required()


@dataclass(frozen=True, slots=True)
class PortSpec:
    """A port: name, value type (``int``, ``float``, ``str``, ``bool``, ``Status``,
    ``ScriptCode`` for a script, or ``object`` for any), direction, default (``REQUIRED``
    when it must be given) and, for text ports, the allowed ``choices``."""

    name: str
    type: type = str
    direction: Direction = Direction.INPUT
    default: Any = REQUIRED
    description: str = ""
    choices: tuple[str, ...] = ()

    @property
    def required(self) -> bool:
        return self.default is REQUIRED


@dataclass(frozen=True, slots=True)
class NodeType:
    """A buildable node kind. ``max_children`` is ``None`` for unbounded; ``factory`` is the
    node class (or a zero-argument callable returning it, so heavy code can load lazily)."""

    name: str
    category: Category
    ports: tuple[PortSpec, ...] = ()
    min_children: int = 0
    max_children: int | None = 0
    factory: Callable[[], type] | type | None = None
    description: str = ""
    learning: bool = False
    drives: bool = False
    """Sets the agent's motion controls while running: two such nodes must not run at once."""

    def port(self, name: str) -> PortSpec | None:
        for spec in self.ports:
            if spec.name == name:
                return spec
        return None

    def node_class(self) -> type:
        if isinstance(self.factory, type):
            return self.factory
        if self.factory is None:
            raise LookupError(f"Node type {self.name!r} has no implementation registered.")
        return self.factory()


@dataclass
class Registry:
    """Node types by name."""

    types: dict[str, NodeType] = field(default_factory=dict)

    def add(self, node_type: NodeType, *, replace: bool = False) -> NodeType:
        if node_type.name in self.types and not replace:
            raise ValueError(f"Node type {node_type.name!r} is already registered.")
        self.types[node_type.name] = node_type
        return node_type

    def get(self, name: str) -> NodeType | None:
        return self.types.get(name)

    def suggest(self, name: str) -> list[str]:
        """Names close to ``name``, best first, for "did you mean" hints."""
        lowered = {n.lower(): n for n in self.types}
        hits = difflib.get_close_matches(name.lower(), list(lowered), n=3, cutoff=0.6)
        return [lowered[h] for h in hits]

    def names_of(self, category: Category) -> list[str]:
        """The names of the kinds of one category, in registration order."""
        return [name for name, node_type in self.types.items() if node_type.category is category]

    def __contains__(self, name: object) -> bool:
        return name in self.types

    def __iter__(self) -> Iterator[NodeType]:
        return iter(self.types.values())

    def copy(self) -> Registry:
        return Registry(dict(self.types))


_SHARED = Registry()


def shared_registry() -> Registry:
    """The registry ``register_node`` adds to (``mdrlbt.node_kinds.default_registry`` is
    the same one with every kind gathered)."""
    return _SHARED


def register_node(
    name: str | None = None,
    *,
    category: Category = Category.ACTION,
    ports: tuple[PortSpec, ...] = (),
    min_children: int = 0,
    max_children: int | None = 0,
    description: str = "",
    drives: bool = False,
    registry: Registry | None = None,
) -> Callable[[type], type]:
    """Class decorator that registers a custom node::

    @register_node(category=Category.CONDITION, ports=(PortSpec("threshold", float),))
    class BatteryLow(ConditionNode): ...
    """

    def decorate(cls: type) -> type:
        (registry or _SHARED).add(
            NodeType(
                name=name or cls.__name__,
                category=category,
                ports=ports,
                min_children=min_children,
                max_children=max_children,
                factory=cls,
                description=description or (cls.__doc__ or "").strip().split("\n")[0],
                drives=drives,
            )
        )
        return cls

    return decorate
