"""A JSON Schema (draft 2020-12) of the YAML tree format, generated from the node registry and
from ``BrainSettings``, so that editors complete node kinds, ports and brain settings.

Hook it into the YAML language server with a first line
``# yaml-language-server: $schema=./mdrlbt.schema.json`` (from ``mdrlbt schema -o``).

Every registered kind gets its own branch (its ports as properties, ``children:`` or
``child:`` by category). A file without ``node_models:`` may use registered kinds only, so a
misspelt kind is flagged. In a file with ``node_models:``, kinds the registry does not know
(the custom nodes declared there) match a generic branch that excludes the known names, so a
typo in a known kind's port is still flagged. The two cases are two families of node
definitions (``node`` and ``open_node``), chosen by an if/then/else at the top: JSON Schema
cannot make a nested ``$ref`` depend on a key at the top otherwise (short of ``$dynamicRef``,
which editors do not follow).
"""

from __future__ import annotations

from typing import Any

from mdrlbt.bt.registry import Category, NodeType, PortSpec, Registry
from mdrlbt.dsl.names import NAME_PATTERN
from mdrlbt.dsl.node_models import CATEGORIES, DIRECTIONS
from mdrlbt.dsl.yaml_loader import WRAPPER_ELEMENTS
from mdrlbt.rl.config import BrainSettings, PPOHyperparameters, SACHyperparameters
from mdrlbt.sim.task_loader import OBSERVATION_GROUPS

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"
NAME = f"^{NAME_PATTERN.pattern}$"
BLACKBOARD_REF = {"type": "string", "pattern": r"^\{[^{}]+\}$", "description": "{key}"}
TEXT = {"type": ["string", "number", "boolean"]}
COMMON_ATTRIBUTES: dict[str, Any] = {
    "name": {"type": "string", "description": "the node's instance name"},
    **{
        key: {"type": "string", "description": f"BT.CPP pre/post condition script ({key})"}
        for key in (
            "_skipIf",
            "_successIf",
            "_failureIf",
            "_while",
            "_onSuccess",
            "_onFailure",
            "_onHalted",
            "_post",
        )
    },
}


def _port_schema(port: PortSpec) -> dict[str, Any]:
    if port.type is bool:
        schema: dict[str, Any] = {"anyOf": [{"type": "boolean"}, BLACKBOARD_REF]}
    elif port.type is int:
        schema = {"anyOf": [{"type": "integer"}, BLACKBOARD_REF]}
    elif port.type is float:
        schema = {"anyOf": [{"type": "number"}, BLACKBOARD_REF]}
    else:
        schema = dict(TEXT)
    description = port.description or f"{port.direction} port ({port.type.__name__})"
    schema["description"] = description
    if not port.required and isinstance(port.default, str | int | float | bool):
        schema["default"] = port.default
    return schema


def _children_schema(node_type: NodeType, node_ref: str) -> dict[str, Any]:
    if node_type.max_children == 0:
        return {}
    children: dict[str, Any] = {"type": "array", "items": {"$ref": node_ref}}
    if node_type.min_children:
        children["minItems"] = node_type.min_children
    if node_type.max_children is not None:
        children["maxItems"] = node_type.max_children
    found = {"children": children}
    if node_type.max_children == 1:
        found["child"] = {"$ref": node_ref}
    return found


def _kind_schema(node_type: NodeType, node_ref: str) -> dict[str, Any]:
    properties: dict[str, Any] = dict(COMMON_ATTRIBUTES)
    properties.update({port.name: _port_schema(port) for port in node_type.ports})
    properties.update(_children_schema(node_type, node_ref))
    body: dict[str, Any] = {
        "type": ["object", "null"],
        "properties": properties,
        "additionalProperties": node_type.category == Category.SUBTREE,
    }
    required = [port.name for port in node_type.ports if port.required]
    if required:
        body["type"] = "object"
        body["required"] = required
    description = node_type.description or f"{node_type.category} node"
    if node_type.learning:
        description += " (learning node)"
    body["description"] = description
    return {
        "type": "object",
        "properties": {node_type.name: body},
        "required": [node_type.name],
        "additionalProperties": False,
    }


def _node_family(registry: Registry, prefix: str, custom_kinds: bool) -> dict[str, Any]:
    """``{prefix}node`` and its kinds; with ``custom_kinds``, unknown kinds are accepted too."""
    node_ref = f"#/$defs/{prefix}node"
    known = sorted(t.name for t in registry)
    bare_ok = sorted(
        t.name for t in registry if not any(p.required for p in t.ports) and t.min_children == 0
    )
    defs: dict[str, Any] = {f"{prefix}kind_{t.name}": _kind_schema(t, node_ref) for t in registry}
    branches: list[dict[str, Any]] = [
        {"type": "string", "enum": bare_ok},
        *({"$ref": f"#/$defs/{prefix}kind_{name}"} for name in known),
    ]
    if custom_kinds:
        unknown_name = {"pattern": NAME, "not": {"enum": known + list(WRAPPER_ELEMENTS)}}
        generic_body = {
            "type": ["object", "null"],
            "properties": {
                "children": {"type": "array", "items": {"$ref": node_ref}},
                "child": {"$ref": node_ref},
            },
            "additionalProperties": TEXT,
        }
        defs[f"{prefix}custom_node"] = {
            "type": "object",
            "minProperties": 1,
            "maxProperties": 1,
            "propertyNames": unknown_name,
            "additionalProperties": generic_body,
            "description": "a node kind declared under node_models:",
        }
        branches[1:1] = [{"type": "string", **unknown_name}]
        branches.append({"$ref": f"#/$defs/{prefix}custom_node"})
    defs[f"{prefix}node"] = {"anyOf": branches}
    return defs


def _node_defs(registry: Registry) -> dict[str, Any]:
    return {
        **_node_family(registry, "", custom_kinds=False),
        **_node_family(registry, "open_", custom_kinds=True),
    }


def _trees_of(node_ref: str) -> dict[str, Any]:
    return {
        "properties": {
            "root": {"$ref": node_ref},
            "subtrees": {"additionalProperties": {"$ref": node_ref}},
        }
    }


def _brain_defs() -> dict[str, Any]:
    defs: dict[str, Any] = {}
    for model in (BrainSettings, PPOHyperparameters, SACHyperparameters):
        schema = model.model_json_schema(ref_template="#/$defs/{model}")
        defs.update(schema.pop("$defs", {}))
        defs[model.__name__] = schema
    brain = defs["BrainSettings"]
    # the groups are the same in every scenario: an editor can complete them
    brain["properties"]["observations"]["items"] = {"enum": list(OBSERVATION_GROUPS)}
    brain["allOf"] = [
        {
            "if": {"properties": {"algorithm": {"const": algorithm}}},
            "then": {"properties": {"hyperparameters": {"$ref": f"#/$defs/{hyper.__name__}"}}},
        }
        for algorithm, hyper in (("ppo", PPOHyperparameters), ("sac", SACHyperparameters))
    ]
    return defs


def _node_models_schema() -> dict[str, Any]:
    port = {
        "type": "object",
        "properties": {
            "direction": {"enum": list(DIRECTIONS)},
            "type": {"type": "string"},
            "default": {"type": "string"},
            "description": {"type": "string"},
        },
        "required": ["direction"],
        "additionalProperties": False,
    }
    model = {
        "type": "object",
        "properties": {
            "category": {"enum": list(CATEGORIES)},
            "ports": {"type": "object", "additionalProperties": port},
            "attributes": {"type": "object", "additionalProperties": {"type": "string"}},
        },
        "required": ["category"],
        "additionalProperties": False,
    }
    return {"type": "object", "propertyNames": {"pattern": NAME}, "additionalProperties": model}


def tree_schema(registry: Registry) -> dict[str, Any]:
    """The JSON Schema of a YAML tree file for the node kinds of ``registry``."""
    defs = _brain_defs()
    defs.update(_node_defs(registry))
    return {
        "$schema": SCHEMA_DIALECT,
        "title": "mdrlbt tree file",
        "description": "A behavior tree with deep-RL learning nodes (MDRL-BT).",
        "type": "object",
        "properties": {
            "mdrlbt": {"const": 1, "description": "format version"},
            "name": {"type": "string"},
            "scenario": {"type": "string", "description": "the scenario to train in"},
            "main_tree": {"type": "string", "pattern": NAME, "default": "main"},
            "brains": {
                "type": "object",
                "propertyNames": {"pattern": NAME},
                "additionalProperties": {"$ref": "#/$defs/BrainSettings"},
            },
            "node_models": _node_models_schema(),
            "root": {"description": "the main tree"},
            "subtrees": {
                "type": "object",
                "propertyNames": {"pattern": NAME},
                "description": "named trees, included with SubTree: {ID: name}",
            },
        },
        "required": ["root"],
        "additionalProperties": False,
        "if": {"required": ["node_models"]},
        "then": _trees_of("#/$defs/open_node"),
        "else": _trees_of("#/$defs/node"),
        "$defs": defs,
    }
