"""The command line: exit codes, exact output lines, JSON shape, one-line errors."""

from __future__ import annotations

import errno
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mdrlbt import cli
from mdrlbt.cli import tree_commands
from mdrlbt.compiler.tree_nodes_model import declared_models
from mdrlbt.dsl.convert import write_document
from mdrlbt.dsl.loader import load_document
from mdrlbt.node_kinds import default_registry

EXAMPLES = Path(__file__).resolve().parents[2] / "trees" / "examples"
runner = CliRunner()
BAD_YAML = "nmae: x\nroot:\n  Sequence: {children: A}\n"


def bad_file(tmp_path: Path) -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text(BAD_YAML, encoding="utf-8")
    return path


def test_importing_the_cli_loads_neither_torch_nor_mujoco() -> None:
    code = (
        "import sys, mdrlbt.cli; "
        "print(sorted(m for m in ('torch', 'mujoco', 'gymnasium') if m in sys.modules))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"


def test_validate_good_files_exits_0() -> None:
    files = [str(EXAMPLES / "counter.yaml"), str(EXAMPLES / "retry_standard.xml")]
    result = runner.invoke(cli.app, ["validate", *files])
    assert result.exit_code == 0
    assert result.stdout.splitlines() == [f"{f}: ok" for f in files]


def test_validate_bad_file_prints_every_diagnostic_and_exits_2(tmp_path: Path) -> None:
    path = bad_file(tmp_path)
    result = runner.invoke(cli.app, ["validate", str(path)])
    assert result.exit_code == 2
    assert result.stdout.splitlines() == [
        f"{path}:1:1: error: unknown key 'nmae' (did you mean 'name'? valid: mdrlbt, name,"
        " scenario, main_tree, brains, node_models, root, subtrees)",
        f"{path}:3:24: error: 'children' must be a list of nodes, not 'A' (write children:"
        " [A, B] or one '- Node' per line)",
    ]


def test_validate_json_lists_diagnostics_for_editors(tmp_path: Path) -> None:
    path = bad_file(tmp_path)
    result = runner.invoke(cli.app, ["validate", "--format", "json", str(path)])
    assert result.exit_code == 2
    found = json.loads(result.stdout)
    assert found[0] == {
        "file": str(path),
        "line": 1,
        "column": 1,
        "severity": "error",
        "code": "yaml.unknown_key",
        "message": "unknown key 'nmae'",
        "hint": "did you mean 'name'? valid: mdrlbt, name, scenario, main_tree, brains,"
        " node_models, root, subtrees",
    }
    assert [sorted(d) for d in found] == [sorted(found[0])] * 2


def test_validate_runs_the_compiler_checks(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text("root:\n  Sequense: {children: [AlwaysSuccess]}\n", encoding="utf-8")
    result = runner.invoke(cli.app, ["validate", str(path)])
    assert result.exit_code == 2
    assert result.stdout.startswith(f"{path}:2:3: error: ")


@pytest.mark.parametrize("fmt", ["yaml", "xml"])
def test_convert_prints_the_converted_document(fmt: str) -> None:
    source = EXAMPLES / "option_sac.yaml"
    result = runner.invoke(cli.app, ["convert", str(source), "--to", fmt])
    assert result.exit_code == 0
    doc = load_document(str(source))
    models = declared_models(doc, default_registry()) if fmt == "xml" else None
    assert result.stdout == write_document(doc, fmt, models=models)


def test_convert_takes_the_format_from_the_output_name(tmp_path: Path) -> None:
    out = tmp_path / "main.yaml"
    source = EXAMPLES / "multi_file" / "main.xml"
    result = runner.invoke(cli.app, ["convert", str(source), "-o", str(out)])
    assert result.exit_code == 0
    assert out.read_text(encoding="utf-8") == write_document(load_document(str(source)), "yaml")


def test_convert_without_a_target_format_is_a_usage_error() -> None:
    result = runner.invoke(cli.app, ["convert", str(EXAMPLES / "counter.yaml")])
    assert result.exit_code == 2


def test_convert_of_a_bad_file_prints_diagnostics_and_exits_2(tmp_path: Path) -> None:
    path = bad_file(tmp_path)
    result = runner.invoke(cli.app, ["convert", str(path), "--to", "xml"])
    assert result.exit_code == 2
    assert result.stderr.splitlines()[0].startswith(f"{path}:1:1: error: unknown key 'nmae'")


def test_schema_writes_a_draft_2020_12_schema(tmp_path: Path) -> None:
    out = tmp_path / "schema.json"
    result = runner.invoke(cli.app, ["schema", "-o", str(out)])
    assert result.exit_code == 0
    schema = json.loads(out.read_text(encoding="utf-8"))
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert "kind_LearningSequence" in schema["$defs"]


def test_tick_prints_the_root_status_per_tick() -> None:
    result = runner.invoke(cli.app, ["tick", str(EXAMPLES / "counter.yaml"), "--ticks", "3"])
    assert result.exit_code == 0
    assert result.stdout.splitlines() == [
        "tick 1 (t=0.000 s): SUCCESS",
        "tick 2 (t=0.100 s): SUCCESS",
        "tick 3 (t=0.200 s): SUCCESS",
    ]


def test_tick_blackboard_entries_reach_the_tree(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text("root:\n  ScriptCondition: {code: 'ready == true'}\n", encoding="utf-8")
    passed = runner.invoke(cli.app, ["tick", str(path), "-b", "ready=true"])
    failed = runner.invoke(cli.app, ["tick", str(path), "-b", "ready=false"])
    assert (passed.stdout, failed.stdout) == (
        "tick 1 (t=0.000 s): SUCCESS\n",
        "tick 1 (t=0.000 s): FAILURE\n",
    )


def test_show_draws_the_tree_and_writes_dot(tmp_path: Path) -> None:
    dot = tmp_path / "tree.dot"
    source = EXAMPLES / "option_sac.yaml"
    result = runner.invoke(cli.app, ["show", str(source), "--dot", str(dot)])
    print(result.stdout)
    assert result.exit_code == 0
    assert "LearningSequence brain=planner  [learning]" in result.stdout
    assert 'Learn "save_victim"' in result.stdout
    text = dot.read_text(encoding="utf-8")
    assert text.startswith("digraph tree {")
    assert 'n1 [label="Learn\\nsave_victim\\nbrain=navigator", style=filled' in text


def test_unexpected_error_is_one_line_without_debug(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def broken(path: str) -> list[object]:
        raise RuntimeError("disk on fire\nsecond line")

    monkeypatch.setattr(tree_commands, "_file_diagnostics", broken)
    with pytest.raises(SystemExit) as stopped:
        cli.main(["validate", "x.yaml"])
    assert stopped.value.code == 1
    assert capsys.readouterr().err.splitlines() == [
        "mdrlbt: error: RuntimeError: disk on fire",
        "(run with --debug to see the traceback)",
    ]
    with pytest.raises(RuntimeError, match="^disk on fire\nsecond line$"):
        cli.main(["--debug", "validate", "x.yaml"])


def test_a_file_the_system_refuses_is_named_with_the_reason(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def full(path: str) -> list[object]:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), "runs/x/metrics.csv")

    monkeypatch.setattr(tree_commands, "_file_diagnostics", full)
    with pytest.raises(SystemExit) as stopped:
        cli.main(["validate", "x.yaml"])
    assert stopped.value.code == 1
    assert capsys.readouterr().err.splitlines() == [
        "mdrlbt: error: runs/x/metrics.csv: No space left on device",
        "(run with --debug to see the traceback)",
    ]


def test_console_script_reports_a_bad_file_without_traceback(tmp_path: Path) -> None:
    path = tmp_path / "deep.xml"
    path.write_text('<root BTCPP_format="4">' + "<a>" * 10_000 + "</a>" * 10_000 + "</root>")
    done = subprocess.run(
        [sys.executable, "-m", "mdrlbt.cli", "validate", str(path)],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 2
    assert done.stderr == ""
    assert done.stdout == (
        f"{path}:1:321: error: elements nested deeper than 100 levels (flatten the tree with"
        " <SubTree>)\n"
    )
