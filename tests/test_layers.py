"""The project's layers, checked from its source with ``ast``: every module imports only its
own package and the packages of lower layers, and neither packages nor modules import each
other in a cycle (imports under ``if TYPE_CHECKING:`` are left out of the cycle checks only;
imports inside functions count).

An import is an ``import``/``from`` statement anywhere in a module (inside functions too) or
a string naming a module of a package (``importlib.import_module("mdrlbt.cli")``, a lazy
factory's module path); docstrings are prose and not read.
"""

from __future__ import annotations

import ast
import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "mdrlbt"

LAYERS: tuple[tuple[str, ...], ...] = (
    ("exit_codes", "intervals", "output_paths", "package_data"),  # the standard library only
    ("bt", "dsl", "rl"),  # the ground floor: the tick runtime, tree files as text, PPO/SAC
    ("learning", "sim"),  # learning nodes and brains; MuJoCo scenes and task rules
    ("node_kinds",),  # every node kind a tree may name, gathered from the layers below
    ("compiler",),  # document -> checks (scenario checks too) -> blueprint
    ("testing", "recording"),  # trees built in code; recorded episodes, traces, the viewer
    ("run",),  # the run path: prepare a tree, world and brains; the one episode loop
    ("training",),  # training runs
    ("evaluation",),  # a tree or a trained run measured; its reports and GIFs
    ("experiment",),  # results tables: train and evaluate every row
    ("export",),  # trained runs as ONNX brains, BehaviorTree.CPP XML and a manifest
    ("cluster",),  # experiments and evaluations on a Ray cluster (the optional ray extra)
    ("cli",),  # the commands
)
"""Bottom first. A module may import its own package and those of lower layers; packages of
one layer are independent of each other."""

KNOWN_UPWARD: frozenset[tuple[str, str]] = frozenset()
"""Upward imports that remain, each as (importing module, imported module)."""

LAYER_OF = {package: level for level, packages in enumerate(LAYERS) for package in packages}
MODULE_PATH = re.compile(r"mdrlbt(\.[A-Za-z_][A-Za-z0-9_]*)+")


@dataclass(frozen=True)
class Import:
    importer: str
    imported: str
    line: int
    type_checking: bool

    @property
    def importer_package(self) -> str:
        return package_of(self.importer)

    @property
    def imported_package(self) -> str:
        return package_of(self.imported)


def package_of(module: str) -> str:
    """``mdrlbt.dsl.model`` -> ``dsl``; ``mdrlbt.intervals`` -> ``intervals``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _docstrings(tree: ast.Module) -> set[int]:
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                found.add(id(body[0].value))
    return found


def _type_checking_nodes(tree: ast.Module) -> set[int]:
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            for inner in node.body:
                found.update(id(each) for each in ast.walk(inner))
    return found


def _imported_names(node: ast.AST, module: str, is_package: bool) -> list[str]:
    if isinstance(node, ast.Import):
        return [alias.name for alias in node.names]
    if isinstance(node, ast.ImportFrom):
        base = node.module or ""
        if node.level:
            anchor = module.split(".")[: len(module.split(".")) - node.level + is_package]
            base = ".".join([*anchor, base] if base else anchor)
        # each name as base.name: a module (from mdrlbt.bt import node) or a name in one
        return [f"{base}.{alias.name}" for alias in node.names if alias.name != "*"] or [base]
    is_text = isinstance(node, ast.Constant) and isinstance(node.value, str)
    if is_text and MODULE_PATH.fullmatch(node.value) and package_of(node.value) in LAYER_OF:
        return [node.value]
    return []


def imports_in(source: str, module: str, is_package: bool = False) -> list[Import]:
    """The imports of mdrlbt modules in the source of ``module``, by line."""
    tree = ast.parse(source)
    docstrings, type_checking = _docstrings(tree), _type_checking_nodes(tree)
    found = []
    for node in ast.walk(tree):
        if id(node) in docstrings:
            continue
        for name in _imported_names(node, module, is_package):
            if name.startswith("mdrlbt."):
                line = getattr(node, "lineno", 0)
                found.append(Import(module, name, line, id(node) in type_checking))
    return sorted(found, key=lambda each: each.line)


def all_imports() -> list[Import]:
    return [
        found
        for path in sorted(PACKAGE.rglob("*.py"))
        for found in imports_in(
            path.read_text(encoding="utf-8"), module_name(path), path.name == "__init__.py"
        )
    ]


def test_every_package_has_a_layer() -> None:
    packages = {package_of(module_name(path)) for path in PACKAGE.rglob("*.py")} - {""}
    assert sorted(packages - set(LAYER_OF)) == []


def test_every_import_points_down_the_layers() -> None:
    upward = []
    for found in all_imports():
        source, target = found.importer_package, found.imported_package
        if source == target or not source or LAYER_OF[target] < LAYER_OF[source]:
            continue
        if (found.importer, found.imported) not in KNOWN_UPWARD:
            upward.append(f"{found.importer}:{found.line} imports {found.imported}")
    assert upward == []


def test_the_known_upward_imports_are_still_there() -> None:
    """An entry whose import is gone is taken out of ``KNOWN_UPWARD``, so the list shows
    exactly what remains."""
    present = {(found.importer, found.imported) for found in all_imports()}
    assert sorted(KNOWN_UPWARD - present) == []


def _cycle(graph: dict[str, set[str]]) -> list[str]:
    """One cycle of ``graph`` as a path that returns to its start, or an empty list."""
    done: set[str] = set()
    for start in sorted(graph):
        path: list[str] = []
        on_path: set[str] = set()
        stack: list[tuple[str, Iterator[str]]] = [(start, iter(sorted(graph[start])))]
        if start in done:
            continue
        path.append(start)
        on_path.add(start)
        while stack:
            node, targets = stack[-1]
            target = next(targets, None)
            if target is None:
                stack.pop()
                on_path.discard(path.pop())
                done.add(node)
            elif target in on_path:
                return [*path[path.index(target) :], target]
            elif target not in done:
                stack.append((target, iter(sorted(graph.get(target, ())))))
                path.append(target)
                on_path.add(target)
    return []


def module_imported(name: str, modules: set[str]) -> str | None:
    """The module an imported name lives in: ``mdrlbt.bt.node.TreeNode`` -> ``mdrlbt.bt.node``."""
    while name and name not in modules:
        name = name.rpartition(".")[0]
    return name or None


def test_modules_import_each_other_in_no_cycle() -> None:
    """A cycle of modules works only while each import in it happens late enough; an import
    inside a function is part of the cycle too (it runs on the first call)."""
    modules = {module_name(path) for path in PACKAGE.rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for found in all_imports():
        target = module_imported(found.imported, modules)
        if target and target != found.importer and not found.type_checking:
            graph.setdefault(found.importer, set()).add(target)
    assert _cycle(graph) == []


def test_packages_import_each_other_in_no_cycle() -> None:
    graph: dict[str, set[str]] = {}
    for found in all_imports():
        source, target = found.importer_package, found.imported_package
        known = (found.importer, found.imported) in KNOWN_UPWARD
        if source and source != target and not found.type_checking and not known:
            graph.setdefault(source, set()).add(target)
    assert _cycle(graph) == []


@pytest.mark.parametrize(
    ("graph", "cycle"),
    [
        ({"a": {"b"}, "b": {"c"}, "c": set()}, []),
        ({"a": {"b"}, "b": {"c"}, "c": {"a"}}, ["a", "b", "c", "a"]),
        ({"a": {"b", "c"}, "b": set(), "c": {"c2"}, "c2": {"c"}}, ["c", "c2", "c"]),
    ],
)
def test_the_cycle_search_finds_cycles(graph: dict[str, set[str]], cycle: list[str]) -> None:
    assert _cycle(graph) == cycle


def test_an_import_is_seen_in_code_and_in_strings_but_not_in_docstrings() -> None:
    source = (
        '"""mdrlbt.compiler in a docstring is prose."""\n'
        "from typing import TYPE_CHECKING\n"
        "import mdrlbt.dsl.model\n"
        "if TYPE_CHECKING:\n"
        "    from mdrlbt.compiler import Blueprint\n"
        "def load():\n"
        "    import importlib\n"
        '    return importlib.import_module("mdrlbt.learning.node_types")\n'
        "from mdrlbt import cli\n"
    )
    found = [(each.imported, each.type_checking) for each in imports_in(source, "mdrlbt.bt.x")]
    assert found == [
        ("mdrlbt.dsl.model", False),
        ("mdrlbt.compiler.Blueprint", True),
        ("mdrlbt.learning.node_types", False),
        ("mdrlbt.cli", False),
    ]
    modules = {"mdrlbt", "mdrlbt.compiler", "mdrlbt.compiler.blueprint"}
    assert module_imported("mdrlbt.compiler.Blueprint", modules) == "mdrlbt.compiler"
    assert module_imported("mdrlbt.compiler.blueprint.Blueprint", modules) == (
        "mdrlbt.compiler.blueprint"
    )
