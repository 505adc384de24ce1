"""Every tree in trees/ validates against `mdrlbt schema` with a real JSON Schema validator;
a misspelt kind or port does not; custom kinds pass only in a file that declares node_models."""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import pytest
from ruamel.yaml import YAML
from typer.testing import CliRunner

from mdrlbt import cli
from mdrlbt.dsl.convert import write_document
from mdrlbt.dsl.loader import load_document

jsonschema = pytest.importorskip("jsonschema")
TREES = Path(__file__).resolve().parents[2] / "trees"
TREE_FILES = sorted(p for p in TREES.rglob("*") if p.suffix in (".yaml", ".yml", ".xml"))


@pytest.fixture(scope="module")
def validator() -> Any:
    result = CliRunner().invoke(cli.app, ["schema"])
    schema = json.loads(result.stdout)
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def yaml_data(path: Path) -> Any:
    """The file as the YAML data an editor checks (an XML tree converted to YAML first)."""
    text = path.read_text(encoding="utf-8")
    if path.suffix == ".xml":
        text = write_document(load_document(str(path)), "yaml")
    return YAML(typ="safe").load(io.StringIO(text))


@pytest.mark.parametrize("path", TREE_FILES, ids=lambda p: str(p.relative_to(TREES)))
def test_every_tree_file_validates_against_the_schema(validator: Any, path: Path) -> None:
    assert [error.message for error in validator.iter_errors(yaml_data(path))] == []


@pytest.mark.parametrize(
    "text",
    [
        "root:\n  Sequnce:\n    children: [AlwaysSuccess]\n",
        "root: AlwaysSucess\n",
        "root: AlwaysSuccess\nsubtrees:\n  Side:\n    Inverter: {child: AlwaysFailur}\n",
        "root:\n  RetryUntilSuccessful:\n    num_atempts: 3\n    child: AlwaysSuccess\n",
        "mdrlbt: 1\nroot: AlwaysSuccess\nbrains:\n  b: {algorithm: ppo, hyperparameter: {}}\n",
        "roots: AlwaysSuccess\n",
    ],
)
def test_a_misspelt_name_does_not_validate(validator: Any, text: str) -> None:
    assert not validator.is_valid(YAML(typ="safe").load(io.StringIO(text)))


WITH_MODELS = """\
node_models:
  WaveHand: {category: Action, ports: {speed: {direction: input}}}
root:
  Sequence:
    children:
      - WaveHand: {speed: 2}
      - Inverter: {child: WaveHand}
"""


def test_custom_kinds_validate_where_node_models_declares_kinds(validator: Any) -> None:
    data = YAML(typ="safe").load(io.StringIO(WITH_MODELS))
    assert [error.message for error in validator.iter_errors(data)] == []
    del data["node_models"]
    assert not validator.is_valid(data)


def test_known_kinds_keep_their_ports_beside_node_models(validator: Any) -> None:
    text = WITH_MODELS.replace("{child: WaveHand}", "{child: WaveHand, num_atempts: 1}")
    assert not validator.is_valid(YAML(typ="safe").load(io.StringIO(text)))
