"""``mdrlbt experiment --ray``: a two-row table (a tiny PPO row and a frozen row started
from it) run as tasks of a real Ray head gives the local run's results, and is kept on a
second run."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from mdrlbt.cluster.experiment_tasks import run_experiment_on_ray
from mdrlbt.experiment import load_table
from mdrlbt.experiment.plan import RunOptions
from mdrlbt.experiment.runner import run_experiment
from mdrlbt.testing import small_tree

TINY_TREE = small_tree(max_steps=30)
FROZEN_TREE = small_tree(max_steps=30, extra_settings=("frozen: true",))
TABLE = """\
mdrlbt_experiment: 1
name: Tiny table
defaults: {episodes: 6, n_envs: 2, eval_envs: 3, seeds: [3, 5], eval_seed: 4}
rows:
  - {id: tiny_ppo, experiment: 1, model: BT_ppo, tree: tiny.yaml, steps: 600,
     paper: {score: 96.5513, time: 9.5955, steps: 1.0e7}}
  - {id: copied, experiment: 1, model: Option_pre, tree: frozen.yaml,
     init_from: {navigator: tiny_ppo}}
claims: []
"""
UNITS = [("tiny_ppo", 3), ("tiny_ppo", 5), ("copied", 3), ("copied", 5)]
WALL_CLOCK = ("train_seconds", "eval_seconds")


pytestmark = pytest.mark.usefixtures("one_torch_thread")


def write_table(folder: Path) -> Path:
    (folder / "tiny.yaml").write_text(TINY_TREE)
    (folder / "frozen.yaml").write_text(FROZEN_TREE)
    (folder / "table.yaml").write_text(TABLE)
    return folder / "table.yaml"


def stored(out: Path, row: str, seed: int) -> dict:
    """A unit's result without its wall-clock times, its paths relative to ``out``."""
    text = (out / "results" / row / f"seed_{seed}.json").read_text()
    result = json.loads(text.replace(str(out), "OUT"))
    return {key: value for key, value in result.items() if key not in WALL_CLOCK}


def test_a_table_on_ray_gives_the_local_results(ray_driver, tmp_path: Path) -> None:
    table = write_table(tmp_path)
    local_out, ray_out = tmp_path / "local", tmp_path / "on_ray"
    local = run_experiment(load_table(table), RunOptions(local_out), lambda line: None)
    lines: list[str] = []
    on_ray = run_experiment_on_ray(ray_driver, load_table(table), RunOptions(ray_out), lines.append)
    assert (
        [(o.row, o.seed, o.status) for o in on_ray]
        == [(o.row, o.seed, o.status) for o in local]
        == [(*unit, "done") for unit in UNITS]
    )
    for row, seed in UNITS:
        assert stored(ray_out, row, seed) == stored(local_out, row, seed)
        name = f"seed_{seed}.npz"
        with (
            np.load(ray_out / "results" / row / name) as got,
            np.load(local_out / "results" / row / name) as expected,
        ):
            assert sorted(got) == sorted(expected)
            for key in expected:
                np.testing.assert_array_equal(got[key], expected[key], key)
    assert stored(ray_out, "copied", 3)["trained_steps"] == 0
    again = run_experiment_on_ray(ray_driver, load_table(table), RunOptions(ray_out), lines.append)
    assert [o.status for o in again] == ["kept"] * 4


def test_no_cluster_is_one_line(tmp_path: Path) -> None:
    import subprocess
    import sys

    table = write_table(tmp_path)
    done = subprocess.run(
        [sys.executable, "-m", "mdrlbt.cli", "experiment", str(table), "--out",
         str(tmp_path / "out"), "--ray", "127.0.0.1:1"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert (done.returncode, done.stderr.strip()) == (
        2,
        "mdrlbt experiment: no Ray cluster answers at 127.0.0.1:1 (connection refused); "
        "start one with 'ray start --head --port 1' or give its address",
    )


ONE_ROW = """\
mdrlbt_experiment: 1
name: One row
defaults: {episodes: 2, n_envs: 2, eval_envs: 2, seeds: [3], eval_seed: 4,
           checkpoint_every: 400}
rows:
  - {id: tiny_ppo, experiment: 1, model: BT_ppo, tree: tiny.yaml, steps: 6000,
     paper: {score: 96.5513, time: 9.5955, steps: 1.0e7}}
claims: []
"""


def test_a_unit_whose_worker_died_resumes_from_its_checkpoint(
    ray_head, ray_driver, tmp_path: Path
) -> None:
    import os
    import signal
    import threading
    import time

    write_table(tmp_path)
    table = tmp_path / "one_row.yaml"
    table.write_text(ONE_ROW)
    out = tmp_path / "out"
    checkpoints = out / "runs" / "tiny_ppo" / "seed_3" / "checkpoints"
    outcomes: list = []
    run = threading.Thread(
        target=lambda: outcomes.extend(
            run_experiment_on_ray(ray_driver, load_table(table), RunOptions(out), print)
        )
    )
    run.start()
    deadline = time.monotonic() + 300
    while not list(checkpoints.glob("step_*.pt")) and time.monotonic() < deadline:
        time.sleep(0.05)
    first = min(checkpoints.glob("step_*.pt"))
    written = first.read_bytes()
    workers = ray_head.workers_running("run_unit")
    assert len(workers) == 1
    os.kill(workers[0], signal.SIGKILL)
    run.join(timeout=600)
    assert [(o.row, o.status) for o in outcomes] == [("tiny_ppo", "done")]
    assert first.read_bytes() == written  # resumed from it, not trained afresh
    assert stored(out, "tiny_ppo", 3)["trained_steps"] >= 6000


def test_the_command_writes_the_table_as_the_local_one(ray_head, tmp_path: Path) -> None:
    import csv
    import subprocess
    import sys

    table = write_table(tmp_path)

    def experiment(out: Path, *more: str, env: dict | None = None) -> None:
        done = subprocess.run(
            [sys.executable, "-m", "mdrlbt.cli", "experiment", str(table), "--out", str(out),
             "--episodes", "4", "--only", "tiny_ppo", *more],
            capture_output=True, text=True, timeout=600, env=env,
        )  # fmt: skip
        assert done.returncode == 0, done.stderr

    experiment(tmp_path / "local")
    experiment(tmp_path / "on_ray", "--ray", ray_head.address, env=ray_head.env)

    def rows(out: Path) -> list[dict]:
        with (out / "table.csv").open() as handle:
            return [
                {k: v for k, v in row.items() if not k.startswith("wall") and "seconds" not in k}
                for row in csv.DictReader(handle)
            ]

    assert rows(tmp_path / "on_ray") == rows(tmp_path / "local")
    assert (tmp_path / "on_ray" / "table.md").is_file()


def test_a_local_experiment_never_imports_ray(tmp_path: Path) -> None:
    import subprocess
    import sys

    write_table(tmp_path)
    table = tmp_path / "script_only.yaml"
    table.write_text(
        "mdrlbt_experiment: 1\nname: Script\ndefaults: {episodes: 2, eval_envs: 2, seeds: [0]}\n"
        "rows:\n  - {id: plain_bt, experiment: 1, model: BT, tree: trees/exp1_bt.yaml}\n"
        "claims: []\n"
    )
    report = (
        "import sys\nfrom mdrlbt import cli\ntry:\n    cli.main(sys.argv[1:])\n"
        "except SystemExit:\n    pass\nprint('ray' in sys.modules, file=sys.stderr)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", report, "experiment", str(table), "--out", str(tmp_path / "out")],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert (tmp_path / "out" / "results" / "plain_bt" / "seed_0.json").is_file(), done.stderr
    assert done.stderr.splitlines()[-1] == "False"


def test_ctrl_c_waits_for_the_units_checkpoints_and_the_rerun_resumes_there(
    ray_head, ray_driver, tmp_path: Path
) -> None:
    """The driver's Ctrl-C cancels the running task, whose training writes its checkpoint
    before the command exits 130; nothing trains on after it, and the next run resumes."""
    import signal
    import subprocess
    import sys
    import time

    write_table(tmp_path)
    table = tmp_path / "one_row.yaml"
    table.write_text(ONE_ROW)
    out = tmp_path / "out"
    checkpoints = out / "runs" / "tiny_ppo" / "seed_3" / "checkpoints"
    command = [sys.executable, "-m", "mdrlbt.cli", "experiment", str(table), "--out", str(out),
               "--ray", ray_head.address]  # fmt: skip
    process = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ray_head.env
    )
    deadline = time.monotonic() + 300
    while not list(checkpoints.glob("step_*.pt")) and time.monotonic() < deadline:
        assert process.poll() is None, process.communicate()
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=300)
    assert process.returncode == 130, stderr
    newest = max(checkpoints.glob("step_*.pt"))
    stopped = int(newest.stem.removeprefix("step_"))
    assert 0 < stopped < 6000
    assert stderr.strip().endswith(
        f"tiny_ppo seed 3 interrupted at {stopped} steps (checkpoint written); run the same "
        "command again to resume"
    )
    assert ray_head.workers_running("run_unit") == []
    written = newest.read_bytes()
    outcomes = run_experiment_on_ray(ray_driver, load_table(table), RunOptions(out), print)
    assert [(o.row, o.status) for o in outcomes] == [("tiny_ppo", "done")]
    assert newest.read_bytes() == written  # resumed from it, not trained afresh
    assert stored(out, "tiny_ppo", 3)["trained_steps"] == 6000
