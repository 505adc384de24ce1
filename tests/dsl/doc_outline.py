"""A loaded tree as indented lines of kind and attributes, for asserting and printing."""

from __future__ import annotations

from mdrlbt.dsl.model import NodeDoc


def outline(node: NodeDoc, depth: int = 0) -> list[str]:
    attrs = " ".join(f"{k}={a.value}" for k, a in node.attrs.items())
    lines = [f"{'  ' * depth}{node.kind} {attrs}".rstrip()]
    for child in node.children:
        lines.extend(outline(child, depth + 1))
    return lines
