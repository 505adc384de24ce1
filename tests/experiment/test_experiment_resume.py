"""An interrupted ``mdrlbt experiment`` goes on inside the (row, seed) it stopped in, from
that run's last checkpoint; finished seeds are kept and nothing is trained twice: Ctrl-C
(SIGINT) and ``kill -9`` (SIGKILL) of a real ``mdrlbt experiment`` process."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from mdrlbt.experiment import load_table
from mdrlbt.experiment.plan import RunOptions
from mdrlbt.experiment.runner import run_experiment
from mdrlbt.testing import small_tree

TINY_TREE = small_tree(max_steps=40)
TABLE = """\
mdrlbt_experiment: 1
name: Resumed table
defaults: {{episodes: 4, n_envs: 2, eval_envs: 2, seeds: {seeds}, eval_seed: 4,
            checkpoint_every: 500}}
rows:
  - {{id: tiny_ppo, experiment: 1, model: BT_ppo, tree: tiny.yaml, steps: 4000}}
"""
CLI = "import sys; from mdrlbt.cli import main; main(sys.argv[1:])"


pytestmark = pytest.mark.usefixtures("one_torch_thread")


def write_table(folder: Path, seeds: str) -> Path:
    (folder / "tiny.yaml").write_text(TINY_TREE)
    path = folder / "table.yaml"
    path.write_text(TABLE.format(seeds=seeds))
    return path


def start(table: Path, out: Path) -> subprocess.Popen:
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    command = [sys.executable, "-c", CLI, "experiment", str(table), "--out", str(out)]
    return subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )


def checkpoints(run_dir: Path) -> list[int]:
    return sorted(int(p.stem.removeprefix("step_")) for p in run_dir.glob("checkpoints/step_*.pt"))


def wait_for_checkpoint(process: subprocess.Popen, run_dir: Path) -> None:
    deadline = time.monotonic() + 300
    while not checkpoints(run_dir):
        if process.poll() is not None:
            pytest.fail(f"finished before its first checkpoint: {process.communicate()}")
        if time.monotonic() > deadline:
            process.kill()
            pytest.fail("no checkpoint within 300 s")
        time.sleep(0.01)


def started(tmp_path: Path, seeds: str, seed: int) -> tuple[Path, Path, Path, subprocess.Popen]:
    """The table with ``seeds`` running in its own process, once the run of ``seed`` wrote a
    checkpoint: the table, the output folder, that run's directory and the process."""
    table, out = write_table(tmp_path, seeds), tmp_path / "out"
    run_dir = out / "runs" / "tiny_ppo" / f"seed_{seed}"
    process = start(table, out)
    wait_for_checkpoint(process, run_dir)
    return table, out, run_dir, process


def run(table: Path, out: Path) -> tuple[list[tuple[str, int, str]], list[str]]:
    lines: list[str] = []
    outcomes = run_experiment(load_table(table), RunOptions(out), lines.append)
    return [(o.row, o.seed, o.status) for o in outcomes], lines


def result(out: Path, seed: int) -> dict:
    return json.loads((out / "results" / "tiny_ppo" / f"seed_{seed}.json").read_text())


def episodes(out: Path, seed: int) -> dict[str, np.ndarray]:
    with np.load(out / "results" / "tiny_ppo" / f"seed_{seed}.npz") as data:
        return {key: data[key] for key in data.files}


def test_ctrl_c_stops_with_a_checkpoint_and_the_rerun_resumes_there(tmp_path: Path) -> None:
    table, out, run_dir, process = started(tmp_path, "[3]", 3)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=300)
    assert process.returncode == 130
    stopped = checkpoints(run_dir)[-1]
    assert 0 < stopped < 4000
    assert (
        f"tiny_ppo seed 3 interrupted at {stopped} steps (checkpoint written); run the same "
        "command again to resume"
    ) in stderr
    outcomes, lines = run(table, out)
    assert outcomes == [("tiny_ppo", 3, "done")]
    assert f"tiny_ppo seed 3: resuming at {stopped} (4000 steps)" in lines
    assert result(out, 3)["trained_steps"] == 4000
    assert checkpoints(run_dir)[-1] == 4000


def test_kill_9_resumes_inside_the_seed_keeps_the_finished_one_and_matches_a_whole_run(
    tmp_path: Path,
) -> None:
    table, out, second, process = started(tmp_path, "[3, 5]", 5)  # seed 3 is finished
    process.kill()
    process.communicate(timeout=60)
    first_result = (out / "results" / "tiny_ppo" / "seed_3.json").read_bytes()
    last = checkpoints(second)[-1]
    assert 0 < last < 4000 and not (out / "results" / "tiny_ppo" / "seed_5.json").exists()
    outcomes, lines = run(table, out)
    assert outcomes == [("tiny_ppo", 3, "kept"), ("tiny_ppo", 5, "done")]
    assert f"tiny_ppo seed 5: resuming at {last} (4000 steps)" in lines
    assert (out / "results" / "tiny_ppo" / "seed_3.json").read_bytes() == first_result
    # the resumed seed is the seed trained without a break: no step trained twice or lost
    whole = tmp_path / "whole"
    assert run(table, whole)[0] == [("tiny_ppo", 3, "done"), ("tiny_ppo", 5, "done")]
    for seed in (3, 5):
        assert result(out, seed)["trained_steps"] == result(whole, seed)["trained_steps"] == 4000
        resumed, uninterrupted = episodes(out, seed), episodes(whole, seed)
        assert resumed.keys() == uninterrupted.keys()
        for key in resumed:
            np.testing.assert_array_equal(resumed[key], uninterrupted[key])


def test_a_second_run_of_the_same_table_leaves_the_unit_in_training_alone(
    tmp_path: Path,
) -> None:
    table, out, run_dir, process = started(tmp_path, "[3]", 3)
    try:
        config = (run_dir / "config.json").read_bytes()
        outcomes, lines = run(table, out)
        assert outcomes == [("tiny_ppo", 3, "failed")]
        in_use = (
            f"tiny_ppo seed 3: failed: {run_dir} is in use: another training "
            f"writes it (process {process.pid}); wait for it to end or stop it, then run this "
            "again"
        )
        assert in_use in lines
        assert (run_dir / "config.json").read_bytes() == config
        assert not (out / "results" / "tiny_ppo" / "seed_3.json").exists()
    finally:
        process.kill()
        process.communicate(timeout=60)
