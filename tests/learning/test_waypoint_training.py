"""A ``Learn`` node whose brain observes ``waypoint`` trains in fire_rescue_3."""

from __future__ import annotations

import csv
from pathlib import Path

from mdrlbt.learning.checkpoints import latest_checkpoint
from mdrlbt.training import train

TREE = """\
mdrlbt: 1
name: waypoint-leg
scenario: fire_rescue_3
brains:
  navigator:
    algorithm: ppo
    observations: [waypoint, target, self]
    actions: move4
    hyperparameters: {batch_size: 32, buffer_size: 96, num_epoch: 2}
    network_settings: {hidden_units: 16, num_layers: 1, normalize: true}
root:
  Sequence:
    children:
      - ForceSuccess: {child: {Learn: {brain: navigator, goal: reach, target: victim1,
                                       max_steps: 30}}}
      - ForceSuccess: {child: {Learn: {brain: navigator, goal: reach, target: victim2,
                                       max_steps: 30}}}
"""


def test_a_navigator_observing_waypoints_trains(tmp_path: Path) -> None:
    tree = tmp_path / "leg.yaml"
    tree.write_text(TREE, encoding="utf-8")
    result = train(tree, 400, tmp_path / "run", seed=1, n_envs=2, log_every=200)
    assert result.steps == 400
    assert latest_checkpoint(tmp_path / "run") is not None
    with (tmp_path / "run" / "metrics.csv").open() as rows:
        logged = list(csv.DictReader(rows))
    assert [int(float(row["steps"])) for row in logged] == [200, 400]
    assert int(float(logged[-1]["updates_navigator"])) >= 1
