"""A ``TreeDocument`` written as YAML, in one canonical layout that reads back identical.

Leaves go on one line (``- Learn: {name: save_victim, brain: navigator}``), composites list
their ``children:``, decorators their ``child:``. The main tree is ``root:``, every other
tree goes under ``subtrees:`` (a multi-file XML tree becomes one YAML file this way).
Comments are written on their own lines before what they belong to: a node, a brain, a
top-level key.
"""

from __future__ import annotations

from collections.abc import Collection
from typing import Any

from mdrlbt.dsl.model import END_COMMENTS, FORMAT_VERSION, NodeDoc, TreeDocument
from mdrlbt.dsl.scalars import write_text, write_value

INDENT = "  "
FLOW_WIDTH = 96
BTCPP_DECORATORS = frozenset(
    {
        "Inverter",
        "ForceSuccess",
        "ForceFailure",
        "Repeat",
        "RetryUntilSuccessful",
        "KeepRunningUntilFailure",
        "Delay",
        "Timeout",
        "RunOnce",
        "Precondition",
        "SkipUnlessUpdated",
        "WaitValueUpdate",
        "LoopInt",
        "LoopDouble",
        "LoopString",
        "LoopBool",
    }
)


def decorator_kinds(doc: TreeDocument, known: Collection[str] = ()) -> frozenset[str]:
    """Kinds written with ``child:``: BT.CPP's decorators, the ``known`` ones (the
    registry's, given by the caller), the file's own."""
    kinds = set(BTCPP_DECORATORS) | set(known)
    kinds.update(k for k, m in doc.node_models.items() if m.get("category") == "Decorator")
    return frozenset(kinds)


def comment_lines(comments: list[str], column: int) -> list[str]:
    pad = " " * column
    return [f"{pad}# {text}" if text else f"{pad}#" for text in comments]


def _flow_node(node: NodeDoc) -> str:
    if not node.attrs:
        return write_text(node.kind)
    attrs = ", ".join(f"{write_text(k)}: {write_text(a.value)}" for k, a in node.attrs.items())
    return f"{write_text(node.kind)}: {{{attrs}}}"


def _write_node(node: NodeDoc, column: int, lines: list[str], decorators: Collection[str]) -> str:
    """Append the lines of ``node``'s body (for a key at ``column``); return the key's text."""
    if not node.children:
        flow = _flow_node(node)
        if not node.attrs or column + len(flow) <= FLOW_WIDTH:
            return flow
    pad = " " * (column + 2)
    lines.extend(f"{pad}{write_text(k)}: {write_text(a.value)}" for k, a in node.attrs.items())
    if len(node.children) == 1 and node.kind in decorators:
        child = node.children[0]
        nested: list[str] = []
        head = _write_node(child, column + 4, nested, decorators)
        if nested or child.attrs or child.comments:
            lines.append(f"{pad}child:")
            lines.extend(comment_lines(child.comments, column + 4))
            lines.append(f"{pad}{INDENT}{head}")
            lines.extend(nested)
        else:
            lines.append(f"{pad}child: {head}")
        lines.extend(comment_lines(child.after_comments, column + 4))
    elif node.children:
        lines.append(f"{pad}children:")
        for child in node.children:
            nested = []
            head = _write_node(child, column + 6, nested, decorators)
            lines.extend(comment_lines(child.comments, column + 4))
            lines.append(f"{pad}{INDENT}- {head}")
            lines.extend(nested)
            lines.extend(comment_lines(child.after_comments, column + 4))
    return f"{write_text(node.kind)}:"


def _write_data(value: Any, depth: int, lines: list[str]) -> str:
    """Append the lines of ``value`` below a key; return what follows ``key:`` on its line."""
    if isinstance(value, dict):
        if not value:
            return " {}"
        lines.extend(_data_block(value, depth))
        return ""
    if isinstance(value, list):
        if all(not isinstance(item, dict | list) for item in value):
            return " [" + ", ".join(write_value(item) for item in value) + "]"
        for item in value:
            nested: list[str] = []
            head = _write_data(item, depth + 1, nested)
            lines.append(f"{INDENT * depth}-{head}")
            lines.extend(nested)
        return ""
    return " " + write_value(value)


def _data_block(value: dict[str, Any], depth: int) -> list[str]:
    lines: list[str] = []
    for key, item in value.items():
        nested: list[str] = []
        head = _write_data(item, depth + 1, nested)
        lines.append(f"{INDENT * depth}{write_text(str(key))}:{head}")
        lines.extend(nested)
    return lines


def _key(doc: TreeDocument, key: str, text: str, lines: list[str]) -> None:
    lines.extend(comment_lines(doc.comments.get(key, []), 0))
    lines.append(text)


def _write_tree(tree: NodeDoc, column: int, lines: list[str], decorators: Collection[str]) -> None:
    nested: list[str] = []
    head = _write_node(tree, column, nested, decorators)
    lines.extend(comment_lines(tree.comments, column))
    lines.append(" " * column + head)
    lines.extend(nested)
    lines.extend(comment_lines(tree.after_comments, column))


def write_yaml(doc: TreeDocument, decorators: Collection[str] = ()) -> str:
    """The document as YAML text; ``decorators`` are kinds beyond BT.CPP's that are written
    with ``child:`` (the registry's decorators)."""
    lines: list[str] = []
    _key(doc, "mdrlbt", f"mdrlbt: {FORMAT_VERSION}", lines)
    if doc.name is not None:
        _key(doc, "name", f"name: {write_text(doc.name)}", lines)
    if doc.scenario is not None:
        _key(doc, "scenario", f"scenario: {write_text(doc.scenario)}", lines)
    if doc.main_tree != "main":
        _key(doc, "main_tree", f"main_tree: {write_text(doc.main_tree)}", lines)
    if doc.brains:
        _key(doc, "brains", "brains:", lines)
        for name, brain in doc.brains.items():
            lines.extend(comment_lines(brain.comments, 2))
            lines.append(f"{INDENT}{write_text(name)}:" + (" {}" if not brain.settings else ""))
            lines.extend(_data_block(brain.settings, 2))
    if doc.node_models:
        _key(doc, "node_models", "node_models:", lines)
        lines.extend(_data_block(doc.node_models, 1))
    decorators = decorator_kinds(doc, decorators)
    subtrees = [(tree_id, tree) for tree_id, tree in doc.trees.items() if tree_id != doc.main_tree]
    if doc.main_tree in doc.trees:
        _key(doc, "root", "root:", lines)
        _write_tree(doc.trees[doc.main_tree], 2, lines, decorators)
    if subtrees:
        _key(doc, "subtrees", "subtrees:", lines)
        for tree_id, tree in subtrees:
            lines.append(f"{INDENT}{write_text(tree_id)}:")
            _write_tree(tree, 4, lines, decorators)
    lines.extend(comment_lines(doc.comments.get(END_COMMENTS, []), 0))
    return "\n".join(lines) + "\n"
