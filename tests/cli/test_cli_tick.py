"""`mdrlbt tick`: a manual clock moved --period-ms after each tick; runtime errors as
diagnostics at the node that raised them, exit code 2, no traceback."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mdrlbt import cli

runner = CliRunner()
TIMEOUT_TREE = "root:\n  Timeout:\n    msec: 250\n    child:\n      Sleep: {msec: 1000}\n"
SLEEP_TREE = "root:\n  Sleep: {msec: 300}\n"
UNSET_TREE = (
    "root:\n  Sequence:\n    children:\n      - AlwaysSuccess\n"
    "      - ScriptCondition: {code: 'missing == 1'}\n"
)


def tree_file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "t.yaml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("text", "options", "expected"),
    [
        (
            TIMEOUT_TREE,
            ["--ticks", "4"],
            [
                "tick 1 (t=0.000 s): RUNNING",
                "tick 2 (t=0.100 s): RUNNING",
                "tick 3 (t=0.200 s): RUNNING",
                "tick 4 (t=0.300 s): FAILURE",
            ],
        ),
        (
            SLEEP_TREE,
            ["--ticks", "3", "--period-ms", "150"],
            [
                "tick 1 (t=0.000 s): RUNNING",
                "tick 2 (t=0.150 s): RUNNING",
                "tick 3 (t=0.300 s): SUCCESS",
            ],
        ),
        (
            SLEEP_TREE,
            ["--ticks", "2", "--period-ms", "0"],
            ["tick 1 (t=0.000 s): RUNNING"] * 1 + ["tick 2 (t=0.000 s): RUNNING"],
        ),
    ],
)
def test_tick_runs_timers_on_the_manual_clock(
    tmp_path: Path, text: str, options: list[str], expected: list[str]
) -> None:
    result = runner.invoke(cli.app, ["tick", str(tree_file(tmp_path, text)), *options])
    assert (result.exit_code, result.stdout.splitlines()) == (0, expected)


def test_tick_json_lists_ticks_for_scripts(tmp_path: Path) -> None:
    path = tree_file(tmp_path, SLEEP_TREE)
    result = runner.invoke(cli.app, ["tick", str(path), "--ticks", "2", "--json"])
    assert json.loads(result.stdout) == {
        "ticks": [
            {"tick": 1, "time": 0.0, "status": "RUNNING"},
            {"tick": 2, "time": 0.1, "status": "RUNNING"},
        ],
        "diagnostics": [],
    }


def test_tick_runtime_error_is_a_diagnostic_at_the_raising_node(tmp_path: Path) -> None:
    path = tree_file(tmp_path, UNSET_TREE)
    result = runner.invoke(cli.app, ["tick", str(path), "--ticks", "2"])
    assert (result.exit_code, result.stdout) == (2, "")
    assert result.stderr == (
        f"{path}:5:9: error: tick 1 (t=0.000 s): ScriptCondition code: script reads"
        " 'missing', which has no value yet (the tree stopped here; fix the node or give the"
        " entry with --blackboard key=value)\n"
    )


def test_tick_runtime_error_in_json(tmp_path: Path) -> None:
    path = tree_file(tmp_path, UNSET_TREE)
    result = runner.invoke(cli.app, ["tick", str(path), "--json"])
    report = json.loads(result.stdout)
    assert result.exit_code == 2
    assert report["ticks"] == []
    assert [(d["line"], d["column"], d["code"]) for d in report["diagnostics"]] == [
        (5, 9, "tick.runtime")
    ]


def test_tick_error_inside_a_subtree_points_into_the_subtree(tmp_path: Path) -> None:
    text = (
        "root:\n  Sequence:\n    children:\n      - SubTree: {ID: Inner}\nsubtrees:\n"
        "  Inner:\n    Script: {code: 'y := missing + 1'}\n"
    )
    result = runner.invoke(cli.app, ["tick", str(tree_file(tmp_path, text))])
    assert result.exit_code == 2
    assert result.stderr.startswith(f"{tmp_path / 't.yaml'}:7:5: error: tick 1 (t=0.000 s): ")


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--ticks", "1000001"], "Invalid value for '--ticks': Input should be less than or "
         "equal to 1000000"),
        (["--period-ms", "inf"], "Invalid value for '--period-ms': Input should be less than "
         "or equal to 86400000"),
        (["--period-ms", "nan"], "Invalid value for '--period-ms': Input should be less than "
         "or equal to 86400000"),
    ],
    ids=["ticks", "infinite period", "nan period"],
)  # fmt: skip
def test_tick_counts_and_periods_out_of_range_are_usage_errors(
    tmp_path: Path, options: list[str], message: str
) -> None:
    result = runner.invoke(cli.app, ["tick", str(tree_file(tmp_path, SLEEP_TREE)), *options])
    assert (result.exit_code, result.stdout) == (2, "")
    inside = [line.strip("│ ").rstrip() for line in result.stderr.splitlines() if "│" in line]
    assert " ".join(inside) == message
