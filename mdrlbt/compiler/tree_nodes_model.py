"""The ``<TreeNodesModel>`` an XML file of this tool carries: every node kind the file uses
that BehaviorTree.CPP does not ship, with its category and typed, described ports.

BehaviorTree.CPP refuses a file naming a kind no class is registered for ("Node not
recognized: Learn"), and Groot2 shows the ports of a custom kind only from these
declarations, so ``mdrlbt convert --to xml`` and ``mdrlbt export`` write one model per
learning, scenario or plugin kind the file uses. Port types are the C++ names BehaviorTree.CPP
itself writes (``std::string``, ``int``, ``double``, ``bool``); a port with a default carries
it as the text a file would hold. Converting such a file back to YAML leaves out the models
that say no more than the registry does, so YAML -> XML -> YAML gives the same file.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from mdrlbt.bt.builtin_types import BUILTIN_TYPES
from mdrlbt.bt.registry import REQUIRED, NodeType, PortSpec, Registry
from mdrlbt.dsl.model import TreeDocument

BTCPP_KINDS = frozenset(node_type.name for node_type in BUILTIN_TYPES)
"""The kinds BehaviorTree.CPP registers itself (a file needs no model for them)."""

CPP_TYPE_NAMES: dict[type, str] = {str: "std::string", int: "int", float: "double", bool: "bool"}
"""A port's value type as BehaviorTree.CPP names it in its own models."""


def _default_text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def port_model(spec: PortSpec) -> dict[str, str]:
    """One port as a ``TreeDocument.node_models`` port entry."""
    entry = {"direction": spec.direction.value}
    type_name = CPP_TYPE_NAMES.get(spec.type)
    if type_name is not None:
        entry["type"] = type_name
    if spec.default is not REQUIRED and spec.default is not None:
        entry["default"] = _default_text(spec.default)
    description = spec.description
    if spec.choices:
        description = f"{description} One of: {', '.join(spec.choices)}.".strip()
    if description:
        entry["description"] = description
    return entry


def node_model(node_type: NodeType) -> dict[str, Any]:
    """A registered kind as a ``TreeDocument.node_models`` entry."""
    entry: dict[str, Any] = {"category": node_type.category.value}
    if node_type.ports:
        entry["ports"] = {spec.name: port_model(spec) for spec in node_type.ports}
    return entry


def declared_models(doc: TreeDocument, registry: Registry) -> dict[str, dict[str, Any]]:
    """The models ``doc`` needs beyond its own: one per registered kind it uses that
    BehaviorTree.CPP lacks and the file does not declare, in the order of first use."""
    models: dict[str, dict[str, Any]] = {}
    for node in doc.walk():
        kind = node.kind
        if kind in BTCPP_KINDS or kind in models or kind in doc.node_models:
            continue
        node_type = registry.get(kind)
        if node_type is not None:  # an unknown kind is validate's to report
            models[kind] = node_model(node_type)
    return models


def without_generated_models(doc: TreeDocument, registry: Registry) -> TreeDocument:
    """``doc`` without the models that equal the registry's own declaration of their kind
    (what ``declared_models`` writes), for a YAML file that stays as it was written."""

    def generated(kind: str, model: dict[str, Any]) -> bool:
        found = registry.get(kind)
        return found is not None and kind not in BTCPP_KINDS and model == node_model(found)

    kept = {kind: model for kind, model in doc.node_models.items() if not generated(kind, model)}
    if len(kept) == len(doc.node_models):
        return doc
    positions = {kind: pos for kind, pos in doc.node_model_pos.items() if kind in kept}
    return replace(doc, node_models=kept, node_model_pos=positions)


def undeclared(doc: TreeDocument) -> list[str]:
    """What a BehaviorTree.CPP program would lack to load ``doc`` from its own models: each
    node whose kind BehaviorTree.CPP lacks and ``doc.node_models`` does not declare, and each
    attribute of such a node that is no declared port (``name`` aside), as
    ``"Kind"`` or ``"Kind.attribute"``, in file order, each once."""
    found: dict[str, None] = {}
    for node in doc.walk():
        if node.kind in BTCPP_KINDS:
            continue
        model = doc.node_models.get(node.kind)
        if model is None:
            found[node.kind] = None
            continue
        ports = model.get("ports", {})
        for name in node.attrs:
            if name != "name" and name not in ports:
                found[f"{node.kind}.{name}"] = None
    return list(found)
