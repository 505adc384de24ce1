"""A run trained in a scenario of the user's own, named by a path relative to the tree file,
evaluates and resumes in that scenario, wherever the run directory and the working
directory are (the run's copy of the tree lies elsewhere than the original)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from mdrlbt.evaluation import evaluate
from mdrlbt.sim.scenario_catalog import SCENARIOS_DIR
from mdrlbt.training import train

TREE = """\
mdrlbt: 1
scenario: ./mine
brains:
  navigator:
    algorithm: ppo
    observations: [target, self]
    actions: move4
    hyperparameters: {batch_size: 16, buffer_size: 32, num_epoch: 1}
    network_settings: {hidden_units: 8, num_layers: 1}
root:
  Learn: {brain: navigator, goal: reach, target: victim}
"""


def test_a_run_in_a_relative_scenario_evaluates_and_resumes_in_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    mine = tmp_path / "trees" / "mine"
    shutil.copytree(SCENARIOS_DIR / "fire_rescue_1", mine)
    task = mine / "task.yaml"
    task.write_text(task.read_text().replace("time_limit: 30.0", "time_limit: 1.5"))
    tree = tmp_path / "trees" / "t.yaml"
    tree.write_text(TREE, encoding="utf-8")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    run = tmp_path / "runs" / "mine"
    train(tree, 64, run, n_envs=2, checkpoint_every=32, log_every=32)
    config = json.loads((run / "config.json").read_text())
    assert config["scenario_file"] == str(task.resolve())
    summary, _ = evaluate(str(run), episodes=2, envs=2, seed=0)
    assert summary.time_max == pytest.approx(1.5)
    resumed = train(None, 96, run, resume=True)
    assert resumed.steps == 96
