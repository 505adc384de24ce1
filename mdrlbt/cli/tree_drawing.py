"""Drawing a tree document: a rich tree for the terminal and Graphviz DOT (``mdrlbt show``).

In the spirit of ``py_trees.display``: one line per node with its kind, its ``name`` and its
other attributes; learning nodes (the MDRL-BT options) stand out with their brain.
"""

from __future__ import annotations

from collections.abc import Collection

from rich.text import Text
from rich.tree import Tree as RichTree

from mdrlbt.dsl.model import NodeDoc, TreeDocument

LEARNING_STYLE = "bold magenta"
KIND_STYLE = "bold cyan"
MAX_ATTRIBUTE_TEXT = 40


def _short(value: str) -> str:
    return value if len(value) <= MAX_ATTRIBUTE_TEXT else value[: MAX_ATTRIBUTE_TEXT - 1] + "…"


def node_label(node: NodeDoc, learning: Collection[str]) -> Text:
    """``Kind "name" key=value ...``, with learning nodes and their brain highlighted."""
    is_learning = node.kind in learning
    label = Text(node.kind, style=LEARNING_STYLE if is_learning else KIND_STYLE)
    name = node.attr("name")
    if name:
        label.append(f' "{_short(name)}"', style="green")
    for key, attr in node.attrs.items():
        if key == "name":
            continue
        style = LEARNING_STYLE if is_learning and key == "brain" else "dim"
        label.append(f" {key}=", style="dim")
        label.append(_short(attr.value), style=style)
    if is_learning:
        label.append("  [learning]", style=LEARNING_STYLE)
    return label


def _add_nodes(branch: RichTree, root: NodeDoc, learning: Collection[str]) -> None:
    stack: list[tuple[RichTree, NodeDoc]] = [(branch, root)]
    while stack:
        parent, node = stack.pop()
        child_branch = parent.add(node_label(node, learning))
        stack.extend((child_branch, child) for child in reversed(node.children))


def rich_tree(doc: TreeDocument, learning: Collection[str]) -> RichTree:
    """The whole document: its brains, then each tree (the main one first); ``learning``
    names the learning kinds, which stand out."""
    title = Text(doc.name or doc.path, style="bold")
    if doc.scenario:
        title.append(f"  scenario={doc.scenario}", style="dim")
    top = RichTree(title)
    if doc.brains:
        brains = top.add(Text("brains", style="bold"))
        for name, brain in doc.brains.items():
            line = Text(name, style=LEARNING_STYLE)
            for key in ("algorithm", "observations", "actions"):
                value = brain.settings.get(key)
                if value is not None:
                    shown = ", ".join(map(str, value)) if isinstance(value, list) else str(value)
                    line.append(f" {key}={shown}", style="dim")
            brains.add(line)
    for tree_id, root in doc.trees.items():
        label = Text(f"BehaviorTree {tree_id}", style="bold")
        if tree_id == doc.main_tree:
            label.append("  (main)", style="dim")
        _add_nodes(top.add(label), root, learning)
    return top


def _dot_quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def dot_graph(doc: TreeDocument, learning: Collection[str]) -> str:
    """Graphviz DOT: one cluster per tree, the nodes of the ``learning`` kinds filled."""
    lines = ["digraph tree {", "  node [shape=box, fontname=Helvetica];"]
    counter = 0
    for index, (tree_id, root) in enumerate(doc.trees.items()):
        lines.append(f"  subgraph cluster_{index} {{")
        lines.append(f"    label={_dot_quote(tree_id)};")
        stack: list[tuple[NodeDoc, int | None]] = [(root, None)]
        while stack:
            node, parent = stack.pop()
            node_id = counter
            counter += 1
            text = node.kind
            name = node.attr("name")
            if name:
                text += f"\n{name}"
            if node.kind in learning and node.attr("brain"):
                text += f"\nbrain={node.attr('brain')}"
            style = ", style=filled, fillcolor=plum" if node.kind in learning else ""
            lines.append(f"    n{node_id} [label={_dot_quote(text)}{style}];")
            if parent is not None:
                lines.append(f"    n{parent} -> n{node_id};")
            stack.extend((child, node_id) for child in reversed(node.children))
        lines.append("  }")
    lines.append("}")
    return "\n".join(lines) + "\n"
