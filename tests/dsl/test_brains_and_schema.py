"""Brains in XML keep YAML's types; the JSON Schema covers every registered node kind."""

from __future__ import annotations

from typing import Any, get_origin

import pytest

from mdrlbt.compiler.schema import tree_schema
from mdrlbt.dsl.source import SourceText
from mdrlbt.dsl.xml_brains import LIST_KEYS
from mdrlbt.dsl.xml_loader import load_xml
from mdrlbt.node_kinds import default_registry
from mdrlbt.rl.config import BrainSettings

TREE = '<BehaviorTree ID="main"><AlwaysSuccess/></BehaviorTree>'


def brain_xml(brain: str) -> str:
    return f'<root BTCPP_format="4">\n<Brains>\n{brain}\n</Brains>\n{TREE}</root>'


def load_brain(brain: str):
    doc, diagnostics = load_xml(SourceText("b.xml", brain_xml(brain)))
    return doc, [str(d) for d in diagnostics]


def test_brain_attributes_read_with_yaml_types() -> None:
    doc, diagnostics = load_brain(
        '<Brain ID="nav" algorithm="ppo" observations="rays, target" frozen="true" seed="7"'
        ' init_from="\'256\'" actions="null">'
        '<hyperparameters batch_size="256" learning_rate="3.0e-4" beta="[1, 2]"/></Brain>'
    )
    assert diagnostics == []
    settings = doc.brains["nav"].settings
    assert settings == {
        "algorithm": "ppo",
        "observations": ["rays", "target"],
        "frozen": True,
        "seed": 7,
        "init_from": "256",
        "actions": None,
        "hyperparameters": {"batch_size": 256, "learning_rate": 3.0e-4, "beta": [1, 2]},
    }
    assert [type(v) for v in settings["hyperparameters"].values()] == [int, float, list]


def test_xml_lists_without_brackets_exactly_the_list_settings_of_a_brain() -> None:
    fields = BrainSettings.model_fields.items()
    assert {name for name, info in fields if get_origin(info.annotation) is list} == LIST_KEYS


def test_brain_keys_and_list_items_have_their_own_columns() -> None:
    doc, _ = load_brain(
        '<Brain ID="nav" observations="rays, target"><hyperparameters x="1"/></Brain>'
    )
    positions = {k: str(p) for k, p in doc.brains["nav"].key_pos.items()}
    assert positions == {
        "observations": "b.xml:3:17",
        "observations.0": "b.xml:3:31",
        "observations.1": "b.xml:3:37",
        "hyperparameters": "b.xml:3:45",
        "hyperparameters.x": "b.xml:3:62",
    }


@pytest.mark.parametrize(
    ("brain", "expected"),
    [
        (
            '<Brain ID="nav" actions="a, b"/>',
            "b.xml:3:17: error: brain setting 'actions' holds 2 values (quote a text with commas"
            " ('a, b'), or write a list as [a, b])",
        ),
        (
            '<Brain ID="nav" hyperparameters="1"><hyperparameters/></Brain>',
            "b.xml:3:37: error: brain setting 'hyperparameters' is given twice (give it once, as"
            " an attribute or as an element)",
        ),
        (
            '<Brain ID="nav" init_from="[runs"/>',
            "b.xml:3:17: error: cannot read brain setting 'init_from' (quote text with single"
            " quotes, e.g. init_from=\"'runs/a b'\")",
        ),
        (
            '<Brain algorithm="ppo"/>',
            'b.xml:3:1: error: <Brain> needs ID= (<Brain ID="navigator" algorithm="ppo"/>)',
        ),
        (
            '<Brain ID="nav"/><Brain ID="nav"/>',
            "b.xml:3:25: error: brain 'nav' is defined twice (the first is at b.xml:3:1)",
        ),
    ],
)
def test_brain_errors_have_exact_messages(brain: str, expected: str) -> None:
    assert load_brain(brain)[1] == [expected]


def refs(value: Any) -> list[str]:
    if isinstance(value, dict):
        found = [value["$ref"]] if "$ref" in value else []
        return found + [r for v in value.values() for r in refs(v)]
    if isinstance(value, list):
        return [r for v in value for r in refs(v)]
    return []


def test_schema_has_every_node_kind_with_its_ports_and_resolvable_refs() -> None:
    registry = default_registry()
    schema = tree_schema(registry)
    defs = schema["$defs"]
    for node_type in registry:
        body = defs[f"kind_{node_type.name}"]["properties"][node_type.name]
        assert {p.name for p in node_type.ports} <= set(body["properties"]), node_type.name
    missing = {r for r in refs(schema) if r.removeprefix("#/$defs/") not in defs}
    assert missing == set()


def test_schema_brains_use_brain_settings_with_hyperparameters_by_algorithm() -> None:
    schema = tree_schema(default_registry())
    assert schema["properties"]["brains"]["additionalProperties"] == {
        "$ref": "#/$defs/BrainSettings"
    }
    brain = schema["$defs"]["BrainSettings"]
    assert brain["additionalProperties"] is False
    assert [rule["then"] for rule in brain["allOf"]] == [
        {"properties": {"hyperparameters": {"$ref": "#/$defs/PPOHyperparameters"}}},
        {"properties": {"hyperparameters": {"$ref": "#/$defs/SACHyperparameters"}}},
    ]
    assert brain["properties"]["observations"]["items"] == {
        "enum": ["rays", "self", "target", "tasks", "targets", "waypoint", "waypoints"]
    }
    learn = schema["$defs"]["kind_Learn"]["properties"]["Learn"]
    assert learn["required"] == ["brain"]
    assert learn["description"].endswith("(learning node)")
