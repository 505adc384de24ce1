"""`mdrlbt validate` places a script's bad token at its exact line:column, YAML and XML."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from mdrlbt import cli

runner = CliRunner()
SKIP_IF_MESSAGE = (
    "error: AlwaysSuccess: script in '_skipIf': expected a value, a name or '(', found '=='"
)

CASES = [
    ("t.yaml", 'root:\n  AlwaysSuccess: {_skipIf: "x ==== 1"}\n', "2:33"),
    ("t.yaml", "root:\n  AlwaysSuccess:\n    _skipIf: x ==== 1\n", "3:18"),
    (
        "t.xml",
        '<root BTCPP_format="4"><BehaviorTree ID="main">\n'
        '  <AlwaysSuccess _skipIf="x ==== 1"/>\n</BehaviorTree></root>\n',
        "2:31",
    ),
]


@pytest.mark.parametrize(("name", "text", "where"), CASES)
def test_validate_points_at_the_bad_token(tmp_path: Path, name: str, text: str, where: str) -> None:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    result = runner.invoke(cli.app, ["validate", str(path)])
    assert (result.exit_code, result.stdout) == (2, f"{path}:{where}: {SKIP_IF_MESSAGE}\n")


def test_validate_maps_columns_back_through_xml_entities(tmp_path: Path) -> None:
    path = tmp_path / "t.xml"
    path.write_text(
        '<root BTCPP_format="4"><BehaviorTree ID="main">\n'
        '  <AlwaysSuccess _skipIf="a &amp;&amp; x ==== 1"/>\n</BehaviorTree></root>\n',
        encoding="utf-8",
    )
    result = runner.invoke(cli.app, ["validate", str(path)])
    assert result.stdout == f"{path}:2:44: {SKIP_IF_MESSAGE}\n"


def test_validate_refuses_move_to_and_learn_running_at_once(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text(
        "mdrlbt: 1\nscenario: fire_rescue_1\n"
        "brains:\n  nav: {algorithm: ppo, observations: [rays, target, self], actions: move4}\n"
        "root:\n  Parallel:\n    success_count: 1\n    children:\n"
        "      - MoveTo: {object: victim}\n"
        "      - Learn: {brain: nav, goal: reach, target: fire}\n",
        encoding="utf-8",
    )
    result = runner.invoke(cli.app, ["validate", str(path)])
    assert (result.exit_code, result.stdout) == (
        2,
        f"{path}:10:9: error: Learn and MoveTo (line 9) both drive the agent and would run at "
        "once under Parallel (line 6); only one node may set the controls at a time (run them "
        "one after the other under a Sequence or Fallback, or keep a single driving branch in "
        "the Parallel)\n",
    )
