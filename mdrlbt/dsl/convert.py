"""Writing a document in either format (``mdrlbt convert``)."""

from __future__ import annotations

from collections.abc import Collection
from typing import Any

from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError
from mdrlbt.dsl.model import TreeDocument
from mdrlbt.dsl.xml_brains import BrainWriteError
from mdrlbt.dsl.xml_writer import write_xml
from mdrlbt.dsl.yaml_writer import write_yaml

FORMATS = ("yaml", "xml")


def write_document(
    doc: TreeDocument,
    fmt: str,
    decorators: Collection[str] = (),
    models: dict[str, dict[str, Any]] | None = None,
) -> str:
    """``doc`` as ``"yaml"`` or ``"xml"`` text; ``DiagnosticError`` if it cannot be written.
    ``decorators``: kinds beyond BT.CPP's that YAML writes with ``child:``; ``models``: the
    node models XML declares beyond the file's own."""
    if fmt == "yaml":
        return write_yaml(doc, decorators)
    if fmt != "xml":
        raise ValueError(f"unknown format {fmt!r}; valid: {', '.join(FORMATS)}")
    try:
        return write_xml(doc, models)
    except BrainWriteError as error:
        raise DiagnosticError(
            [Diagnostic(doc.pos, f"cannot write XML: {error}", "rename the key", "convert.xml")]
        ) from None
