"""`mdrlbt tick` of a tree it cannot tick (scenario or learning nodes, a bad file) says so,
in JSON too; loops that never give the tick back are kept as in BehaviorTree.CPP, and
`mdrlbt validate` warns about them."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mdrlbt import cli

runner = CliRunner()
SCENARIO_TREE = (
    "mdrlbt: 1\nscenario: fire_rescue_1\nroot:\n  Fallback:\n    children:\n"
    "      - TaskDone: {task: save_victim}\n      - MoveTo: {object: victim}\n"
)
LEARNING_TREE = (
    "mdrlbt: 1\nscenario: fire_rescue_1\nbrains:\n  nav: {algorithm: ppo, actions: move4}\n"
    "root:\n  Learn: {brain: nav, goal: reach, target: victim}\n"
)


def _file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "t.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_tick_of_a_scenario_tree_names_the_command_that_runs_it(tmp_path: Path) -> None:
    path = _file(tmp_path, SCENARIO_TREE)
    result = runner.invoke(cli.app, ["tick", str(path)])
    assert (result.exit_code, result.stdout) == (2, "")
    assert result.stderr == (
        f"{path}:6:9: error: TaskDone needs a scenario: 'mdrlbt tick' runs logic-only trees "
        f"(run it in its scenario with 'mdrlbt eval {path}')\n"
    )


def test_tick_of_a_learning_tree_names_train(tmp_path: Path) -> None:
    path = _file(tmp_path, LEARNING_TREE)
    result = runner.invoke(cli.app, ["tick", str(path)])
    assert result.exit_code == 2
    assert result.stderr == (
        f"{path}:6:3: error: Learn needs a scenario: 'mdrlbt tick' runs logic-only trees "
        f"(train it with 'mdrlbt train {path}', then run it with 'mdrlbt eval RUN_DIR')\n"
    )


def test_tick_json_of_a_scenario_tree_prints_the_diagnostic(tmp_path: Path) -> None:
    path = _file(tmp_path, SCENARIO_TREE)
    result = runner.invoke(cli.app, ["tick", str(path), "--json"])
    assert result.exit_code == 2
    assert json.loads(result.stdout) == {
        "ticks": [],
        "diagnostics": [
            {
                "file": str(path),
                "line": 6,
                "column": 9,
                "severity": "error",
                "code": "tick.scenario",
                "message": "TaskDone needs a scenario: 'mdrlbt tick' runs logic-only trees",
                "hint": f"run it in its scenario with 'mdrlbt eval {path}'",
            }
        ],
    }


def test_tick_json_of_a_bad_file_prints_its_diagnostics(tmp_path: Path) -> None:
    path = _file(tmp_path, "root:\n  Sequense: {children: [AlwaysSuccess]}\n")
    result = runner.invoke(cli.app, ["tick", str(path), "--json"])
    assert result.exit_code == 2
    report = json.loads(result.stdout)
    assert report["ticks"] == []
    assert [(d["line"], d["column"], d["code"]) for d in report["diagnostics"]] == [
        (2, 3, "node.unknown_type")
    ]


COUNTED = (
    "root:\n  Sequence:\n    children:\n      - Script: {code: 'i := 0'}\n"
    "      - Repeat:\n          num_cycles: -1\n          child:\n            Sequence:\n"
    "              children:\n                - Script: {code: 'i += 1'}\n"
    "                - ScriptCondition: {code: 'i < 1000'}\n"
)


def test_repeat_forever_over_a_synchronous_child_runs_inside_one_tick(tmp_path: Path) -> None:
    path = _file(tmp_path, COUNTED)
    result = runner.invoke(cli.app, ["tick", str(path), "--ticks", "2"])
    assert result.exit_code == 0
    assert result.stdout.splitlines() == [
        "tick 1 (t=0.000 s): FAILURE",
        "tick 2 (t=0.100 s): FAILURE",
    ]
    assert result.stderr == (
        f"{path}:6:11: warning: Repeat num_cycles=-1 over a child that never returns RUNNING: "
        "after each SUCCESS it runs the child again within the same tick, so the tick does "
        "not return until the child returns FAILURE (as in BehaviorTree.CPP) (give num_cycles "
        "a count, or put a node that waits (Sleep, Delay) in the child)\n"
    )


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            "root:\n  Repeat:\n    num_cycles: -1\n    child: AlwaysSuccess\n",
            ["3:5: warning: Repeat num_cycles=-1 over a child that never returns RUNNING"],
        ),
        (
            '<root BTCPP_format="4"><BehaviorTree ID="main">'
            '<RetryUntilSuccessful num_attempts="-1"><AlwaysFailure/></RetryUntilSuccessful>'
            "</BehaviorTree></root>",
            [
                "1:70: warning: RetryUntilSuccessful num_attempts=-1 over a child that never "
                "returns RUNNING"
            ],
        ),
        ("root:\n  Repeat:\n    num_cycles: 3\n    child: AlwaysSuccess\n", []),
        ("root:\n  Repeat:\n    num_cycles: -1\n    child:\n      Sleep: {msec: 10}\n", []),
    ],
    ids=["repeat", "retry-xml", "counted", "waits"],
)
def test_validate_warns_about_loops_that_never_give_the_tick_back(
    tmp_path: Path, text: str, expected: list[str]
) -> None:
    path = tmp_path / ("t.xml" if text.startswith("<") else "t.yaml")
    path.write_text(text, encoding="utf-8")
    result = runner.invoke(cli.app, ["validate", str(path)])
    assert result.exit_code == 0
    lines = result.stdout.splitlines()
    assert lines[-1] == f"{path}: ok"
    assert [line.split(": after")[0].removeprefix(f"{path}:") for line in lines[:-1]] == expected
