"""``train`` writes every brain's diagnostics to metrics.csv and shows two per brain."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import pytest

from mdrlbt.training import Progress, train
from mdrlbt.training.metrics import METRICS_FILE

TREE = """\
mdrlbt: 1
name: tiny
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: ppo
    observations: [target, self]
    actions: move4
    hyperparameters: {batch_size: 32, buffer_size: 96, num_epoch: 2}
    network_settings: {hidden_units: 16, num_layers: 1, normalize: true}
  planner:
    algorithm: sac
    observations: [tasks]
    hyperparameters: {batch_size: 4, buffer_size: 500, buffer_init_steps: 0}
    network_settings: {hidden_units: 8, num_layers: 1}
root:
  LearningSequence:
    brain: planner
    time_reward: -0.1
    children:
      - Learn: {brain: navigator, goal: reach, target: victim, max_steps: 20}
      - Learn: {brain: navigator, goal: reach, target: fire, max_steps: 20}
"""
RUN_COLUMNS = [
    "steps",
    "episodes",
    "score_mean",
    "time_mean",
    "success_rate",
    "steps_per_second",
    "reward_navigator",
    "reward_planner",
    "updates_navigator",
    "updates_planner",
    "steps_navigator",
    "steps_planner",
    "timeout_rate",
]
NAVIGATOR = [
    "entropy_navigator",
    "entropy_fraction_navigator",
    "approx_kl_navigator",
    "clip_fraction_navigator",
    "explained_variance_navigator",
    "value_loss_navigator",
    "policy_loss_navigator",
]
PLANNER = [
    "q_mean_planner",
    "alpha_planner",
    "entropy_planner",
    "entropy_fraction_planner",
    "critic_loss_planner",
    "actor_loss_planner",
]


pytestmark = pytest.mark.usefixtures("one_torch_thread")


def read_rows(run: Path) -> tuple[list[str], list[dict[str, float]]]:
    with (run / METRICS_FILE).open(newline="") as source:
        reader = csv.DictReader(source)
        rows = [{name: float(value) for name, value in row.items()} for row in reader]
    assert reader.fieldnames is not None
    return list(reader.fieldnames), rows


def test_metrics_have_every_brains_diagnostics_with_sane_values(tmp_path: Path) -> None:
    tree = tmp_path / "tiny.yaml"
    tree.write_text(TREE)
    seen: list[Progress] = []
    train(tree, 1200, tmp_path / "run", seed=1, n_envs=4, log_every=400, progress=seen.append)
    header, rows = read_rows(tmp_path / "run")
    assert header == RUN_COLUMNS + NAVIGATOR + PLANNER
    assert len(rows) == 3
    for row in rows:
        assert 0.0 < row["entropy_fraction_navigator"] <= 1.0
        assert 0.0 <= row["clip_fraction_navigator"] <= 1.0
        assert row["explained_variance_navigator"] <= 1.0
        assert row["value_loss_navigator"] > 0.0
        assert row["alpha_planner"] > 0.0
        assert 0.0 <= row["timeout_rate"] <= 1.0
    planner_rows = [row for row in rows if not math.isnan(row["entropy_fraction_planner"])]
    assert planner_rows, "the planner never updated"
    for row in planner_rows:
        assert 0.0 < row["entropy_fraction_planner"] <= 1.0
        assert math.isfinite(row["q_mean_planner"])
    last = {brain.name: dict(brain.headline) for brain in seen[-1].brains}
    assert list(last["navigator"]) == ["entropy_fraction", "explained_variance"]
    assert list(last["planner"]) == ["alpha", "entropy_fraction"]
    assert last["navigator"]["entropy_fraction"] == rows[-1]["entropy_fraction_navigator"]
    assert last["planner"]["alpha"] == rows[-1]["alpha_planner"]


def test_resuming_a_run_with_fewer_columns_keeps_its_rows_by_name(tmp_path: Path) -> None:
    """A run written before the diagnostics existed resumes with the new header: its rows keep
    their values, the new columns read NaN, and every row has as many values as the header."""
    tree = tmp_path / "tiny.yaml"
    tree.write_text(TREE)
    run = tmp_path / "run"
    settings = {"seed": 1, "n_envs": 4, "log_every": 400, "checkpoint_every": 400}
    train(tree, 400, run, **settings)
    header, rows = read_rows(run)
    old = [name for name in header if name not in NAVIGATOR + PLANNER + ["timeout_rate"]]
    with (run / METRICS_FILE).open("w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(old)
        writer.writerow([rows[0][name] for name in old])
    train(None, 800, run, resume=True)
    resumed_header, resumed = read_rows(run)
    assert resumed_header == header
    assert [row["steps"] for row in resumed] == [400.0, 800.0]
    assert resumed[0]["score_mean"] == rows[0]["score_mean"] or math.isnan(rows[0]["score_mean"])
    assert math.isnan(resumed[0]["entropy_navigator"])
    assert 0.0 < resumed[1]["entropy_fraction_navigator"] <= 1.0
