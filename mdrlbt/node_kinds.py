"""Every node kind a tree may name, gathered in one place: BehaviorTree.CPP's built-ins (the
runtime's own), the learning nodes, the scenario nodes, and the kinds of installed packages
(the ``mdrlbt.nodes`` entry-point group).

The learning and scenario kinds come from declaration tables (names and ports; the classes
that run them load when a tree is built), so gathering them imports neither torch nor
mujoco and ``validate``, ``show`` and ``tick`` stay fast.
"""

from __future__ import annotations

from importlib.metadata import entry_points

from mdrlbt.bt.builtin_types import register_builtins
from mdrlbt.bt.registry import ENTRY_POINT_GROUP, Registry, shared_registry
from mdrlbt.learning.node_types import LEARNING_TYPES
from mdrlbt.sim.node_types import SCENARIO_NODE_TYPES

_gathered = False


def default_registry() -> Registry:
    """The registry of every node kind: the runtime's, the learning and scenario kinds,
    those of ``@register_node`` classes and of installed ``mdrlbt.nodes`` entry points."""
    global _gathered
    registry = shared_registry()
    if not _gathered:
        _gathered = True
        register_builtins(registry)
        for node_type in LEARNING_TYPES:
            registry.add(node_type, replace=True)
        for node_type in SCENARIO_NODE_TYPES:
            if node_type.name not in registry:  # a custom kind of that name stays
                registry.add(node_type)
        for entry in entry_points(group=ENTRY_POINT_GROUP):
            entry.load()
    return registry
