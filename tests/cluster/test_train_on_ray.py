"""``mdrlbt train --ray``: rollout workers on a real Ray head feed the driver's learners; the
run is a local run's (``mdrlbt eval`` reads it), a worker killed mid-round is replaced and
its round played again with nothing lost or counted twice, and bad input is one line."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from mdrlbt.cluster.ray_training import collector_on, split_copies, worker_seed
from mdrlbt.learning.checkpoints import read_checkpoint, trainer_state
from mdrlbt.testing import small_tree
from mdrlbt.training import train

TREES = Path(__file__).resolve().parents[2] / "trees"
PPO_TREE = str(TREES / "exp1_bt_ppo.yaml")
SMALL_TREE = small_tree(
    "small", hyperparameters="{batch_size: 64, buffer_size: 256, num_epoch: 1}", max_steps=30
)

SAC_TREE = """\
mdrlbt: 1
name: small-options
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: sac
    observations: [target, self]
    actions: move4
    hyperparameters: {batch_size: 32, buffer_size: 4000, buffer_init_steps: 64}
    network_settings: {hidden_units: 16, num_layers: 1}
  planner:
    algorithm: sac
    observations: [tasks, targets]
    hyperparameters: {batch_size: 8, buffer_size: 1000, buffer_init_steps: 8}
    network_settings: {hidden_units: 16, num_layers: 1}
root:
  LearningSequence:
    brain: planner
    children:
      - Learn: {brain: navigator, goal: reach, target: victim, max_steps: 20}
      - Learn: {brain: navigator, goal: reach, target: fire, max_steps: 20}
"""


def counted(rounds: list[list]) -> tuple[int, int, dict[str, int]]:
    """Steps, episodes and transitions per brain of the rounds the driver learned from."""
    results = [result for round_results in rounds for result in round_results]
    transitions: dict[str, int] = {}
    for result in results:
        for name, packed in result.transitions.items():
            transitions[name] = transitions.get(name, 0) + len(packed.rows)
    return (
        sum(result.steps for result in results),
        sum(0 if result.episodes is None else len(result.episodes.copies) for result in results),
        transitions,
    )


pytestmark = pytest.mark.usefixtures("one_torch_thread")


def test_copies_and_seeds_of_the_workers() -> None:
    assert split_copies(32, 2) == [16, 16]
    assert split_copies(7, 3) == [3, 2, 2]
    assert worker_seed(0, 0) != worker_seed(0, 1) != worker_seed(1, 0)
    assert worker_seed(5, 1) == worker_seed(5, 1)


def test_a_ppo_training_on_two_workers_writes_a_run_eval_reads(
    run_cli, ray_head, tmp_path: Path
) -> None:
    run = tmp_path / "run"
    done = run_cli(
        "train", PPO_TREE, "--steps", "20000", "--run-dir", str(run), "--ray", ray_head.address,
        "--workers", "2", env=ray_head.env,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    config = json.loads((run / "config.json").read_text())
    assert (config["n_envs"], config["workers"]) == (32, 2)
    rows = list(csv.DictReader((run / "metrics.csv").open()))
    assert int(float(rows[-1]["steps"])) >= 20000
    assert int(float(rows[-1]["updates_navigator"])) >= 1
    assert any((run / "tensorboard").iterdir())
    (checkpoint,) = (run / "checkpoints").glob("step_*.pt")
    state = trainer_state(read_checkpoint(checkpoint))
    assert state["steps"] == int(float(rows[-1]["steps"]))
    assert len(state["workers"]) == 2
    assert state["workers"][0]["seed"] != state["workers"][1]["seed"]
    evaluated = run_cli("eval", str(run), "--episodes", "8", "--json")
    assert evaluated.returncode == 0, evaluated.stderr
    assert json.loads(evaluated.stdout)["episodes"] == 8


def test_a_killed_worker_is_replaced_and_its_round_played_again(ray_driver, tmp_path: Path) -> None:
    tree = tmp_path / "small.yaml"
    tree.write_text(SMALL_TREE)
    rounds: list[list] = []
    killed: list[int] = []
    collectors = []

    def kill_mid_round(collector) -> None:
        collectors.append(collector)
        if len(rounds) == 2 and not killed:  # the third round is on its way
            killed.append(collector.pids[1])
            os.kill(collector.pids[1], signal.SIGKILL)

    def learned(collector, results) -> None:
        rounds.append(results)

    result = train(
        tree, 3000, tmp_path / "run", seed=3, n_envs=4, checkpoint_every=1000,
        collector=collector_on(ray_driver, 2, on_round=learned, on_submitted=kill_mid_round),
    )  # fmt: skip
    assert killed and collectors[-1].replacements == 1
    assert collectors[-1].pids[1] != killed[0]
    steps, episodes, transitions = counted(rounds)
    assert result.steps == steps >= 3000
    assert result.episodes == episodes > 0
    payload = read_checkpoint(result.checkpoint)
    state = trainer_state(payload)
    assert (state["steps"], state["episodes"]) == (steps, episodes)
    assert payload["brains"]["navigator"]["counters"]["steps"] == transitions["navigator"]
    checkpoints = sorted((tmp_path / "run" / "checkpoints").glob("step_*.pt"))
    # past 1000, 2000 and 3000 steps (by less than one step of the 4 copies); the last is the
    # run's end
    assert [int(path.stem[5:]) // 1000 for path in checkpoints] == [1, 2, 3]
    assert checkpoints[-1] == result.checkpoint
    for path in checkpoints:
        read_checkpoint(path)  # every one whole


def test_sac_brains_and_an_option_planner_learn_from_a_replay_of_the_workers(
    ray_driver, tmp_path: Path
) -> None:
    tree = tmp_path / "options.yaml"
    tree.write_text(SAC_TREE)
    rounds: list[list] = []
    result = train(
        tree, 3000, tmp_path / "run", seed=1, n_envs=4,
        collector=collector_on(ray_driver, 2, on_round=lambda c, r: rounds.append(r)),
    )  # fmt: skip
    steps, episodes, transitions = counted(rounds)
    assert (result.steps, result.episodes) == (steps, episodes)
    brains = read_checkpoint(result.checkpoint)["brains"]
    for name in ("navigator", "planner"):
        assert brains[name]["counters"]["steps"] == transitions[name] > 0
        assert brains[name]["counters"]["updates"] > 0
    rows = list(csv.DictReader((tmp_path / "run" / "metrics.csv").open()))
    assert any(row["reward_planner"] != "nan" for row in rows)


def test_a_run_on_ray_resumes_on_ray_and_locally(ray_driver, tmp_path: Path) -> None:
    tree = tmp_path / "small.yaml"
    tree.write_text(SMALL_TREE)
    run = tmp_path / "run"
    first = train(tree, 1000, run, seed=2, n_envs=4, collector=collector_on(ray_driver, 2))
    saved = trainer_state(read_checkpoint(first.checkpoint))["workers"]
    started: list = []

    def first_states(collector) -> None:
        started.append([dict(state) for state in collector.world_states])

    again = train(
        None,
        2000,
        run,
        resume=True,
        collector=collector_on(ray_driver, 2, on_submitted=first_states),
    )
    assert started[0] == saved  # the workers go on from the episodes the checkpoint counted
    assert first.steps < 2000 <= again.steps and again.episodes > first.episodes
    last = train(None, 3000, run, resume=True)  # this process's loop
    assert again.steps < 3000 <= last.steps
    rows = list(csv.DictReader((run / "metrics.csv").open()))
    steps = [int(float(row["steps"])) for row in rows]
    assert steps == sorted(steps) and steps[-1] == last.steps


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (
            ("--ray", "127.0.0.1:1"),
            "mdrlbt train: no Ray cluster answers at 127.0.0.1:1 (connection refused); start one "
            "with 'ray start --head --port 1' or give its address",
        ),
        (
            ("--workers", "0", "--ray", "local"),
            "mdrlbt train: --workers 0: give at least 1 rollout worker",
        ),
        (
            ("--workers", "2"),
            "mdrlbt train: --workers shares the copies over Ray workers; give --ray ADDRESS too",
        ),
    ],
)
def test_bad_cluster_options_are_one_line(
    run_cli, options: tuple[str, ...], message: str, tmp_path
) -> None:
    done = run_cli("train", PPO_TREE, "--steps", "100", "--run-dir", str(tmp_path / "r"), *options)
    assert (done.returncode, done.stderr.strip()) == (2, message)
    assert not (tmp_path / "r").exists()


def test_a_local_training_never_imports_ray(tmp_path: Path) -> None:
    tree = tmp_path / "small.yaml"
    tree.write_text(SMALL_TREE)
    report = (
        "import sys\nfrom mdrlbt import cli\ntry:\n    cli.main(sys.argv[1:])\n"
        "except SystemExit:\n    pass\nprint('ray' in sys.modules, file=sys.stderr)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", report, "train", str(tree), "--steps", "64", "--envs", "2",
         "--run-dir", str(tmp_path / "run")],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert done.stderr.splitlines()[-1] == "False"
    assert (tmp_path / "run" / "metrics.csv").is_file()


def test_more_workers_than_copies_is_one_line(run_cli, ray_head, tmp_path: Path) -> None:
    done = run_cli(
        "train", PPO_TREE, "--steps", "100", "--envs", "2", "--run-dir", str(tmp_path / "r"),
        "--ray", ray_head.address, "--workers", "3", env=ray_head.env,
    )  # fmt: skip
    assert (done.returncode, done.stderr.strip()) == (
        2,
        "mdrlbt train: --workers 3 is more than the 2 copies to share (--envs); give at most "
        "2 workers or more copies",
    )
    assert not (tmp_path / "r").exists()
