"""``mdrlbt trace`` and ``mdrlbt view`` on good and bad input: one line and exit code 2 for
a file that is not a recording, an episode it does not hold, a run without recordings, or
a trace that Groot2 would not open."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from mdrlbt import cli

EXAMPLES = Path(__file__).resolve().parents[2] / "trees" / "examples"
runner = CliRunner()


@pytest.fixture
def recording(tmp_path: Path) -> Path:
    out = tmp_path / "counter.mdrlrec"
    done = runner.invoke(
        cli.app, ["tick", str(EXAMPLES / "counter.yaml"), "--ticks", "3", "--record", str(out)]
    )
    assert done.exit_code == 0, done.output
    return out


def test_trace_and_view_write_their_files(recording: Path, tmp_path: Path) -> None:
    trace = runner.invoke(cli.app, ["trace", str(recording), "--out", str(tmp_path / "t.btlog")])
    assert trace.exit_code == 0
    assert trace.stdout.startswith(f"wrote {tmp_path / 't.btlog'}: episode 0, ")
    assert (tmp_path / "t.btlog").read_bytes().startswith(b"BTCPP4-FileLogger2\x01")
    view = runner.invoke(cli.app, ["view", str(recording), "--out", str(tmp_path / "v.html")])
    assert view.exit_code == 0
    page = (tmp_path / "v.html").read_text()
    assert page.startswith("<!DOCTYPE html>") and "<script src" not in page


def test_a_run_directory_gives_its_newest_recording(recording: Path, tmp_path: Path) -> None:
    run = tmp_path / "run"
    (run / "recordings").mkdir(parents=True)
    recording.rename(run / "recordings" / "eval-seed0.mdrlrec")
    done = runner.invoke(cli.app, ["view", str(run), "--out", str(tmp_path / "v.html")])
    assert done.exit_code == 0
    empty = tmp_path / "empty"
    empty.mkdir()
    refused = runner.invoke(cli.app, ["view", str(empty), "--out", str(tmp_path / "v.html")])
    assert refused.exit_code == 2
    assert refused.stderr == (
        f"mdrlbt view: {empty} holds no recording (recordings/*.mdrlrec); make one with "
        f"'mdrlbt eval {empty} --record 16'\n"
    )


def test_bad_input_is_one_line_and_exit_2(recording: Path, tmp_path: Path) -> None:
    text = tmp_path / "notes.mdrlrec"
    text.write_text("hello")
    out = str(tmp_path / "t.btlog")
    cases = [
        (["trace", str(text), "--out", out], f"mdrlbt trace: {text}: not a recording"),
        (
            ["trace", str(recording), "--episode", "7", "--out", out],
            f"mdrlbt trace: {recording}: episode 7 was not recorded (recorded: 0)",
        ),
        (
            ["view", str(tmp_path / "none.mdrlrec"), "--out", str(tmp_path / "v.html")],
            f"mdrlbt view: {tmp_path / 'none.mdrlrec'} does not exist",
        ),
    ]
    for args, first in cases:
        done = runner.invoke(cli.app, args)
        assert done.exit_code == 2, args
        assert done.stderr.startswith(first) and done.stderr.count("\n") == 1, done.stderr
    wrong_suffix = runner.invoke(cli.app, ["trace", str(recording), "--out", "t.log"])
    assert wrong_suffix.exit_code == 2
    assert "Groot2 opens only files ending in .btlog" in wrong_suffix.stderr
