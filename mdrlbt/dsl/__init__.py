"""Tree files: YAML and BehaviorTree.CPP v4 XML, read into one document model, written back."""

from mdrlbt.dsl.convert import FORMATS, write_document
from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, Severity, SourcePos
from mdrlbt.dsl.loader import has_errors, load_document, read_document, tree_format
from mdrlbt.dsl.model import TreeDocument, same_document

__all__ = [
    "FORMATS",
    "Diagnostic",
    "DiagnosticError",
    "Severity",
    "SourcePos",
    "TreeDocument",
    "has_errors",
    "load_document",
    "read_document",
    "same_document",
    "tree_format",
    "write_document",
]
