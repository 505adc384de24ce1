"""Output paths of the light commands are checked before any work: exit 2, one reason."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from mdrlbt import cli, exit_codes
from mdrlbt.output_paths import OutputPathError, check_output_dir, check_output_file

COUNTER = Path(__file__).resolve().parents[2] / "trees" / "examples" / "counter.yaml"


def error_line(stderr: str) -> str:
    """The message inside typer's usage-error box."""
    inside = [line.strip("│ ").rstrip() for line in stderr.splitlines() if line.startswith("│")]
    return " ".join(inside)


@pytest.mark.parametrize(
    "args",
    [
        ["show", str(COUNTER), "--dot", "{missing}/t.dot"],
        ["schema", "-o", "{missing}/s.json"],
        ["convert", str(COUNTER), "--to", "xml", "-o", "{missing}/t.xml"],
    ],
)
def test_an_output_in_a_missing_folder_is_a_usage_error(tmp_path: Path, args: list[str]) -> None:
    missing = tmp_path / "gone"
    result = CliRunner().invoke(cli.app, [a.format(missing=missing) for a in args])
    assert (result.exit_code, result.stdout) == (exit_codes.INVALID, "")
    option = "--dot" if args[0] == "show" else "--output"
    name = Path(args[-1]).name
    assert error_line(result.stderr) == (
        f"Invalid value for {option}: {missing}/{name}: folder {missing} does not exist "
        "(create it first)"
    )


def test_output_checks_name_what_is_wrong(tmp_path: Path) -> None:
    file = tmp_path / "f.txt"
    file.write_text("x")
    cases = [
        (lambda: check_output_file(tmp_path, "--out"), f"--out {tmp_path}: is a directory "
         "(give a file name)"),
        (lambda: check_output_file(file / "x.png", "--out"), f"--out {file}/x.png: {file} is "
         "not a folder"),
        (lambda: check_output_dir(file, "--run-dir"), f"--run-dir {file}: is a file, not a "
         "folder"),
        (lambda: check_output_dir(file / "a" / "b", "--run-dir"), f"--run-dir {file}/a/b: "
         f"{file} is a file, not a folder"),
    ]  # fmt: skip
    for check, message in cases:
        with pytest.raises(OutputPathError) as raised:
            check()
        assert str(raised.value) == message
    check_output_dir(tmp_path / "new" / "run", "--run-dir")  # can be made: no error
    assert not (tmp_path / "new").exists()
