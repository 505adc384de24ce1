"""``mdrlbt convert --to xml`` declares in ``<TreeNodesModel>`` every kind the file uses that
BehaviorTree.CPP does not ship, with the registry's typed ports; converting back to YAML
leaves those declarations out again."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from mdrlbt import cli
from mdrlbt.compiler.tree_nodes_model import BTCPP_KINDS, node_model, undeclared
from mdrlbt.dsl.loader import load_document
from mdrlbt.node_kinds import default_registry

TREES = Path(__file__).resolve().parents[2] / "trees"
runner = CliRunner()


def convert(source: Path, out: Path) -> Path:
    result = runner.invoke(cli.app, ["convert", str(source), "-o", str(out)])
    assert result.exit_code == 0, result.output
    return out


@pytest.mark.parametrize("tree", sorted(TREES.glob("*.yaml")), ids=lambda path: path.stem)
def test_every_custom_kind_and_port_is_declared(tree: Path, tmp_path: Path) -> None:
    doc = load_document(str(convert(tree, tmp_path / "tree.xml")))
    assert undeclared(doc) == []
    used = {node.kind for node in doc.walk()} - BTCPP_KINDS
    assert sorted(doc.node_models) == sorted(used)


def test_a_declaration_carries_the_registered_ports(tmp_path: Path) -> None:
    doc = load_document(str(convert(TREES / "exp1_bt.yaml", tmp_path / "tree.xml")))
    registry = default_registry()
    for kind, model in doc.node_models.items():
        assert model == node_model(registry.get(kind))
    move_to = doc.node_models["MoveTo"]
    assert move_to["category"] == "Action"
    assert move_to["ports"]["object"]["type"] == "std::string"


def test_learning_ports_are_typed_with_defaults(tmp_path: Path) -> None:
    doc = load_document(str(convert(TREES / "exp1_option_sac.yaml", tmp_path / "tree.xml")))
    learn = doc.node_models["Learn"]["ports"]
    assert learn["max_steps"] == {
        "direction": "input",
        "type": "int",
        "default": "0",
        "description": "Step limit; 0: none.",
    }
    assert "default" not in learn["success_reward"]  # inherited from the brain or scenario
    composite = doc.node_models["LearningSequence"]
    assert composite["category"] == "Control"
    assert composite["ports"]["mode"]["description"].endswith("One of: step, order.")


def test_yaml_to_xml_to_yaml_adds_no_models(tmp_path: Path) -> None:
    xml = convert(TREES / "exp1_option_sac.yaml", tmp_path / "tree.xml")
    back = load_document(str(convert(xml, tmp_path / "back.yaml")))
    assert back.node_models == {}
    assert convert(tmp_path / "back.yaml", tmp_path / "again.xml").read_text(
        encoding="utf-8"
    ) == xml.read_text(encoding="utf-8")


def test_a_files_own_declaration_is_kept(tmp_path: Path) -> None:
    source = tmp_path / "own.yaml"
    source.write_text(
        "mdrlbt: 1\n"
        "node_models:\n"
        "  Learn: {category: Action, ports: {brain: {direction: input}}}\n"
        "  Blink: {category: Action}\n"
        "root:\n"
        "  Sequence:\n"
        "    children: [Blink]\n",
        encoding="utf-8",
    )
    doc = load_document(str(convert(source, tmp_path / "own.xml")))
    own = {"category": "Action", "ports": {"brain": {"direction": "input"}}}
    assert doc.node_models["Learn"] == own
    back = load_document(str(convert(tmp_path / "own.xml", tmp_path / "back.yaml")))
    assert sorted(back.node_models) == ["Blink", "Learn"]


def test_undeclared_names_kinds_and_ports(tmp_path: Path) -> None:
    source = tmp_path / "bare.xml"
    source.write_text(
        '<root BTCPP_format="4"><BehaviorTree ID="main"><Sequence>'
        '<TaskDone task="rescue" name="done"/><MoveTo object="fire" speed="2"/>'
        "</Sequence></BehaviorTree>"
        '<TreeNodesModel><Action ID="MoveTo"><input_port name="object"/></Action>'
        "</TreeNodesModel></root>",
        encoding="utf-8",
    )
    assert undeclared(load_document(str(source))) == ["TaskDone", "MoveTo.speed"]
