"""Tree files as text, the ground floor beside the runtime: it owns reading YAML and
BehaviorTree.CPP v4 XML (with a source position for every node, attribute and key) into one
document model (``TreeDocument``, walked by ``TreeDocument.walk()``), writing it back in
either format, the diagnostics every layer reports, the one "did you mean" hint
(``names``), and the safe loader of settings files (``settings_loader``: a scenario's
task.yaml, an experiment table). It imports nothing else of mdrlbt: what a writer needs
to know of node kinds, it is given."""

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
