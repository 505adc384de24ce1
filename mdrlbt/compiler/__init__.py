"""Compiler: a :class:`TreeDocument` -> diagnostics (``check``) or an executable
:class:`Blueprint` (``compile_tree``)::

    from mdrlbt.compiler import check, compile_tree, Blueprint
    diags = check(doc)                       # every problem, at file:line:col, in file order
    blueprint = compile_tree(doc)            # raises DiagnosticError(diags) if check fails
    tree = blueprint.instantiate(blackboard=None, context=None, clock=None)
    status = tree.tick_once()

It owns every rule a tree file is checked against before anything runs, and the build:
the document checks, small functions of one idea each (``node_checks``, ``subtree_checks``,
``brain_checks``, ``drive_checks``, ``loop_checks``, ``memory_checks``); the checks against
the tree's scenario that need no MuJoCo (``scenario_checks``, ``scenario_needs``); the JSON
Schema of the YAML form (``schema``); and the Blueprint (``build``, ``blueprint``), whose
node plans keep where each node is written. Every walk is iterative, so a tree 10 000
levels deep checks and builds without RecursionError (ticking it raises Python's recursion
limit to fit, see :mod:`mdrlbt.bt.tree`).
"""

from __future__ import annotations

from mdrlbt.bt.registry import Registry
from mdrlbt.compiler.blueprint import Blueprint
from mdrlbt.compiler.brain_checks import check_brains, check_learning_constants
from mdrlbt.compiler.build import build_blueprint
from mdrlbt.compiler.context import CheckContext
from mdrlbt.compiler.drive_checks import check_concurrent_drivers
from mdrlbt.compiler.loop_checks import check_endless_loops
from mdrlbt.compiler.node_checks import check_nodes
from mdrlbt.compiler.subtree_checks import (
    check_main_tree,
    check_subtree_ids,
    check_subtree_recursion,
)
from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, Severity
from mdrlbt.dsl.model import TreeDocument
from mdrlbt.node_kinds import default_registry

__all__ = ["Blueprint", "check", "compile_tree"]

DOCUMENT_CHECKS = (
    check_main_tree,
    check_nodes,
    check_subtree_ids,
    check_subtree_recursion,
    check_brains,
    check_learning_constants,
    check_concurrent_drivers,
    check_endless_loops,
)


def _in_file_order(diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    return sorted(diagnostics, key=lambda d: (d.pos.file, d.pos.line, d.pos.column))


def _run_checks(doc: TreeDocument, registry: Registry | None) -> CheckContext:
    ctx = CheckContext(doc, registry if registry is not None else default_registry())
    for document_check in DOCUMENT_CHECKS:
        document_check(ctx)
    return ctx


def check(doc: TreeDocument, registry: Registry | None = None) -> list[Diagnostic]:
    """Every problem of ``doc``, in file order; empty when it compiles."""
    return _in_file_order(_run_checks(doc, registry).diagnostics)


def compile_tree(doc: TreeDocument, registry: Registry | None = None) -> Blueprint:
    """``doc`` compiled; raises :class:`DiagnosticError` carrying every problem found."""
    ctx = _run_checks(doc, registry)
    if any(d.severity is Severity.ERROR for d in ctx.diagnostics):
        raise DiagnosticError(_in_file_order(ctx.diagnostics))
    blueprint = build_blueprint(ctx)
    if any(d.severity is Severity.ERROR for d in ctx.diagnostics):
        raise DiagnosticError(_in_file_order(ctx.diagnostics))
    return blueprint
