"""Resuming (budget, tree, copies, metrics cut back), ``--checkpoint``, rendering a trained
run, output paths checked first, usage errors, Ctrl-C and exit codes."""

from __future__ import annotations

import contextlib
import csv
import json
import os
import re
import shutil
import signal
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest
import typer
from train_helpers import TREE, metric_steps, run_cli, summary_of

from mdrlbt.learning.checkpoints import checkpoint_path, read_checkpoint
from mdrlbt.training import train

# ---- resuming


def csv_steps(run: Path) -> list[int]:
    with (run / "metrics.csv").open(newline="") as rows:
        return [int(float(row["steps"])) for row in csv.DictReader(rows)]


def event_steps(run: Path) -> Counter[tuple[str, int]]:
    from tensorboard.backend.event_processing.event_file_loader import EventFileLoader

    found: Counter[tuple[str, int]] = Counter()
    for path in (run / "tensorboard").glob("events.out.tfevents.*"):
        for event in EventFileLoader(str(path)).Load():
            for value in event.summary.value:
                found[(value.tag, event.step)] += 1
    return found


def test_resume_after_a_kill_cuts_the_metrics_back_to_the_checkpoint(run: Path) -> None:
    checkpoint_path(run, 200).unlink()  # killed after the row at 200, before its checkpoint
    assert csv_steps(run) == [100, 200]
    result = train(None, 300, run, resume=True)
    assert result.steps == 300
    assert csv_steps(run) == [100, 200, 300]
    events = event_steps(run)
    assert sorted({step for _, step in events}) == [100, 200, 300]
    assert set(events.values()) == {1}  # no tag logged twice at one step


def test_resume_trains_towards_the_runs_own_budget(app: typer.Typer, tree: Path, run: Path) -> None:
    checkpoint_path(run, 200).unlink()  # the 200-step run was killed at 100
    code, out, err = run_cli(app, "train", "--resume", "--run-dir", run)
    assert code == 0, err
    assert summary_of(out)["steps"] == "200"


def test_resume_accepts_the_runs_own_copies_and_tree(
    app: typer.Typer, tree: Path, run: Path
) -> None:
    code, out, err = run_cli(
        app, "train", tree, "--resume", "--run-dir", run, "--envs", "2", "--steps", "300"
    )
    assert code == 0, err
    assert summary_of(out)["steps"] == "300"


RESUME_ERRORS = [
    (
        ["--envs", "8"],
        "mdrlbt train: --envs cannot change on --resume (the run keeps the --envs 2 it started "
        "with)",
    ),
    (
        ["--seed", "4"],
        "mdrlbt train: --seed cannot change on --resume (the run keeps the --seed 0 it started "
        "with)",
    ),
    (
        ["{changed}"],
        "mdrlbt train: {changed} differs from the run's copy {run}/tiny.yaml: a resumed run "
        "trains the tree it started with (leave out TREE to resume, or start a new run for the "
        "changed tree)",
    ),
    (
        ["--checkpoint", "150"],
        "mdrlbt train: --checkpoint 150: {run} has no checkpoint at step 150 (its steps: 100, 200)",
    ),
]


@pytest.mark.parametrize(("args", "message"), RESUME_ERRORS)
def test_resume_refuses_what_would_change_the_run(
    app: typer.Typer, run: Path, tmp_path: Path, args: list[str], message: str
) -> None:
    changed = tmp_path / "changed.yaml"
    changed.write_text(TREE.replace("num_epoch: 1", "num_epoch: 2"))
    args = [a.format(changed=changed) for a in args]
    code, out, err = run_cli(app, "train", "--resume", "--run-dir", run, "--steps", "300", *args)
    assert (code, out) == (2, "")
    assert err.splitlines() == [message.format(run=run, changed=changed)]
    assert csv_steps(run) == [100, 200]


def test_resume_from_a_chosen_checkpoint_keeps_the_later_ones_aside(
    app: typer.Typer, run: Path
) -> None:
    code, out, err = run_cli(
        app, "train", "--resume", "--run-dir", run, "--checkpoint", "100", "--steps", "300"
    )
    assert code == 0, err
    moved = run / "checkpoints" / "superseded" / "step_000000000200.pt"
    assert err.splitlines()[0] == f"mdrlbt train: resume: later checkpoint moved to {moved}"
    assert moved.is_file()
    assert summary_of(out)["steps"] == "300"
    assert csv_steps(run) == [100, 200, 300]  # the new 200, not the old one twice
    assert metric_steps(run) == [100, 200, 300]


# ---- --checkpoint for eval and render; a damaged checkpoint names it


def test_eval_of_a_damaged_latest_checkpoint_names_the_option(app: typer.Typer, run: Path) -> None:
    latest = checkpoint_path(run, 200)
    latest.write_bytes(b"damaged")
    code, _, err = run_cli(app, "eval", run, "--episodes", "2", "--envs", "2")
    assert code == 2
    assert err.splitlines() == [
        f"mdrlbt eval: checkpoint {latest}: is damaged or not an mdrlbt checkpoint (choose an "
        "earlier one with --checkpoint STEP)"
    ]
    for target in ([run, "--checkpoint", "100"], [checkpoint_path(run, 100)]):
        code, out, err = run_cli(app, "eval", *target, "--episodes", "2", "--envs", "2", "--json")
        assert code == 0, err
        assert json.loads(out)["episodes"] == 2


CHECKPOINT_ERRORS = [
    (
        ["{run}", "--checkpoint", "7"],
        "mdrlbt eval: --checkpoint 7: {run} has no checkpoint at step 7 (its steps: 100, 200)",
    ),
    (
        ["{run}", "--checkpoint", "{run}/gone.pt"],
        "mdrlbt eval: --checkpoint {run}/gone.pt: no such file (give a step of the run or a .pt "
        "file)",
    ),
    (
        ["{tree}", "--checkpoint", "100"],
        "mdrlbt eval: --checkpoint needs a run directory, and {tree} is not one",
    ),
    (
        ["{loose}"],
        "mdrlbt eval: {loose} is a checkpoint outside its run directory; give the run it "
        "belongs to: mdrlbt eval RUN --checkpoint {loose}",
    ),
]


@pytest.mark.parametrize(("args", "message"), CHECKPOINT_ERRORS)
def test_checkpoints_that_cannot_be_chosen_exit_2(
    app: typer.Typer, tree: Path, run: Path, tmp_path: Path, args: list[str], message: str
) -> None:
    loose = tmp_path / "loose.pt"
    shutil.copyfile(checkpoint_path(run, 100), loose)
    names = {"run": run, "tree": tree, "loose": loose}
    code, out, err = run_cli(app, "eval", *[a.format(**names) for a in args], "--episodes", "2")
    assert (code, out) == (2, "")
    assert err.splitlines() == [message.format(**names)]


RENDER_TREE = TREE.replace("target: victim}", "target: victim, max_steps: 4}")
"""Each episode of the tiny tree ends after a few steps (its first node gives up)."""


def test_a_trained_run_renders(app: typer.Typer, tmp_path: Path) -> None:
    from PIL import Image

    tree = tmp_path / "tiny.yaml"
    tree.write_text(RENDER_TREE)
    run = tmp_path / "run"
    code, _, err = run_cli(app, "train", tree, "--run-dir", run, "--steps", "2000", "--envs", "4")
    assert code == 0, err
    for target in ([run], [run, "--checkpoint", "2000"]):
        out = tmp_path / "episode.gif"
        code, stdout, err = run_cli(app, "render", *target, "--out", out, "--seed", "1")
        assert code == 0, err
        frames = int(stdout.split(": ")[1].split(" frames")[0])
        with Image.open(out) as image:
            assert (image.format, image.n_frames) == ("GIF", frames)
        assert 2 <= frames <= 12


def test_render_help_names_tree_or_run(app: typer.Typer) -> None:
    code, out, _ = run_cli(app, "render", "--help")
    assert code == 0
    usage = next(line for line in out.splitlines() if "Usage:" in line)
    assert re.fullmatch(r" Usage: root render \[OPTIONS\] \W?TREE_OR_RUN\W? *", usage), usage


# ---- output paths are checked before the work


def test_output_paths_that_cannot_be_written_exit_2_first(
    app: typer.Typer, tree: Path, run: Path, tmp_path: Path
) -> None:
    missing = tmp_path / "no" / "such"
    cases = [
        (
            ["eval", run, "--episodes", "100000", "--plot", missing / "p.png"],
            f"mdrlbt eval: --plot: folder {missing} does not exist",
        ),
        (
            ["render", run, "--out", tmp_path],
            f"mdrlbt render: --out: {tmp_path} is a directory; give a file name",
        ),
        (
            ["eval", run, "--episodes", "100000", "--plot", tmp_path / "p.txt"],
            f"mdrlbt eval: --plot: {tmp_path}/p.txt names no format to write; end it in .png, "
            ".svg or .pdf",
        ),
        (
            ["plot", run, "--out", missing / "c.png"],
            f"mdrlbt plot: --out: folder {missing} does not exist",
        ),
        (
            ["train", tree, "--run-dir", tree / "run", "--steps", "50"],
            f"mdrlbt train: --run-dir: {tree} is a file, not a folder",
        ),
        (
            ["train", tree, "--run-dir", tree, "--steps", "50"],
            f"mdrlbt train: --run-dir: {tree} is a file, not a folder",
        ),
    ]
    for args, message in cases:
        code, out, err = run_cli(app, *args)
        assert (code, out, err.splitlines()) == (2, "", [message])


# ---- usage errors and exit codes


SEEDS = [
    ("-1", "Invalid value for '--seed': Input should be greater than or equal to 0"),
    ("4294967296", "Invalid value for '--seed': Input should be less than or equal to 4294967295"),
]


@pytest.mark.parametrize("command", ["train", "eval", "render"])
@pytest.mark.parametrize(("seed", "message"), SEEDS)
def test_a_seed_out_of_range_is_a_usage_error(
    app: typer.Typer, tree: Path, run: Path, command: str, seed: str, message: str
) -> None:
    target = [tree, "--run-dir", run / "new"] if command == "train" else [run]
    code, out, err = run_cli(app, command, *target, "--seed", seed)
    assert (code, out) == (2, "")
    inside = [line.strip("│ ").rstrip() for line in err.splitlines() if line.startswith("│")]
    assert inside == [message]
    assert not (run / "new").exists()


@pytest.mark.parametrize("command", ["train", "eval"])
def test_more_copies_than_a_command_steps_is_a_usage_error(
    app: typer.Typer, tree: Path, run: Path, command: str
) -> None:
    target = [tree, "--run-dir", run / "new"] if command == "train" else [run]
    code, out, err = run_cli(app, command, *target, "--envs", "65537")
    assert (code, out) == (2, "")
    inside = [line.strip("│ ").rstrip() for line in err.splitlines() if line.startswith("│")]
    assert inside == ["Invalid value for '--envs': Input should be less than or equal to 65536"]
    assert not (run / "new").exists()


BUDGET_TREE = TREE.replace("# no max_steps: the brain follows --steps", "max_steps: 100")


def test_steps_beyond_a_brains_max_steps_warn_at_start_up(app: typer.Typer, tmp_path: Path) -> None:
    tree = tmp_path / "tiny.yaml"
    tree.write_text(BUDGET_TREE)
    code, _, err = run_cli(app, "train", tree, "--run-dir", tmp_path / "a", "--steps", "150")
    assert code == 0, err
    assert err.splitlines()[0] == (
        "mdrlbt train: warning: brain 'navigator' sets max_steps 100 but --steps is 150: its "
        "learning rate, clip range and entropy bonus decay linearly to their floors at step 100 "
        "and stay there for the last 50 steps; with the learning rate at its floor (1e-10) it "
        "learns nothing then (remove max_steps from the brain to follow --steps, or set it to "
        "150)"
    )
    code, _, err = run_cli(app, "train", tree, "--run-dir", tmp_path / "b", "--steps", "40")
    assert code == 0, err
    assert err.splitlines()[0] == (
        "mdrlbt train: warning: brain 'navigator' sets max_steps 100 but --steps is 40: its "
        "learning rate, clip range and entropy bonus decay linearly until step 100, so "
        "training ends 40% of the way down (remove max_steps from the brain to follow --steps, "
        "or set it to 40)"
    )


def test_a_brain_without_max_steps_follows_steps(tree: Path, tmp_path: Path) -> None:
    lines: list[str] = []
    train(tree, 60, tmp_path / "run", n_envs=2, notice=lines.append)
    config = json.loads((tmp_path / "run" / "config.json").read_text())
    assert config["brains"]["navigator"]["settings"]["max_steps"] == 60
    assert config["steps"] == 60
    assert lines == []


def test_ctrl_c_writes_the_checkpoint_and_exits_130(tree: Path, tmp_path: Path) -> None:
    """A real SIGINT to ``mdrlbt train`` in its own process, once it logs its first row."""
    run = tmp_path / "run"
    root = Path(__file__).resolve().parents[2]
    command = [sys.executable, "-m", "mdrlbt.cli", "train", str(tree), "--run-dir", str(run)]
    command += ["--steps", "100000000", "--envs", "2"]
    env = {**os.environ, "PYTHONPATH": str(root), "OMP_NUM_THREADS": "1"}
    process = subprocess.Popen(
        command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        while process.poll() is None and len(metric_steps_or_none(run)) < 1:
            with contextlib.suppress(subprocess.TimeoutExpired):
                process.wait(0.2)
        process.send_signal(signal.SIGINT)
        out, err = process.communicate(timeout=300)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 130, err
    lines = out.splitlines()
    found = summary_of_interrupted(lines[0])
    assert lines[1] == f"continue it with: mdrlbt train --resume --run-dir {run}"
    assert Path(found["checkpoint"]) == checkpoint_path(run, int(found["steps"]))
    assert read_checkpoint(Path(found["checkpoint"]))["format"] == "mdrlbt-checkpoint/1"


def metric_steps_or_none(run: Path) -> list[int]:
    try:
        return metric_steps(run)
    except (FileNotFoundError, KeyError, ValueError):
        return []


def summary_of_interrupted(line: str) -> re.Match[str]:
    found = re.fullmatch(
        r"(?P<run>\S+): (?P<steps>\d+) steps, \d+ episodes, last score (-?\d+\.\d|—) "
        r"\(interrupted\); checkpoint (?P<checkpoint>\S+)",
        line,
    )
    assert found is not None, line
    return found


def test_ctrl_c_outside_a_command_loop_exits_130(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from mdrlbt import cli
    from mdrlbt.cli import program

    def interrupted(**_: object) -> None:  # Ctrl-C before a command runs
        raise KeyboardInterrupt

    monkeypatch.setattr(program, "app", interrupted)
    with pytest.raises(SystemExit) as stopped:
        cli.main(["validate", "x.yaml"])
    assert stopped.value.code == 130
    assert capsys.readouterr().err.splitlines() == ["mdrlbt: interrupted"]
