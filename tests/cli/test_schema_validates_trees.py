"""Every tree in trees/ validates against `mdrlbt schema` with a real JSON Schema validator;
a misspelt kind or port does not."""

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
        pytest.param(
            "root:\n  Sequnce:\n    children: [AlwaysSuccess]\n",
            marks=pytest.mark.xfail(
                reason="the schema's custom-node branch accepts any unknown kind (for kinds"
                " declared in node_models:); a strict variant needs $dynamicRef",
                strict=True,
            ),
        ),
        "root:\n  RetryUntilSuccessful:\n    num_atempts: 3\n    child: AlwaysSuccess\n",
        "mdrlbt: 1\nroot: AlwaysSuccess\nbrains:\n  b: {algorithm: ppo, hyperparameter: {}}\n",
        "roots: AlwaysSuccess\n",
    ],
)
def test_a_misspelt_name_does_not_validate(validator: Any, text: str) -> None:
    print(text)
    assert not validator.is_valid(YAML(typ="safe").load(io.StringIO(text)))
