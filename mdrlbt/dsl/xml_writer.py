"""A ``TreeDocument`` written as BehaviorTree.CPP v4 XML that reads back identical.

Every node is written as ``<Kind .../>`` (BT.CPP accepts the ID as element name), trees in
document order with the main tree first, then the brains and the node models.
``write_instance_xml`` writes the tree as one instance of it runs, in the layout of
BehaviorTree.CPP's ``WriteTreeToXML`` (what its ``FileLogger2`` puts in a ``.btlog``). A document
read from several files is written as one file. Comments are written as ``<!-- ... -->``
before what they belong to (a file's top-level comments before ``<root>``), a node's
``after_comments`` after it, processing instructions as themselves.
"""

from __future__ import annotations

import re
from typing import Any

from mdrlbt.dsl.model import (
    END_COMMENTS,
    FORMAT_VERSION,
    NodeDoc,
    ProcessingInstruction,
    TreeDocument,
)
from mdrlbt.dsl.xml_brains import BRAIN_ID, BrainWriteError, split_settings

INDENT = "  "
HEADER_KEYS = ("mdrlbt", "name", "scenario", "main_tree")
_ESCAPES = {
    "&": "&amp;",
    "<": "&lt;",
    ">": "&gt;",
    '"': "&quot;",
    "\t": "&#9;",
    "\n": "&#10;",
    "\r": "&#13;",
}


def xml_attr_text(value: str) -> str:
    """``value`` escaped for a double-quoted attribute, whitespace kept exactly."""
    return "".join(_ESCAPES.get(char, char) for char in value)


def xml_text(value: str) -> str:
    """``value`` escaped for element text (a carriage return kept as a reference, since
    XML parsers turn a literal one into a line feed)."""
    return (
        value.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace("\r", "&#13;")
    )


def xml_comment(text: str) -> str:
    """``text`` as an XML comment (which cannot hold ``--`` or end in ``-``)."""
    while "--" in text:
        text = text.replace("--", "- -")
    return f"<!-- {text} -->" if text else "<!-- -->"


PI_TEXT = re.compile(r"<\?(?!xml[\s?])[A-Za-z_][\w.-]*(\s((?!\?>).)*)?\?>", re.IGNORECASE)
"""A comment that is a processing instruction as written (a YAML file keeps an XML file's
instructions as comments), other than the reserved ``<?xml ...?>``."""


def _comment_or_instruction(text: str) -> str:
    if isinstance(text, ProcessingInstruction) or PI_TEXT.fullmatch(text):
        return text
    return xml_comment(text)


def _comments(comments: list[str], depth: int, lines: list[str]) -> None:
    """Comments, and processing instructions as themselves."""
    lines.extend(INDENT * depth + _comment_or_instruction(text) for text in comments)


def _attrs(pairs: list[tuple[str, str]]) -> str:
    return "".join(f' {name}="{xml_attr_text(value)}"' for name, value in pairs)


def _write_node(node: NodeDoc, depth: int, lines: list[str]) -> None:
    pad = INDENT * depth
    _comments(node.comments, depth, lines)
    attrs = _attrs([(name, attr.value) for name, attr in node.attrs.items()])
    if not node.children:
        lines.append(f"{pad}<{node.kind}{attrs}/>")
    else:
        lines.append(f"{pad}<{node.kind}{attrs}>")
        for child in node.children:
            _write_node(child, depth + 1, lines)
        lines.append(f"{pad}</{node.kind}>")
    _comments(node.after_comments, depth, lines)


def _write_settings(
    tag: str,
    first: list[tuple[str, str]],
    data: dict[str, Any],
    top: bool,
    depth: int,
    lines: list[str],
) -> None:
    attrs, elements = split_settings(data, top)
    pad = INDENT * depth
    head = f"{pad}<{tag}{_attrs(first + attrs)}"
    if not elements:
        lines.append(head + "/>")
        return
    lines.append(head + ">")
    for name, nested in elements:
        _write_settings(name, [], nested, False, depth + 1, lines)
    lines.append(f"{pad}</{tag}>")


def _write_models(models: dict[str, dict[str, Any]], lines: list[str]) -> None:
    if not models:
        lines.append(f"{INDENT}<TreeNodesModel/>")
        return
    lines.append(f"{INDENT}<TreeNodesModel>")
    for node_id, model in models.items():
        extra = list(model.get("attributes", {}).items())
        head = f"{INDENT * 2}<{model['category']}{_attrs([('ID', node_id), *extra])}"
        ports = model.get("ports", {})
        if not ports:
            lines.append(head + "/>")
            continue
        lines.append(head + ">")
        for port, spec in ports.items():
            tag = f"{spec['direction']}_port"
            pairs = [("name", port)] + [(k, spec[k]) for k in ("type", "default") if k in spec]
            description = spec.get("description")
            text = f">{xml_text(description)}</{tag}>" if description else "/>"
            lines.append(f"{INDENT * 3}<{tag}{_attrs(pairs)}{text}")
        lines.append(f"{INDENT * 2}</{model['category']}>")
    lines.append(f"{INDENT}</TreeNodesModel>")


def write_xml(doc: TreeDocument, models: dict[str, dict[str, Any]] | None = None) -> str:
    """The document as XML text; ``BrainWriteError`` if a brain holds what XML cannot.
    ``models``: node models written after the file's own (``doc.node_models``), in the
    same shape (the declarations of the kinds BehaviorTree.CPP lacks)."""
    root_attrs = [
        ("BTCPP_format", "4"),
        ("main_tree_to_execute", doc.main_tree),
        ("mdrlbt", str(FORMAT_VERSION)),
    ]
    root_attrs += [
        (key, value) for key in ("name", "scenario") if (value := getattr(doc, key)) is not None
    ]
    lines = ['<?xml version="1.0" encoding="UTF-8"?>']
    for key in HEADER_KEYS:
        _comments(doc.comments.get(key, []), 0, lines)
    lines.append(f"<root{_attrs(root_attrs)}>")
    if doc.brains:
        _comments(doc.comments.get("brains", []), 1, lines)
        lines.append(f"{INDENT}<Brains>")
        for name, brain in doc.brains.items():
            _comments(brain.comments, 2, lines)
            try:
                _write_settings("Brain", [(BRAIN_ID, name)], brain.settings, True, 2, lines)
            except BrainWriteError as error:
                raise BrainWriteError(f"brain '{name}': {error}") from None
        lines.append(f"{INDENT}</Brains>")
    for index, (tree_id, tree) in enumerate(doc.trees.items()):
        if index < 2:
            _comments(doc.comments.get("root" if index == 0 else "subtrees", []), 1, lines)
        lines.append(f'{INDENT}<BehaviorTree ID="{xml_attr_text(tree_id)}">')
        _write_node(tree, 2, lines)
        lines.append(f"{INDENT}</BehaviorTree>")
    extra = {kind: model for kind, model in (models or {}).items() if kind not in doc.node_models}
    if doc.node_models or extra:
        _comments(doc.comments.get("node_models", []), 1, lines)
        _write_models({**doc.node_models, **extra}, lines)
    _comments(doc.comments.get(END_COMMENTS, []), 1, lines)
    lines.append("</root>")
    return "\n".join(lines) + "\n"


def _instance_pairs(node: NodeDoc, uid: int, path: str) -> tuple[list[tuple[str, str]], str]:
    """The attributes ``addTreeToXML`` writes for ``node`` (``name`` or a SubTree's ``ID``
    and ``_fullpath`` first, then ``_uid``, then the node's own), and a SubTree's path."""
    if node.kind != "SubTree":
        pairs = [("name", node.attr("name") or node.kind), ("_uid", str(uid))]
        return pairs + [(k, a.value) for k, a in node.attrs.items() if k != "name"], ""
    tree_id = node.attr("ID") or ""
    label = node.attr("name") or f"{tree_id}::{uid}"
    full_path = f"{path}/{label}" if path else label
    pairs = [("ID", tree_id), ("_fullpath", full_path), ("_uid", str(uid))]
    return pairs + [(k, a.value) for k, a in node.attrs.items() if k not in ("ID", "name")], (
        full_path
    )


def write_instance_xml(doc: TreeDocument, node_models: dict[str, dict[str, Any]]) -> str:
    """The main tree as one instance of it runs, as BehaviorTree.CPP's ``WriteTreeToXML``
    writes a tree with its metadata: every SubTree instance as a ``<BehaviorTree ID
    _fullpath>`` of its own (in the order they are created), every node with its ``name``
    and its ``_uid`` (numbered from 1 in creation order: depth first, a SubTree's nodes
    right after the SubTree node, as ``mdrlbt.bt.status_log.uids_in_order``), then
    ``<TreeNodesModel>`` with ``node_models`` (the document's own models win)."""
    blocks: list[list[str]] = []
    uid = 0
    # (node, path, depth, block) to open, or (None, closing line, 0, block) to close
    stack: list[tuple[NodeDoc | None, str, int, list[str]]] = []

    def start_instance(tree_id: str, path: str) -> None:
        block = [f"{INDENT}<BehaviorTree{_attrs([('ID', tree_id), ('_fullpath', path)])}>"]
        blocks.append(block)
        stack.append((None, f"{INDENT}</BehaviorTree>", 0, block))
        stack.append((doc.trees[tree_id], path, 2, block))

    start_instance(doc.main_tree, "")
    while stack:
        node, path, depth, block = stack.pop()
        if node is None:
            block.append(path)
            continue
        uid += 1
        pad = INDENT * depth
        pairs, subtree_path = _instance_pairs(node, uid, path)
        if node.kind == "SubTree":
            block.append(f"{pad}<SubTree{_attrs(pairs)}/>")
            start_instance(pairs[0][1], subtree_path)
        elif not node.children:
            block.append(f"{pad}<{node.kind}{_attrs(pairs)}/>")
        else:
            block.append(f"{pad}<{node.kind}{_attrs(pairs)}>")
            stack.append((None, f"{pad}</{node.kind}>", 0, block))
            stack.extend((child, path, depth + 1, block) for child in reversed(node.children))
    lines = ['<root BTCPP_format="4">']
    for block in blocks:
        lines.extend(block)
    _write_models({**node_models, **doc.node_models}, lines)
    lines.append("</root>")
    return "\n".join(lines) + "\n"
