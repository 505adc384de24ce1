"""Scenario node types, declared by name and ports only (this module imports no mujoco).

Their implementations read and act on a copy of the world through its ``CopyView`` (the
tree instance's context): conditions on the task state, and scripted navigation for the
paper's hand-written BT baseline. Names given in ports (``task``, ``item``, ``object``)
are the keys of the scenario's task.yaml; nodes resolve them to indices when built.
"""

from __future__ import annotations

from mdrlbt.bt.registry import Category, Direction, NodeType, PortSpec

_IMPLEMENTATIONS = "mdrlbt.sim.nodes"


def _lazy(class_name: str, module: str = _IMPLEMENTATIONS):  # noqa: ANN202 - see NodeType
    def load() -> type:
        import importlib

        return getattr(importlib.import_module(module), class_name)

    return load


_TASK = PortSpec("task", str, description="a task of the scenario's task.yaml")
_ITEM = PortSpec("item", str, description="an item object (extinguisher) of task.yaml")
_OBJECT = PortSpec("object", str, description="an object of the scenario's task.yaml")
_OBJECTS = PortSpec(
    "objects", str, description="objects of the scenario's task.yaml, separated by commas"
)

SCENARIO_NODE_TYPES = (
    NodeType(
        "TaskDone",
        Category.CONDITION,
        (_TASK,),
        factory=_lazy("TaskDone"),
        description="Success when the task is done in this episode.",
    ),
    NodeType(
        "TaskRequired",
        Category.CONDITION,
        (_TASK,),
        factory=_lazy("TaskRequired"),
        description="Success when the episode requires the task (its objects are present).",
    ),
    NodeType(
        "Holding",
        Category.CONDITION,
        (_ITEM,),
        factory=_lazy("Holding"),
        description="Success while the agent holds the item.",
    ),
    NodeType(
        "ObjectVisible",
        Category.CONDITION,
        (_OBJECT,),
        factory=_lazy("ObjectVisible"),
        description="Success while the object is present and not used up.",
    ),
    NodeType(
        "Near",
        Category.CONDITION,
        (_OBJECT, PortSpec("radius", float, default=1.0, description="metres")),
        factory=_lazy("Near"),
        description="Success while the agent is within radius of the object.",
    ),
    NodeType(
        "SetTarget",
        Category.ACTION,
        (_OBJECT,),
        factory=_lazy("SetTarget"),
        description="Make the object the copy's target (the 'target' observation group).",
    ),
    NodeType(
        "MoveTo",
        Category.ACTION,
        (_OBJECT,),
        factory=_lazy("MoveTo"),
        description="Scripted navigation to the object around the walls, keeping out of "
        "zones the rules forbid (the hand-written BT baseline); Running while moving, "
        "Success when reached, Failure if absent or unreachable.",
        drives=True,
    ),
    NodeType(
        "SetNearest",
        Category.ACTION,
        (
            _OBJECTS,
            PortSpec(
                "output_key",
                str,
                Direction.OUTPUT,
                description="blackboard entry that receives the chosen object's name",
            ),
        ),
        factory=_lazy("SetNearest", "mdrlbt.sim.nearest"),
        description="Write the nearest listed object (by path around the walls) that is "
        "present, reachable and worth visiting now (its task open and doable with the items "
        "held, or an item a pending task needs); Failure when there is none.",
    ),
)
