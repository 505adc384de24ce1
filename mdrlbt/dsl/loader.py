"""Loading a tree file of either format, by its suffix, with every diagnostic collected."""

from __future__ import annotations

import os

from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, Severity, SourcePos
from mdrlbt.dsl.model import TreeDocument
from mdrlbt.dsl.source import read_source
from mdrlbt.dsl.xml_loader import load_xml
from mdrlbt.dsl.yaml_loader import load_yaml

YAML_SUFFIXES = (".yaml", ".yml")
XML_SUFFIXES = (".xml",)


def tree_format(path: str) -> str | None:
    """``"yaml"`` or ``"xml"`` by the file's suffix, ``None`` for any other."""
    suffix = os.path.splitext(path)[1].lower()
    if suffix in YAML_SUFFIXES:
        return "yaml"
    if suffix in XML_SUFFIXES:
        return "xml"
    return None


def read_document(
    path: str, include_root: str | None = None
) -> tuple[TreeDocument | None, list[Diagnostic]]:
    """The document and every diagnostic (warnings too); never raises for bad input.

    The document is ``None`` when the file cannot be read at all; it may be partial when
    there are errors, so use it only when none of the diagnostics is an error.
    """
    kind = tree_format(path)
    if kind is None and os.path.exists(path):  # a missing file is reported as missing
        suffix = os.path.splitext(path)[1] or "no suffix"
        return None, [
            Diagnostic(
                SourcePos(path, 1, 1),
                f"unknown tree file type ({suffix})",
                "tree files end in .yaml, .yml or .xml",
                "source.suffix",
            )
        ]
    try:
        source = read_source(path)
    except DiagnosticError as error:
        return None, error.diagnostics
    if kind == "xml":
        return load_xml(source, include_root)
    return load_yaml(source)


def has_errors(diagnostics: list[Diagnostic]) -> bool:
    return any(d.severity == Severity.ERROR for d in diagnostics)


def load_document(path: str, include_root: str | None = None) -> TreeDocument:
    """The document at ``path``; ``DiagnosticError`` with every error if it is not valid."""
    doc, diagnostics = read_document(path, include_root)
    if doc is None or has_errors(diagnostics):
        raise DiagnosticError([d for d in diagnostics if d.severity == Severity.ERROR])
    return doc
