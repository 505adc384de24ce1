"""``mdrlbt validate`` over every file a tree reads: includes, the scenario's task file and
scene. A problem in any of them is a diagnostic at its place, the JSON is always printed,
and a file is "ok" only when nothing it reads has an error."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from typer.testing import CliRunner

from mdrlbt import cli
from mdrlbt.sim.scenario_catalog import SCENARIOS_DIR

runner = CliRunner()
GOOD = "mdrlbt: 1\nscenario: fire_rescue_1\nroot:\n  MoveTo: {object: victim}\n"


def _tree(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _broken_scenario(tmp_path: Path) -> Path:
    folder = tmp_path / "mine"
    shutil.copytree(SCENARIOS_DIR / "fire_rescue_1", folder)
    task = folder / "task.yaml"
    task.write_bytes(task.read_bytes().replace(b"substeps: 5", b"subst\x00eps: 5"))
    return task


def test_a_nul_byte_in_the_task_file_is_a_diagnostic_and_json_lists_every_file(
    tmp_path: Path,
) -> None:
    task = _broken_scenario(tmp_path)
    good = _tree(tmp_path, "good.yaml", GOOD)
    bad = _tree(tmp_path, "bad.yaml", GOOD.replace("fire_rescue_1", "./mine"))
    typo = _tree(tmp_path, "typo.yaml", GOOD.replace("victim", "victm"))
    result = runner.invoke(
        cli.app, ["validate", "--format", "json", str(good), str(bad), str(typo)]
    )
    assert result.exit_code == 2
    found = json.loads(result.stdout)
    assert [(d["file"], d["line"], d["column"], d["code"]) for d in found] == [
        (str(task), 7, 6, "source.binary"),
        (str(typo), 4, 12, "scenario-name"),
    ]
    assert found[0]["message"] == "binary file: it contains a NUL byte"


def test_ok_is_not_printed_after_an_error_in_the_scenarios_task_file(tmp_path: Path) -> None:
    task = _broken_scenario(tmp_path)
    good = _tree(tmp_path, "good.yaml", GOOD)
    bad = _tree(tmp_path, "bad.yaml", GOOD.replace("fire_rescue_1", "./mine"))
    result = runner.invoke(cli.app, ["validate", str(bad), str(good)])
    assert result.exit_code == 2
    assert result.stdout.splitlines() == [
        f"{task}:7:6: error: binary file: it contains a NUL byte (task files are UTF-8 text "
        "(.yaml))",
        f"{good}: ok",
    ]


def test_ok_is_not_printed_after_an_error_in_an_included_file(tmp_path: Path) -> None:
    included = tmp_path / "shared.xml"
    included.write_bytes(
        b'<root BTCPP_format="4">\n  <BehaviorTree ID="Shared">\n    <AlwaysSuccess/>\x00\n'
        b"  </BehaviorTree>\n</root>\n"
    )
    main = _tree(
        tmp_path,
        "main.xml",
        '<root BTCPP_format="4" main_tree_to_execute="main">\n  <include path="shared.xml"/>\n'
        '  <BehaviorTree ID="main">\n    <SubTree ID="Shared"/>\n  </BehaviorTree>\n</root>\n',
    )
    result = runner.invoke(cli.app, ["validate", str(main)])
    assert result.exit_code == 2
    assert result.stdout.splitlines() == [
        f"{included}:3:21: error: binary file: it contains a NUL byte (tree files are UTF-8 "
        f"text (.yaml, .yml or .xml); included at {main}:2:12)"
    ]


def test_help_says_what_a_scenario_name_and_a_scenario_path_mean() -> None:
    result = runner.invoke(cli.app, ["--help"], terminal_width=400)
    assert result.exit_code == 0
    shown = " ".join(result.stdout.replace("│", " ").split())
    assert " ".join(cli.SCENARIO_HELP.split()) in shown
