"""One training per run directory: while a process trains a run, a second ``train`` of it
(resumed, forced or new) is refused before it changes anything; the lock goes with the
process, however it ends."""

from __future__ import annotations

import errno
import fcntl
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import typer
from train_helpers import run_cli

from mdrlbt.learning.checkpoints import saved_steps
from mdrlbt.training.run_dir import RunDirError, training_lock

ROOT = Path(__file__).resolve().parents[2]


def start_training(run: Path, *args: str | Path) -> subprocess.Popen[str]:
    """``mdrlbt train ARGS --run-dir RUN`` in its own process, once it wrote a checkpoint of
    its own (and so holds the run's lock)."""
    command = [sys.executable, "-m", "mdrlbt.cli", "train", *map(str, args), "--run-dir",
               str(run), "--steps", "100000000"]  # fmt: skip
    env = {**os.environ, "PYTHONPATH": str(ROOT), "OMP_NUM_THREADS": "1"}
    before = max(saved_steps(run), default=0)
    process = subprocess.Popen(
        command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    deadline = time.monotonic() + 300
    while max(saved_steps(run), default=0) <= before:
        if process.poll() is not None or time.monotonic() > deadline:
            process.kill()
            raise AssertionError(f"no checkpoint: {process.communicate()}")
        time.sleep(0.05)
    return process


def snapshot(run: Path) -> dict[str, bytes]:
    return {
        str(path.relative_to(run)): path.read_bytes()
        for path in sorted(run.rglob("*"))
        if path.is_file() and path.name not in ("metrics.csv",) and "tensorboard" not in path.parts
    }


def test_a_second_training_of_a_run_in_use_is_refused_and_changes_nothing(
    app: typer.Typer, tree: Path, tmp_path: Path
) -> None:
    run = tmp_path / "run"
    first = start_training(run, tree, "--envs", "2")
    try:
        before = snapshot(run)
        in_use = (
            f"mdrlbt train: {run} is in use: another training writes it (process "
            f"{first.pid}); wait for it to end or stop it, then run this again"
        )
        for more in (["--resume"], ["--force", "--steps", "50"]):
            code, out, err = run_cli(app, "train", tree, "--run-dir", run, *more)
            assert (code, out, err.splitlines()) == (2, "", [in_use]), more
        after = snapshot(run)
        # the first training went on writing checkpoints; nothing it wrote was changed
        assert {name: after[name] for name in before} == before
        assert (run / "config.json").read_bytes() == before["config.json"]
    finally:
        first.kill()  # SIGKILL: no clean-up of any kind
        first.communicate(timeout=60)
    code, out, err = run_cli(app, "train", "--resume", "--run-dir", run, "--steps", "1")
    assert code == 2  # the lock went with the killed process: the run is free again
    assert "is in use" not in err and "has already trained" in err


def test_a_finished_training_leaves_its_run_free(
    app: typer.Typer, tree: Path, tmp_path: Path
) -> None:
    run = tmp_path / "run"
    code, _, err = run_cli(app, "train", tree, "--run-dir", run, "--steps", "60", "--envs", "2")
    assert code == 0, err
    code, _, err = run_cli(app, "train", "--resume", "--run-dir", run, "--steps", "120")
    assert code == 0, err
    code, _, err = run_cli(app, "train", tree, "--run-dir", run, "--force", "--steps", "60")
    assert code == 0, err
    assert sorted(p.name for p in run.iterdir()) == [
        ".lock", "checkpoints", "config.json", "metrics.csv", "tensorboard", "tiny.yaml"
    ]  # fmt: skip


def test_ctrl_c_of_the_first_frees_the_run_for_the_second(tree: Path, tmp_path: Path) -> None:
    run = tmp_path / "run"
    first = start_training(run, tree, "--envs", "2")
    first.send_signal(signal.SIGINT)
    _, err = first.communicate(timeout=300)
    assert first.returncode == 130, err
    second = start_training(run, "--resume")
    second.send_signal(signal.SIGINT)
    _, err = second.communicate(timeout=300)
    assert second.returncode == 130, err


def test_the_lock_is_held_by_one_holder_at_a_time(tmp_path: Path) -> None:
    run = tmp_path / "run"
    with training_lock(run):
        with pytest.raises(RunDirError) as refused, training_lock(run):
            pass
        assert str(refused.value) == (
            f"{run} is in use: another training writes it (process {os.getpid()}); wait for it "
            "to end or stop it, then run this again"
        )
    with training_lock(run):  # released with the block
        pass


def test_a_file_system_without_locks_trains_unguarded(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def no_locks(*args: object) -> None:
        raise OSError(errno.ENOLCK, "No locks available")

    monkeypatch.setattr(fcntl, "flock", no_locks)
    entered = []
    with training_lock(tmp_path / "run"):
        entered.append(True)
    assert entered == [True]
