"""ASCII drawing of a tree instance, in the spirit of ``py_trees.display.ascii_tree``;
tests print it before asserting so a failure shows the structure and every status."""

from __future__ import annotations

from typing import TYPE_CHECKING

from mdrlbt.bt.status import IDLE

if TYPE_CHECKING:
    from mdrlbt.bt.node import TreeNode

_INDENT = "    "


def ascii_tree(root: TreeNode, statuses: bool = True) -> str:
    """One line per node: ``[-]`` for nodes with children, ``-->`` for leaves, indented by
    depth, with the status unless ``statuses`` is False or the node is IDLE. Iterative, so
    any depth renders."""
    lines: list[str] = []
    stack: list[tuple[TreeNode, int]] = [(root, 0)]
    while stack:
        node, depth = stack.pop()
        marker = "[-]" if node.children else "-->"
        line = f"{_INDENT * depth}{marker} {node.label}"
        if statuses and node.status is not IDLE:
            line += f" [{node.status.name}]"
        lines.append(line)
        stack.extend((child, depth + 1) for child in reversed(node.children))
    return "\n".join(lines)
