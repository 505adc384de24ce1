"""The document model every loader produces and every writer and the compiler consume.

A tree file, YAML or XML, becomes one ``TreeDocument``. Attribute values are kept as the
strings BehaviorTree.CPP would see (``num_attempts="3"``, ``value="{target}"``), so YAML and
XML convert into each other without loss; the compiler gives them their types. Every node,
attribute and brain keeps the ``SourcePos`` it came from, and the comments written beside
it (``# ...`` in YAML, ``<!-- ... -->`` in XML); neither positions nor comments are part of a
document's identity (``same_document`` compares documents without them).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from mdrlbt.dsl.diagnostics import SourcePos

FORMAT_VERSION = 1
END_COMMENTS = "#end"
"""The key of ``TreeDocument.comments`` for comments after everything else in a file."""


class ProcessingInstruction(str):
    """An XML processing instruction (``<?xml-stylesheet href="t.xsl"?>``) kept among the
    comments: its text is the instruction as written, so a YAML file shows it as a comment,
    and the XML writer writes it back as an instruction."""

    target: str
    data: str

    @classmethod
    def of(cls, target: str, data: str) -> ProcessingInstruction:
        made = cls(f"<?{target} {data}?>" if data else f"<?{target}?>")
        made.target, made.data = target, data
        return made


@dataclass(slots=True)
class Attribute:
    """An attribute's value as text, where its name is (``pos``) and where its value's text
    starts (``value_pos``, after the opening quote if quoted).

    ``value_anchors`` is empty when the value is a verbatim copy of one line of the source;
    otherwise (XML entities such as ``&amp;``, YAML escapes, a value over several lines) it
    lists ``(offset in the value, position in the file)`` at every place where the value and
    the source stop running in step, first at offset 0. ``pos_at`` uses them.
    """

    value: str
    pos: SourcePos
    value_pos: SourcePos | None = None
    value_anchors: tuple[tuple[int, SourcePos], ...] = ()

    def pos_at(self, offset: int) -> SourcePos:
        """The file position of character ``offset`` of the value."""
        if self.value_anchors:
            start, where = self.value_anchors[0]
            for anchor in self.value_anchors:
                if anchor[0] > offset:
                    break
                start, where = anchor
            return SourcePos(where.file, where.line, where.column + offset - start)
        where = self.value_pos or self.pos
        before = self.value[:offset]
        newlines = before.count("\n")
        if newlines == 0:
            return SourcePos(where.file, where.line, where.column + offset)
        return SourcePos(where.file, where.line + newlines, offset - before.rfind("\n"))


@dataclass(slots=True)
class NodeDoc:
    """One node: its kind (``Sequence``, ``RetryUntilSuccessful``, ``Learn``, a custom ID),
    its attributes in file order, and its children (decorators have exactly one)."""

    kind: str
    pos: SourcePos
    attrs: dict[str, Attribute] = field(default_factory=dict)
    children: list[NodeDoc] = field(default_factory=list)
    comments: list[str] = field(default_factory=list)
    """Comment lines written before the node or beside it and its attributes, without the
    ``#`` (or ``<!--``/``-->``) and one space after it."""
    after_comments: list[str] = field(default_factory=list)
    """Comment lines written after the node, where nothing follows before its parent ends
    (XML comments after a last child); writers put them right after the node."""

    def attr(self, name: str) -> str | None:
        found = self.attrs.get(name)
        return None if found is None else found.value

    def walk(self) -> Iterator[NodeDoc]:
        """This node and every node below it, in file order (depth first, without recursion,
        so a tree of any depth walks)."""
        stack = [self]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(node.children))


@dataclass(slots=True)
class BrainDoc:
    """A brain: one policy (network, buffer, optimizer) shared by every node naming it.

    ``settings`` holds the brain's keys other than its name as plain data (algorithm,
    observations, actions, hyperparameters, network_settings, reward_signals, init_from,
    frozen, ...); ``mdrlbt.rl.config.BrainSettings`` validates them.
    """

    name: str
    pos: SourcePos
    settings: dict[str, Any] = field(default_factory=dict)
    key_pos: dict[str, SourcePos] = field(default_factory=dict)
    comments: list[str] = field(default_factory=list)


@dataclass(slots=True)
class TreeDocument:
    """A whole file: format version, name, scenario, brains, named trees and the main tree.

    ``trees`` maps a tree ID to its root node; ``main_tree`` names the one to execute (YAML's
    ``root`` is the tree named ``main_tree``; the main tree comes first in ``trees``, the
    others follow in file order). ``includes`` holds the included files in the order read.

    ``node_models`` holds BT.CPP ``<TreeNodesModel>`` entries (YAML ``node_models:``): node
    ID -> ``{"category": "Action"|"Condition"|"Control"|"Decorator"|"SubTree",
    "ports": {port: {"direction": "input"|"output"|"inout", "type"?: str, "default"?: str,
    "description"?: str}}, "attributes"?: {name: str}}`` where ``attributes`` keeps other XML
    attributes of the model element (Groot2's ``editable``...). ``node_model_pos`` gives
    where each entry was declared.

    ``comments`` holds the comments of the top-level keys (``name``, ``brains``, ``root``,
    ...) by key, and those after the last key under ``END_COMMENTS``.
    """

    path: str
    pos: SourcePos
    version: int = FORMAT_VERSION
    name: str | None = None
    scenario: str | None = None
    main_tree: str = "main"
    brains: dict[str, BrainDoc] = field(default_factory=dict)
    trees: dict[str, NodeDoc] = field(default_factory=dict)
    node_models: dict[str, dict[str, Any]] = field(default_factory=dict)
    includes: list[str] = field(default_factory=list)
    node_model_pos: dict[str, SourcePos] = field(default_factory=dict)
    comments: dict[str, list[str]] = field(default_factory=dict)

    @property
    def root(self) -> NodeDoc:
        return self.trees[self.main_tree]

    def walk(self) -> Iterator[NodeDoc]:
        """Every node of every tree, in file order: the main tree first, then the others."""
        for root in self.trees.values():
            yield from root.walk()

    def walk_expanded(self, start: NodeDoc | None = None) -> Iterator[NodeDoc]:
        """The nodes that run under ``start`` (default: the main tree's root) in file order,
        each ``SubTree`` node followed by the nodes of the tree it names: each named tree
        once, and a name the file has no tree for adds nothing."""
        seen: set[str] = set()
        stack = [self.root if start is None else start]
        while stack:
            node = stack.pop()
            yield node
            if node.kind == "SubTree":
                tree_id = node.attr("ID") or ""
                included = self.trees.get(tree_id)
                if included is not None and tree_id not in seen:
                    seen.add(tree_id)
                    stack.append(included)
            stack.extend(reversed(node.children))


def node_identity(node: NodeDoc) -> tuple[Any, ...]:
    """Kind, attributes and number of children of every node below ``node``, in file order
    (which, with the numbers of children, fixes the shape)."""
    return tuple(
        (each.kind, tuple((k, a.value) for k, a in each.attrs.items()), len(each.children))
        for each in node.walk()
    )


def data_identity(value: Any) -> Any:
    """Plain data compared by type and value (``1``, ``1.0`` and ``True`` differ), with
    mappings compared regardless of key order."""
    if isinstance(value, dict):
        return ("map", tuple(sorted((str(k), data_identity(v)) for k, v in value.items())))
    if isinstance(value, list | tuple):
        return ("seq", tuple(data_identity(v) for v in value))
    return (type(value).__name__, repr(value))


def document_identity(doc: TreeDocument) -> tuple[Any, ...]:
    """Everything that makes a document what it is, without source positions or the files
    it was read from (a multi-file XML tree and its one-file YAML conversion are the same)."""
    return (
        doc.version,
        doc.name,
        doc.scenario,
        doc.main_tree,
        tuple((name, data_identity(b.settings)) for name, b in doc.brains.items()),
        tuple((tree_id, node_identity(root)) for tree_id, root in doc.trees.items()),
        data_identity(doc.node_models),
    )


def same_document(a: TreeDocument, b: TreeDocument) -> bool:
    return document_identity(a) == document_identity(b)
