"""The YAML format: shapes, source text of attributes, positions, and every error message."""

from __future__ import annotations

import pytest
from doc_outline import outline

from mdrlbt.dsl.source import SourceText
from mdrlbt.dsl.yaml_loader import load_yaml

GOOD = """\
mdrlbt: 1
name: demo
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: ppo
    observations: [rays, target]
    hyperparameters: {batch_size: 256, learning_rate: 3.0e-4}
root:
  Sequence:
    children:
      - Learn: {name: go, brain: navigator, n: 3, x: 0.5, t: true, q: '3'}
      - Inverter:
          child: AlwaysFailure
      - Parallel: [AlwaysSuccess, AlwaysSuccess]
subtrees:
  Other: AlwaysSuccess
"""


def load(text: str):
    return load_yaml(SourceText("t.yaml", text))


def messages(text: str) -> list[str]:
    doc, diagnostics = load(text)
    return [str(d) for d in diagnostics]


def test_good_file_reads_as_a_tree_with_attribute_source_text() -> None:
    doc, diagnostics = load(GOOD)
    print("\n".join(outline(doc.root)))
    assert diagnostics == []
    assert outline(doc.root) == [
        "Sequence",
        "  Learn name=go brain=navigator n=3 x=0.5 t=true q=3",
        "  Inverter",
        "    AlwaysFailure",
        "  Parallel",
        "    AlwaysSuccess",
        "    AlwaysSuccess",
    ]
    assert list(doc.trees) == ["main", "Other"]
    assert (doc.name, doc.scenario, doc.main_tree) == ("demo", "fire_rescue_1", "main")


def test_brain_settings_keep_yaml_types_and_positions_of_every_key() -> None:
    doc, _ = load(GOOD)
    brain = doc.brains["navigator"]
    assert brain.settings == {
        "algorithm": "ppo",
        "observations": ["rays", "target"],
        "hyperparameters": {"batch_size": 256, "learning_rate": 3.0e-4},
    }
    positions = {path: (p.line, p.column) for path, p in brain.key_pos.items()}
    assert positions == {
        "algorithm": (6, 5),
        "observations": (7, 5),
        "observations.0": (7, 20),
        "observations.1": (7, 26),
        "hyperparameters": (8, 5),
        "hyperparameters.batch_size": (8, 23),
        "hyperparameters.learning_rate": (8, 40),
    }


def test_nodes_and_attributes_point_at_their_keys() -> None:
    doc, _ = load(GOOD)
    learn = doc.root.children[0]
    assert (learn.pos.line, learn.pos.column) == (12, 9)
    assert {k: (a.pos.line, a.pos.column) for k, a in learn.attrs.items()}["n"] == (12, 45)
    assert str(doc.root.children[1].children[0].pos) == "t.yaml:14:18"


def test_main_tree_renames_root_and_comes_first() -> None:
    doc, diagnostics = load("subtrees: {A: AlwaysSuccess}\nmain_tree: M\nroot: AlwaysFailure\n")
    assert diagnostics == []
    assert list(doc.trees) == ["M", "A"]


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            "root: AlwaysSuccess\nnmae: x\n",
            "t.yaml:2:1: error: unknown key 'nmae' (did you mean 'name'? valid: mdrlbt, name,"
            " scenario, main_tree, brains, node_models, root, subtrees)",
        ),
        (
            "mdrlbt: 2\nroot: AlwaysSuccess\n",
            "t.yaml:1:9: error: unsupported format version '2' (this mdrlbt reads version 1:"
            " write 'mdrlbt: 1')",
        ),
        ("name: x\n", "t.yaml:1:1: error: missing key 'root' (add 'root:' with the main tree)"),
        (
            "root:\n  Learn: {goal: {reach: victim}}\n",
            "t.yaml:2:17: error: attribute 'goal' must be a single value, not a mapping"
            " (write it as text, e.g. name: value)",
        ),
        (
            "root:\n  Learn: {goal: }\n",
            "t.yaml:2:16: error: attribute 'goal' must be a single value, not nothing"
            " (write it as text, e.g. name: value)",
        ),
        (
            "root:\n  Learn:\n  brain: x\n",
            "t.yaml:2:3: error: a node is a kind or a one-key mapping 'Kind: {attributes}', not"
            " a mapping with keys Learn, brain (indent the attributes under the kind,"
            " e.g. - Learn: {brain: navigator})",
        ),
        (
            "root:\n  Sequence: {children: [A], child: B}\n",
            "t.yaml:2:29: error: 'child' given after 'children' (give 'children:' (a list) or"
            " 'child:' (one node), not both)",
        ),
        (
            "root:\n  Sequence: {children: A}\n",
            "t.yaml:2:24: error: 'children' must be a list of nodes, not 'A' (write children:"
            " [A, B] or one '- Node' per line)",
        ),
        (
            "root:\n  Action: {ID: X}\n",
            "t.yaml:2:3: error: 'Action' is a BT.CPP XML wrapper, not a node kind (write the"
            ' node\'s ID as the kind: <Action ID="MoveTo"/> is MoveTo: {})',
        ),
        (
            "root: 'my node'\n",
            "t.yaml:1:7: error: node kind 'my node' must start with a letter or '_' and hold"
            " only letters, digits, '_', '.' and '-' (e.g. MoveTo)",
        ),
        (
            "root: A\nsubtrees: {main: B}\n",
            "t.yaml:2:12: error: subtree 'main' has the ID of the main tree (rename it, or set"
            " main_tree: to another ID than 'main')",
        ),
        (
            'root:\n  A: {x: "a\\x01b"}\n',
            "t.yaml:2:10: error: attribute 'x' holds the control character U+0001 (remove it:"
            " tree values must be XML-safe text)",
        ),
        (
            "root: A\nnode_models: {X: {category: Acton}}\n",
            "t.yaml:2:29: error: unknown category 'Acton' (did you mean 'Action'? valid: Action,"
            " Condition, Control, Decorator, SubTree)",
        ),
        (
            "root: A\nnode_models: {X: {category: Action, ports: {p: {type: int}}}}\n",
            "t.yaml:2:45: error: port 'p' needs a direction (direction: input | output | inout)",
        ),
        (
            "- root: A\n",
            "t.yaml:1:1: error: a tree file must be a mapping, not a list (start with"
            " 'mdrlbt: 1' and 'root:')",
        ),
    ],
)
def test_shape_errors_have_exact_messages(text: str, expected: str) -> None:
    assert messages(text) == [expected]


def test_every_error_of_a_file_is_reported_at_once() -> None:
    found = messages("nmae: x\nroot:\n  Seq: {a: [1], b: {c: d}}\n")
    assert [m.split(": error: ")[0] for m in found] == ["t.yaml:1:1", "t.yaml:3:12", "t.yaml:3:20"]


def test_node_models_are_read_with_their_ports() -> None:
    doc, diagnostics = load(
        "root: MoveTo\nnode_models:\n  MoveTo:\n    category: Action\n"
        "    ports: {goal: {direction: input, type: str, default: home}}\n"
    )
    assert diagnostics == []
    assert doc.node_models == {
        "MoveTo": {
            "category": "Action",
            "ports": {"goal": {"direction": "input", "type": "str", "default": "home"}},
        }
    }
    assert str(doc.node_model_pos["MoveTo"]) == "t.yaml:3:3"
