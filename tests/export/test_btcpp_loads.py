"""BehaviorTree.CPP loads every XML file this tool writes (``btcpp_stand_ins``), and the
kinds this tool calls BehaviorTree.CPP's are BehaviorTree.CPP's."""

from __future__ import annotations

from pathlib import Path

import pytest
from btcpp_stand_ins import load_in_btcpp, stand_in_factory
from typer.testing import CliRunner

from mdrlbt import cli
from mdrlbt.bt.builtin_types import BUILTIN_TYPES

TREES = Path(__file__).resolve().parents[2] / "trees"
runner = CliRunner()
NEWER_THAN_THE_WHEEL = {"TryCatch"}
"""Kinds of BehaviorTree.CPP 4.10 that the 4.8 inside ``behaviortreepy`` lacks."""


@pytest.mark.parametrize("tree", sorted(TREES.glob("*.yaml")), ids=lambda path: path.stem)
def test_btcpp_loads_a_converted_tree(tree: Path, tmp_path: Path) -> None:
    out = tmp_path / "tree.xml"
    result = runner.invoke(cli.app, ["convert", str(tree), "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert "main" in load_in_btcpp(out.read_text(encoding="utf-8"))


def test_without_the_models_btcpp_refuses_a_learning_tree(tmp_path: Path) -> None:
    out = tmp_path / "tree.xml"
    runner.invoke(cli.app, ["convert", str(TREES / "exp1_bt_ppo.yaml"), "-o", str(out)])
    text = out.read_text(encoding="utf-8")
    bare = text[: text.index("<TreeNodesModel>")] + "</root>\n"
    factory = stand_in_factory({})
    with pytest.raises(RuntimeError, match="Node not recognized: Learn"):
        factory.register_behavior_tree_from_text(bare)


@pytest.mark.parametrize(
    "node_type",
    [t for t in BUILTIN_TYPES if t.name not in NEWER_THAN_THE_WHEEL | {"SubTree"}],
    ids=lambda node_type: node_type.name,
)
def test_btcpp_ships_the_kinds_called_its_own(node_type) -> None:  # noqa: ANN001
    children = max(node_type.min_children, 1 if node_type.max_children != 0 else 0)
    inner = "<AlwaysSuccess/>" * children
    text = (
        f'<root BTCPP_format="4"><BehaviorTree ID="T"><{node_type.name}>{inner}'
        f"</{node_type.name}></BehaviorTree></root>"
    )
    stand_in_factory({}).register_behavior_tree_from_text(text)
