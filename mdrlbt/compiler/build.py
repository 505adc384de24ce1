"""Turn a checked document into a :class:`Blueprint`: expand SubTrees, convert port values,
parse scripts, choose node classes. Iterative, so any depth builds."""

from __future__ import annotations

from typing import Any

from mdrlbt.bt.conditions import CONDITION_ATTRIBUTES, with_conditions
from mdrlbt.bt.ports import Constant, blackboard_key, convert_text
from mdrlbt.bt.registry import Direction, NodeType
from mdrlbt.bt.script_ports import ScriptCode
from mdrlbt.compiler.blueprint import (
    CONSTANT,
    INPUT,
    OUTPUT,
    Blueprint,
    NodePlan,
    PortPlan,
    ScopePlan,
    parkable_leaves,
)
from mdrlbt.compiler.context import COMMON_ATTRIBUTES, CheckContext, cached_script
from mdrlbt.dsl.model import NodeDoc
from mdrlbt.rl.config import BrainSettings

_SUBTREE_OWN = frozenset({"ID", "_autoremap", *COMMON_ATTRIBUTES, *CONDITION_ATTRIBUTES})


def _port_plans(node: NodeDoc, node_type: NodeType) -> tuple[PortPlan, ...]:
    plans: list[PortPlan] = []
    for spec in node_type.ports:
        text = node.attr(spec.name)
        key = blackboard_key(text) if text is not None else None
        if key == "=":
            key = spec.name
        literal_inout = (
            spec.direction == Direction.INOUT
            and key is None
            and text is not None
            and spec.type is not object
        )
        if spec.direction != Direction.INPUT and not literal_inout:
            # an output given as a plain name is that entry's key
            plans.append(PortPlan(spec.name, OUTPUT, key=key or text or spec.name))
        elif key is not None:
            plans.append(PortPlan(spec.name, INPUT, key=key, value_type=spec.type))
        elif text is None:
            plans.append(PortPlan(spec.name, CONSTANT, constant=Constant(spec.default)))
        elif spec.type is ScriptCode:
            plans.append(PortPlan(spec.name, CONSTANT, constant=Constant(cached_script(text))))
        else:
            value = convert_text(text, spec.type, spec.choices)
            plans.append(PortPlan(spec.name, CONSTANT, constant=Constant(value)))
    return tuple(plans)


def _subtree_scope(node: NodeDoc, parent: int) -> ScopePlan:
    remaps: list[tuple[str, str]] = []
    literals: list[tuple[str, str]] = []
    for name, attribute in node.attrs.items():
        if name in _SUBTREE_OWN:
            continue
        key = blackboard_key(attribute.value)
        if key is None:
            literals.append((name, attribute.value))
        else:
            remaps.append((name, name if key == "=" else key))
    autoremap_text = node.attr("_autoremap")
    autoremap = bool(convert_text(autoremap_text, bool)) if autoremap_text else False
    return ScopePlan(parent, autoremap, tuple(remaps), tuple(literals))


def _node_plan(ctx: CheckContext, node: NodeDoc, scope: int, child_count: int) -> NodePlan:
    node_type = ctx.node_type(node.kind)
    assert node_type is not None  # check() reported unknown kinds
    try:
        node_class = node_type.node_class()
    except (LookupError, ImportError) as error:
        ctx.error(
            node.pos,
            f"{node.kind}: its implementation could not be loaded: {error}",
            code="node.implementation",
        )
        node_class = type(node.kind, (), {})
    conditions = tuple(
        (attribute, cached_script(node.attrs[attribute].value))
        for attribute in CONDITION_ATTRIBUTES
        if attribute in node.attrs
    )
    if conditions:
        node_class = with_conditions(node_class)
    is_subtree = node.kind == "SubTree"
    name = node.attr("name") or (node.attr("ID") if is_subtree else None) or node.kind
    ports = () if is_subtree else _port_plans(node, node_type)
    return NodePlan(node_class, name, node.kind, scope, ports, child_count, node.pos, conditions)


def build_blueprint(ctx: CheckContext) -> Blueprint:
    doc = ctx.doc
    scopes: list[ScopePlan] = [ScopePlan(-1)]
    plans: list[NodePlan] = []
    deepest = 0
    # (node, scope, depth, children already pushed?)
    stack: list[tuple[NodeDoc, int, int, bool]] = [(doc.root, 0, 1, False)]
    while stack:
        node, scope, depth, expanded = stack.pop()
        if expanded:
            children = 1 if node.kind == "SubTree" else len(node.children)
            plans.append(_node_plan(ctx, node, scope, children))
            continue
        deepest = max(deepest, depth)
        stack.append((node, scope, depth, True))
        if node.kind == "SubTree":
            scopes.append(_subtree_scope(node, scope))
            stack.append((doc.trees[node.attr("ID") or ""], len(scopes) - 1, depth + 1, False))
        else:
            for child in reversed(node.children):
                stack.append((child, scope, depth + 1, False))
    brains: dict[str, Any] = {}
    for brain_name, brain in doc.brains.items():
        brains[brain_name] = BrainSettings.model_validate(brain.settings)
    nodes = tuple(plans)
    name = doc.name or doc.main_tree
    return Blueprint(name, nodes, tuple(scopes), deepest, brains, parkable_leaves(nodes))
