"""Reading BT.CPP's ``<TreeNodesModel>``: declared node IDs and their ports (see
``mdrlbt.dsl.node_models`` for the stored shape)."""

from __future__ import annotations

from mdrlbt.dsl.diagnostics import Diagnostic, Severity, SourcePos
from mdrlbt.dsl.model import TreeDocument
from mdrlbt.dsl.names import choices_hint
from mdrlbt.dsl.node_models import CATEGORIES, PORT_ATTRIBUTES, PORT_ELEMENTS
from mdrlbt.dsl.xml_reader import XElement


class _Reporter:
    def __init__(self, diagnostics: list[Diagnostic]) -> None:
        self.diagnostics = diagnostics

    def error(self, pos: SourcePos, message: str, hint: str, code: str) -> None:
        self.diagnostics.append(Diagnostic(pos, message, hint, code))

    def warn(self, pos: SourcePos, message: str, hint: str, code: str) -> None:
        self.diagnostics.append(Diagnostic(pos, message, hint, code, Severity.WARNING))


def read_node_models(element: XElement, doc: TreeDocument, diagnostics: list[Diagnostic]) -> None:
    """Add the entries of a ``<TreeNodesModel>`` to ``doc.node_models``."""
    report = _Reporter(diagnostics)
    for model in element.children:
        if model.tag not in CATEGORIES:
            report.error(
                model.pos,
                f"unknown node model <{model.tag}>",
                choices_hint(model.tag, CATEGORIES),
                "xml.model",
            )
            continue
        id_attr = model.attrs.get("ID")
        if id_attr is None:
            report.error(
                model.pos,
                f"<{model.tag}> needs ID=",
                f'e.g. <{model.tag} ID="MoveTo">',
                "xml.model_id",
            )
            continue
        if id_attr.value in doc.node_models:
            report.error(
                id_attr.pos,
                f"node model '{id_attr.value}' is declared twice",
                f"the first is at {doc.node_model_pos[id_attr.value]}",
                "xml.model_twice",
            )
            continue
        entry: dict[str, object] = {"category": model.tag}
        extra = {k: a.value for k, a in model.attrs.items() if k != "ID"}
        ports = _ports(model, report)
        if ports:
            entry["ports"] = ports
        if extra:
            entry["attributes"] = extra
        doc.node_models[id_attr.value] = entry
        doc.node_model_pos[id_attr.value] = id_attr.pos


def _ports(model: XElement, report: _Reporter) -> dict[str, dict[str, str]]:
    ports: dict[str, dict[str, str]] = {}
    for port in model.children:
        direction = PORT_ELEMENTS.get(port.tag)
        if direction is None:
            report.warn(
                port.pos,
                f"<{port.tag}> in a node model is ignored",
                "ports are " + ", ".join(f"<{p}>" for p in PORT_ELEMENTS),
                "xml.model_child",
            )
            continue
        name = port.attrs.get("name")
        if name is None:
            report.error(
                port.pos,
                f"<{port.tag}> needs name=",
                f'e.g. <{port.tag} name="goal"/>',
                "xml.port_name",
            )
            continue
        spec = {"direction": direction}
        for key, attr in port.attrs.items():
            if key not in PORT_ATTRIBUTES:
                report.error(
                    attr.pos,
                    f"unknown attribute '{key}' on <{port.tag}>",
                    choices_hint(key, PORT_ATTRIBUTES),
                    "xml.port_attribute",
                )
            elif key != "name":
                spec[key] = attr.value
        description = port.text.strip()
        if description:
            spec["description"] = description
        ports[name.value] = spec
    return ports
