"""Checks on how trees include each other: the main tree exists, every SubTree ID names a
tree of the file, and no tree includes itself (directly or through others)."""

from __future__ import annotations

from mdrlbt.compiler.context import CheckContext
from mdrlbt.dsl.model import NodeDoc
from mdrlbt.dsl.names import choices_hint


def subtree_references(root: NodeDoc) -> list[NodeDoc]:
    """The SubTree nodes of one tree, in file order (iterative walk)."""
    return [node for node in root.walk() if node.kind == "SubTree" and node.attr("ID") is not None]


def check_main_tree(ctx: CheckContext) -> None:
    doc = ctx.doc
    if doc.main_tree not in doc.trees:
        ctx.error(
            doc.pos,
            f"no tree named '{doc.main_tree}' to execute",
            choices_hint(doc.main_tree, list(doc.trees), "trees in this file", quoted=True),
            "tree.main_missing",
        )


def check_subtree_ids(ctx: CheckContext) -> None:
    for root in ctx.doc.trees.values():
        for node in subtree_references(root):
            tree_id = node.attr("ID") or ""
            if tree_id not in ctx.doc.trees:
                ctx.error(
                    node.attrs["ID"].pos,
                    f"SubTree: no tree with ID '{tree_id}'",
                    choices_hint(tree_id, list(ctx.doc.trees), "trees in this file", quoted=True),
                    "subtree.unknown",
                )


def check_subtree_recursion(ctx: CheckContext) -> None:
    """Depth-first search with an explicit stack; each cycle is reported once, at the
    SubTree node that closes it."""
    trees = ctx.doc.trees
    edges = {tree_id: subtree_references(root) for tree_id, root in trees.items()}
    done: set[str] = set()
    reported: set[frozenset[str]] = set()
    for start in trees:
        if start in done:
            continue
        path = [start]
        on_path = {start}
        stack = [iter(edges[start])]
        while stack:
            node = next(stack[-1], None)
            if node is None:
                stack.pop()
                finished = path.pop()
                done.add(finished)
                on_path.discard(finished)
                continue
            target = node.attr("ID") or ""
            if target not in trees or target in done:
                continue
            if target in on_path:
                cycle = path[path.index(target) :] + [target]
                key = frozenset(cycle)
                if key not in reported:
                    reported.add(key)
                    ctx.error(
                        node.pos,
                        f"SubTree '{target}' includes itself: {' -> '.join(cycle)}",
                        "a tree cannot contain itself; break the cycle",
                        "subtree.recursion",
                    )
                continue
            path.append(target)
            on_path.add(target)
            stack.append(iter(edges[target]))
