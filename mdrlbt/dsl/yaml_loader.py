"""The YAML tree format (the designers' format) read into a ``TreeDocument``.

::

    mdrlbt: 1                     # format version (optional; 1 is the only one)
    name: exp1-option-sac
    scenario: fire_rescue_1
    main_tree: main               # optional: the ID of ``root`` (BT.CPP main_tree_to_execute)
    brains:
      navigator: {algorithm: ppo, observations: [rays, target, self], actions: move4}
    node_models:                  # optional: BT.CPP <TreeNodesModel> entries
      MoveTo: {category: Action, ports: {goal: {direction: input, type: str}}}
    root:                         # the main tree
      LearningSequence:
        brain: planner
        children:
          - Learn: {name: save_victim, brain: navigator, goal: reach, target: victim}
          - SubTree: {ID: Rescue}
          - AlwaysSuccess         # a bare name is a node without attributes
    subtrees:                     # optional: more trees by ID (BT.CPP <BehaviorTree ID=...>)
      Rescue:
        Inverter:
          child: AlwaysFailure    # ``child:`` for one child, ``children:`` for a list

Comments stay with what they describe (:mod:`mdrlbt.dsl.yaml_comments`): a node's comments
are those on the lines before it and at the end of its own and its attributes' lines; a
brain keeps the comments of its settings; a top-level key keeps its own.

A node is ``Kind: body`` (a one-key mapping) or a bare ``Kind``. The body maps attribute
names to scalars; attribute values are kept as their source text, as BehaviorTree.CPP would
see them in XML (``3`` -> ``"3"``, ``true`` -> ``"true"``, ``0.5`` -> ``"0.5"``).
``Kind: [A, B]`` is read as ``Kind: {children: [A, B]}``.
"""

from __future__ import annotations

from typing import Any

from mdrlbt.dsl.diagnostics import Diagnostic, SourcePos
from mdrlbt.dsl.model import (
    END_COMMENTS,
    FORMAT_VERSION,
    Attribute,
    BrainDoc,
    NodeDoc,
    TreeDocument,
)
from mdrlbt.dsl.names import choices_hint, name_problem, unwritable_character
from mdrlbt.dsl.node_models import CATEGORIES, DIRECTIONS, MODEL_KEYS, PORT_KEYS
from mdrlbt.dsl.scalars import NULL
from mdrlbt.dsl.source import SourceText
from mdrlbt.dsl.yaml_comments import attach_comments
from mdrlbt.dsl.yaml_events import YMap, YNode, YScalar, YSeq, plain_value, read_yaml_tree

TOP_LEVEL_KEYS = (
    "mdrlbt",
    "name",
    "scenario",
    "main_tree",
    "brains",
    "node_models",
    "root",
    "subtrees",
)
CHILD_KEYS = ("children", "child")
WRAPPER_ELEMENTS = ("Action", "Condition", "Control", "Decorator")
"""BT.CPP's ``<Action ID="X">`` wrappers: in YAML the kind is ``X`` itself."""


def _describe(node: YNode) -> str:
    if isinstance(node, YMap):
        return "a mapping"
    if isinstance(node, YSeq):
        return "a list"
    return "nothing" if node.tag == NULL else f"'{node.text}'"


class _YamlReader:
    def __init__(self, path: str) -> None:
        self.path = path
        self.diagnostics: list[Diagnostic] = []
        self.places: list[tuple[SourcePos, list[str]]] = []
        """Where comments can belong: a position and the comment list of what is there."""

    def error(self, pos: SourcePos, message: str, hint: str, code: str) -> None:
        self.diagnostics.append(Diagnostic(pos, message, hint, code))

    # -- scalars and names ---------------------------------------------------------------

    def text(self, node: YNode, what: str) -> str | None:
        """A scalar's source text, or ``None`` (reported) if ``node`` is not a value."""
        if not isinstance(node, YScalar) or node.tag == NULL:
            self.error(
                node.pos,
                f"{what} must be a single value, not {_describe(node)}",
                "write it as text, e.g. name: value",
                "yaml.not_scalar",
            )
            return None
        bad = unwritable_character(node.text)
        if bad is not None:
            self.error(
                node.pos,
                f"{what} holds the control character {bad}",
                "remove it: tree values must be XML-safe text",
                "yaml.control_char",
            )
            return None
        return node.text

    def name(self, node: YScalar, what: str) -> str | None:
        problem = name_problem(node.text)
        if problem is not None:
            self.error(node.pos, f"{what} '{node.text}' {problem}", "e.g. MoveTo", "yaml.name")
            return None
        return node.text

    def mapping(self, node: YNode, what: str, hint: str) -> YMap | None:
        if isinstance(node, YMap):
            return node
        if isinstance(node, YScalar) and node.tag == NULL:
            return YMap(node.pos)
        self.error(node.pos, f"{what} must be a mapping, not {_describe(node)}", hint, "yaml.shape")
        return None

    # -- the document ------------------------------------------------------------------------

    def document(self, top: YNode | None) -> TreeDocument | None:
        start = SourcePos(self.path, 1, 1)
        if top is None:
            self.error(
                start,
                "empty file",
                "a tree file is a mapping with at least 'root:' (the main tree)",
                "yaml.empty",
            )
            return None
        top_map = self.mapping(top, "a tree file", "start with 'mdrlbt: 1' and 'root:'")
        if top_map is None:
            return None
        doc = TreeDocument(path=self.path, pos=top_map.pos)
        root: tuple[YScalar, NodeDoc | None] | None = None
        subtrees: list[tuple[YScalar, NodeDoc | None]] = []
        for key, value in top_map.entries:
            self.places.append((key.pos, doc.comments.setdefault(key.text, [])))
            if key.text == "mdrlbt":
                self.version(value, doc)
            elif key.text in ("name", "scenario"):
                setattr(doc, key.text, self.text(value, f"'{key.text}'"))
            elif key.text == "main_tree":
                if self.text(value, "'main_tree'") is not None and isinstance(value, YScalar):
                    doc.main_tree = self.name(value, "tree ID") or doc.main_tree
            elif key.text == "brains":
                self.brains(value, doc)
            elif key.text == "node_models":
                self.node_models(value, doc)
            elif key.text == "root":
                root = (key, self.node(value, 0))
            elif key.text == "subtrees":
                subtrees = self.subtrees(value)
            else:
                self.error(
                    key.pos,
                    f"unknown key '{key.text}'",
                    choices_hint(key.text, TOP_LEVEL_KEYS),
                    "yaml.unknown_key",
                )
        if root is None:
            self.error(
                top_map.pos, "missing key 'root'", "add 'root:' with the main tree", "yaml.root"
            )
        elif root[1] is not None:
            doc.trees[doc.main_tree] = root[1]
        for key, tree in subtrees:
            if key.text == doc.main_tree:
                self.error(
                    key.pos,
                    f"subtree '{key.text}' has the ID of the main tree",
                    f"rename it, or set main_tree: to another ID than '{doc.main_tree}'",
                    "yaml.subtree_id",
                )
            elif tree is not None:
                doc.trees[key.text] = tree
        return doc

    def version(self, value: YNode, doc: TreeDocument) -> None:
        text = self.text(value, "'mdrlbt'")
        if text is None:
            return
        if text != str(FORMAT_VERSION):
            self.error(
                value.pos,
                f"unsupported format version '{text}'",
                f"this mdrlbt reads version {FORMAT_VERSION}: write 'mdrlbt: {FORMAT_VERSION}'",
                "yaml.version",
            )

    def subtrees(self, value: YNode) -> list[tuple[YScalar, NodeDoc | None]]:
        found = self.mapping(value, "'subtrees'", "map tree IDs to trees: subtrees: {ID: node}")
        if found is None:
            return []
        trees = []
        for key, body in found.entries:
            if self.name(key, "tree ID") is not None:
                tree = self.node(body, 0)
                if tree is not None:
                    self.places.append((key.pos, tree.comments))
                trees.append((key, tree))
        return trees

    # -- nodes -----------------------------------------------------------------------------

    def node(self, value: YNode, depth: int) -> NodeDoc | None:
        if isinstance(value, YScalar):
            text = self.text(value, "a node")
            if text is None or self.kind(value) is None:
                return None
            bare = NodeDoc(kind=text, pos=value.pos)
            self.places.append((value.pos, bare.comments))
            return bare
        if isinstance(value, YSeq) or len(value.entries) != 1:
            keys = ", ".join(k.text for k, _ in value.entries) if isinstance(value, YMap) else ""
            found = f"a mapping with keys {keys}" if keys else _describe(value)
            self.error(
                value.pos,
                f"a node is a kind or a one-key mapping 'Kind: {{attributes}}', not {found}",
                "indent the attributes under the kind, e.g. - Learn: {brain: navigator}",
                "yaml.node_shape",
            )
            return None
        key, body = value.entries[0]
        if self.kind(key) is None:
            return None
        node = NodeDoc(kind=key.text, pos=key.pos)
        self.places.append((key.pos, node.comments))
        if isinstance(body, YSeq):
            node.children = self.children(body, depth)
            return node
        found = self.mapping(body, f"the body of '{key.text}'", "write Kind: {attribute: value}")
        if found is None:
            return node
        child_key: YScalar | None = None
        for name_node, item in found.entries:
            self.places.append((name_node.pos, node.comments))
            if name_node.text in CHILD_KEYS:
                if child_key is not None:
                    self.error(
                        name_node.pos,
                        f"'{name_node.text}' given after '{child_key.text}'",
                        "give 'children:' (a list) or 'child:' (one node), not both",
                        "yaml.children_twice",
                    )
                    continue
                child_key = name_node
                if name_node.text == "children":
                    node.children = self.children(item, depth)
                else:
                    child = self.node(item, depth + 1)
                    node.children = [child] if child is not None else []
                continue
            attr_name = self.name(name_node, "attribute")
            text = self.text(item, f"attribute '{name_node.text}'")
            if attr_name is not None and text is not None and isinstance(item, YScalar):
                node.attrs[attr_name] = Attribute(text, name_node.pos, item.value_pos, item.anchors)
        return node

    def kind(self, key: YScalar) -> str | None:
        if key.text in WRAPPER_ELEMENTS:
            self.error(
                key.pos,
                f"'{key.text}' is a BT.CPP XML wrapper, not a node kind",
                f'write the node\'s ID as the kind: <{key.text} ID="MoveTo"/> is MoveTo: {{}}',
                "yaml.wrapper",
            )
            return None
        return self.name(key, "node kind")

    def children(self, value: YNode, depth: int) -> list[NodeDoc]:
        if isinstance(value, YScalar) and value.tag == NULL:
            return []
        if not isinstance(value, YSeq):
            self.error(
                value.pos,
                f"'children' must be a list of nodes, not {_describe(value)}",
                "write children: [A, B] or one '- Node' per line",
                "yaml.children",
            )
            return []
        nodes = (self.node(item, depth + 1) for item in value.items)
        return [n for n in nodes if n is not None]

    # -- brains and node models ------------------------------------------------------------

    def brains(self, value: YNode, doc: TreeDocument) -> None:
        found = self.mapping(value, "'brains'", "map brain names to settings: brains: {NAME: ...}")
        if found is None:
            return
        for key, body in found.entries:
            if self.name(key, "brain name") is None:
                continue
            settings = self.mapping(body, f"brain '{key.text}'", "e.g. {algorithm: ppo}")
            if settings is None:
                continue
            brain = BrainDoc(name=key.text, pos=key.pos)
            brain.settings = self.plain(settings, "", brain.key_pos)
            self.places.append((key.pos, brain.comments))
            self.places.extend((pos, brain.comments) for pos in brain.key_pos.values())
            doc.brains[key.text] = brain

    def plain(self, node: YNode, prefix: str, key_pos: dict[str, SourcePos]) -> Any:
        try:
            return plain_value(node, prefix, key_pos)
        except ValueError:
            self.error(node.pos, "cannot read a number here", "check the digits", "yaml.scalar")
            return None

    def node_models(self, value: YNode, doc: TreeDocument) -> None:
        found = self.mapping(value, "'node_models'", "map node IDs to {category:, ports:}")
        if found is None:
            return
        for key, body in found.entries:
            model = self.mapping(body, f"node model '{key.text}'", "e.g. {category: Action}")
            if self.name(key, "node ID") is None or model is None:
                continue
            entry = self.node_model(key.text, model)
            self.places.append((key.pos, doc.comments.setdefault("node_models", [])))
            if entry is not None:
                doc.node_models[key.text] = entry
                doc.node_model_pos[key.text] = key.pos

    def node_model(self, node_id: str, model: YMap) -> dict[str, Any] | None:
        entry: dict[str, Any] = {}
        for key, value in model.entries:
            if key.text not in MODEL_KEYS:
                self.error(
                    key.pos,
                    f"unknown key '{key.text}' in node model '{node_id}'",
                    choices_hint(key.text, MODEL_KEYS),
                    "yaml.model_key",
                )
            elif key.text == "category":
                category = self.text(value, "'category'")
                if category is not None and category not in CATEGORIES:
                    self.error(
                        value.pos,
                        f"unknown category '{category}'",
                        choices_hint(category, CATEGORIES),
                        "yaml.category",
                    )
                entry["category"] = category
            elif key.text == "ports":
                entry["ports"] = self.ports(value)
            else:
                entry["attributes"] = self.string_map(value, "'attributes'")
        if "category" not in entry:
            self.error(
                model.pos,
                f"node model '{node_id}' has no 'category'",
                "valid: " + ", ".join(CATEGORIES),
                "yaml.category",
            )
            return None
        return entry

    def ports(self, value: YNode) -> dict[str, dict[str, str]]:
        found = self.mapping(value, "'ports'", "map port names to {direction: input, type: str}")
        ports: dict[str, dict[str, str]] = {}
        for key, body in found.entries if found is not None else ():
            if self.name(key, "port") is None:
                continue
            spec = self.string_map(body, f"port '{key.text}'")
            for field in spec:
                if field not in PORT_KEYS:
                    self.error(
                        key.pos,
                        f"unknown key '{field}' in port '{key.text}'",
                        choices_hint(field, PORT_KEYS),
                        "yaml.port_key",
                    )
            direction = spec.get("direction")
            if direction not in DIRECTIONS:
                self.error(
                    key.pos,
                    f"port '{key.text}' needs a direction",
                    "direction: " + " | ".join(DIRECTIONS),
                    "yaml.direction",
                )
            ports[key.text] = spec
        return ports

    def string_map(self, value: YNode, what: str) -> dict[str, str]:
        found = self.mapping(value, what, "map names to text values")
        result: dict[str, str] = {}
        for key, item in found.entries if found is not None else ():
            text = self.text(item, f"'{key.text}'")
            if text is not None and self.name(key, "key") is not None:
                result[key.text] = text
        return result


def load_yaml(source: SourceText) -> tuple[TreeDocument | None, list[Diagnostic]]:
    """Read a YAML tree file; the document is ``None`` when it cannot be used at all."""
    tree = read_yaml_tree(source)
    if tree.root is None and tree.diagnostics:
        return None, tree.diagnostics
    reader = _YamlReader(source.path)
    doc = reader.document(tree.root)
    if doc is not None:
        rest: list[str] = []
        attach_comments(tree.comments, reader.places, rest)
        if rest:
            doc.comments[END_COMMENTS] = rest
        doc.comments = {key: texts for key, texts in doc.comments.items() if texts}
    return doc, tree.diagnostics + reader.diagnostics
