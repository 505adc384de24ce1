"""Checks on single nodes, one idea each: node type, child count, port names, required
ports, port value types, scripts, Parallel thresholds. Each appends diagnostics to the
context; none stops the others, so one run reports every problem."""

from __future__ import annotations

from collections.abc import Callable

from mdrlbt.bt.conditions import CONDITION_ATTRIBUTES
from mdrlbt.bt.parallel import resolve_count
from mdrlbt.bt.ports import ConversionError, blackboard_key, convert_text
from mdrlbt.bt.registry import Category, NodeType, PortSpec
from mdrlbt.bt.script import ScriptSyntaxError
from mdrlbt.bt.script_ports import ScriptCode
from mdrlbt.compiler.context import (
    COMMON_ATTRIBUTES,
    CheckContext,
    attribute_offset_pos,
    cached_script,
)
from mdrlbt.dsl.model import NodeDoc
from mdrlbt.dsl.names import choices_hint

NodeCheck = Callable[[CheckContext, NodeDoc, NodeType], None]


def check_node_type(ctx: CheckContext, node: NodeDoc) -> NodeType | None:
    node_type = ctx.node_type(node.kind)
    if node_type is None:
        suggestions = ctx.registry.suggest(node.kind)
        hint = (
            f"did you mean '{suggestions[0]}'?"
            if suggestions
            else "register it with @register_node or declare it in TreeNodesModel"
        )
        ctx.error(node.pos, f"unknown node type '{node.kind}'", hint, "node.unknown_type")
    return node_type


def _children(count: int) -> str:
    return f"{count} child" if count == 1 else f"{count} children"


def check_child_count(ctx: CheckContext, node: NodeDoc, node_type: NodeType) -> None:
    count, low, high = len(node.children), node_type.min_children, node_type.max_children
    if high == 0 and count > 0:
        message = f"{node.kind} takes no children, got {count}"
    elif low == high == 1 and count != 1:
        message = f"{node.kind} takes exactly one child, got {count}"
    elif low == high and count != low:
        message = f"{node.kind} takes exactly {_children(low)}, got {count}"
    elif count < low:
        message = f"{node.kind} needs at least {_children(low)}, got {count}"
    elif high is not None and count > high:
        message = f"{node.kind} takes at most {_children(high)}, got {count}"
    else:
        return
    ctx.error(node.pos, message, code="node.children")


def _allowed(node_type: NodeType) -> list[str]:
    return [spec.name for spec in node_type.ports]


def check_port_names(ctx: CheckContext, node: NodeDoc, node_type: NodeType) -> None:
    is_subtree = node_type.category is Category.SUBTREE
    for name, attribute in node.attrs.items():
        if name in COMMON_ATTRIBUTES or name in CONDITION_ATTRIBUTES:
            continue
        if node_type.port(name) is not None:
            continue
        if is_subtree and not name.startswith("_"):
            continue  # a port remapping of the included tree
        valid = _allowed(node_type)
        hint = (
            choices_hint(name, valid, "valid ports", quoted=True) if valid else "it takes no ports"
        )
        ctx.error(attribute.pos, f"{node.kind}: unknown port '{name}'", hint, "port.unknown")


def check_required_ports(ctx: CheckContext, node: NodeDoc, node_type: NodeType) -> None:
    for spec in node_type.ports:
        if spec.required and spec.name not in node.attrs:
            hint = f'add {spec.name}="..."' + (f": {spec.description}" if spec.description else "")
            ctx.error(
                node.pos,
                f"{node.kind}: missing required port '{spec.name}'",
                hint,
                "port.missing",
            )


def _check_script(ctx: CheckContext, node: NodeDoc, name: str, label: str) -> None:
    attribute = node.attrs[name]
    try:
        cached_script(attribute.value)
    except ScriptSyntaxError as error:
        ctx.error(
            attribute_offset_pos(attribute, error.offset),
            f"{node.kind}: {label} '{name}': {error.message}",
            code="script.syntax",
        )


def check_port_values(ctx: CheckContext, node: NodeDoc, node_type: NodeType) -> None:
    for name, attribute in node.attrs.items():
        spec = node_type.port(name)
        if spec is None or blackboard_key(attribute.value) is not None:
            continue
        if spec.type is ScriptCode:
            _check_script(ctx, node, name, "script in port")
            continue
        if spec.direction != "input" and spec.type is object:
            continue  # an output given as a plain name is that entry's key
        try:
            convert_text(attribute.value, spec.type, spec.choices)
        except ConversionError as error:
            ctx.error(attribute.pos, f"{node.kind}: port '{name}' {error}", code="port.value_type")


def check_condition_scripts(ctx: CheckContext, node: NodeDoc, node_type: NodeType) -> None:
    for name in CONDITION_ATTRIBUTES:
        if name in node.attrs:
            _check_script(ctx, node, name, "script in")


def _count_value(node: NodeDoc, spec: PortSpec) -> int | None:
    text = node.attr(spec.name)
    if text is None:
        return spec.default if isinstance(spec.default, int) else None
    try:
        return convert_text(text, int)
    except ConversionError:
        return None  # reported by check_port_values


def check_parallel_counts(ctx: CheckContext, node: NodeDoc, node_type: NodeType) -> None:
    if node_type.name not in ("Parallel", "ParallelAll"):
        return
    children = len(node.children)
    for spec in node_type.ports:
        value = _count_value(node, spec)
        if value is None or children == 0:
            continue
        required = resolve_count(value, children)
        if required > children:
            attribute = node.attrs.get(spec.name)
            ctx.error(
                attribute.pos if attribute is not None else node.pos,
                f"{node.kind}: {spec.name} {value} exceeds the number of children ({children})",
                f"use a value from {-children - 1} to {children}; -1 means all children",
                "parallel.count",
            )


_LOOP_ELEMENTS = {"LoopInt": int, "LoopBool": bool, "LoopDouble": float, "LoopString": str}


def check_loop_queue(ctx: CheckContext, node: NodeDoc, node_type: NodeType) -> None:
    element_type = _LOOP_ELEMENTS.get(node_type.name)
    attribute = node.attrs.get("queue")
    if element_type is None or attribute is None or blackboard_key(attribute.value) is not None:
        return
    if attribute.value == "":
        return
    for number, part in enumerate(attribute.value.split(";"), start=1):
        try:
            convert_text(part, element_type)
        except ConversionError as error:
            ctx.error(
                attribute.pos,
                f"{node.kind}: port 'queue' element {number} {error}",
                "separate the elements with ';', e.g. queue=\"1;2;3\"",
                "port.value_type",
            )
            return


NODE_CHECKS: tuple[NodeCheck, ...] = (
    check_child_count,
    check_port_names,
    check_required_ports,
    check_port_values,
    check_condition_scripts,
    check_parallel_counts,
    check_loop_queue,
)


def check_nodes(ctx: CheckContext) -> None:
    for node in ctx.doc.walk():
        node_type = check_node_type(ctx, node)
        if node_type is None:
            continue
        for node_check in NODE_CHECKS:
            node_check(ctx, node, node_type)
