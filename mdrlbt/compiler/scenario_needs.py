"""What a tree needs of a scenario, known without MuJoCo: which of its nodes can only run in
a simulated world, and the shape of each brain's transitions (for the memory estimate).

Scenario nodes (``TaskDone``, ``MoveTo``, ...) read a copy of the world, and learning nodes
(``Learn``, ``LearningSequence``, ...) train in one: a tree holding any of them needs a
``scenario:``, and cannot be ticked by ``mdrlbt tick``, which runs logic only.
"""

from __future__ import annotations

from pydantic import ValidationError

from mdrlbt.bt.registry import Category
from mdrlbt.compiler.memory_checks import BrainShape
from mdrlbt.dsl.diagnostics import Diagnostic
from mdrlbt.dsl.model import NodeDoc, TreeDocument
from mdrlbt.node_kinds import default_registry
from mdrlbt.rl.config import BrainSettings
from mdrlbt.sim.node_types import SCENARIO_NODE_TYPES
from mdrlbt.sim.scenario_catalog import ACTION_SPACES, scenario_names, task_group_sizes
from mdrlbt.sim.task_config import TaskConfig

_SCENARIO_KINDS = frozenset(node_type.name for node_type in SCENARIO_NODE_TYPES)


def is_learning_kind(kind: str) -> bool:
    node_type = default_registry().get(kind)
    return node_type is not None and node_type.learning


def world_nodes(doc: TreeDocument) -> list[NodeDoc]:
    """The nodes of ``doc`` that only run in a simulated world (scenario and learning
    nodes), in file order."""
    return [
        node for node in doc.walk() if node.kind in _SCENARIO_KINDS or is_learning_kind(node.kind)
    ]


def missing_scenario_problem(doc: TreeDocument) -> Diagnostic | None:
    """A tree with scenario or learning nodes must name its scenario: a diagnostic at the
    first such node when it names none."""
    if doc.scenario is not None:
        return None
    needing = world_nodes(doc)
    if not needing:
        return None
    node = needing[0]
    return Diagnostic(
        node.pos,
        f"{node.kind} runs in a scenario, but the tree names none",
        "add 'scenario: NAME' at the top (built-in: "
        + ", ".join(scenario_names())
        + "; or a path to a scenario folder of your own)",
        code="scenario",
    )


def brain_shapes(doc: TreeDocument, config: TaskConfig) -> list[BrainShape]:
    """Each valid, used brain's observation size and action space in ``config``'s
    scenario, as training builds them (an option brain also sees which child runs)."""
    sizes = task_group_sizes(config)
    registry = default_registry()
    children: dict[str, int] = {}
    for node in doc.walk():
        node_type = registry.get(node.kind)
        brain = node.attr("brain")
        if (
            node_type is not None
            and node_type.learning
            and node_type.category is Category.CONTROL
            and brain is not None
        ):
            children.setdefault(brain, len(node.children))
    shapes = []
    for name, brain_doc in doc.brains.items():
        try:
            settings = BrainSettings.model_validate(brain_doc.settings)
        except ValidationError:
            continue  # reported by the brain checks
        obs_size = sum(sizes.get(group, 0) for group in settings.observations)
        if settings.actions is not None:
            shape = ACTION_SPACES.get(settings.actions)
            if shape is None:
                continue
            discrete, size = shape.discrete, shape.size
        elif name in children:
            discrete, size = True, max(children[name], 1)
            obs_size += size
        else:
            continue
        shapes.append(BrainShape(name, settings, obs_size, discrete, size))
    return shapes
