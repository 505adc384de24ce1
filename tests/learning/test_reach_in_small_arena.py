"""A ``Learn`` node learns to reach a target in a reduced MuJoCo arena within a fixed budget.

The arena is fire_rescue_1's scene with placement limited to 4 m x 4 m: the agent learns
there in a budget that holds for every seed tried (0-2), which the full arena does not; with
``overlap_updates`` (one update of policy lag) too."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from mdrlbt.evaluation import evaluate
from mdrlbt.sim.world import SCENARIOS_DIR
from mdrlbt.training import Progress, train

TASK = """\
scenario: small_arena
scene: scene.xml
substeps: 5
time_limit: 8.0
placement: {x: [-2.0, 2.0], y: [-2.0, 2.0], min_agent_distance: 1.5}
objects:
  victim: {tag: victim, radius: 0.4, reach_radius: 1.0}
  fire: {tag: fire, radius: 0.4, placement: fixed}
  criminal: {tag: criminal, radius: 0.4, placement: fixed}
tasks:
  save_victim: {reach: victim}
rays: {rays_per_direction: 1, detectable_tags: [wall, victim]}
"""
TREE = """\
mdrlbt: 1
name: reach-small
scenario: {scenario}
brains:
  navigator:
    algorithm: ppo
    observations: [target, self]
    actions: move4
    hyperparameters:
      {{batch_size: 256, buffer_size: 1024, learning_rate: 1.0e-3, num_epoch: 4, beta: 0.01}}
    network_settings: {{hidden_units: 32, num_layers: 2, normalize: false}}
    overlap_updates: {overlap_updates}
root:
  Learn: {{brain: navigator, goal: reach, target: victim, success_reward: 1.0,
          step_penalty: -0.01}}
"""


@pytest.mark.parametrize("overlap_updates", [False, True], ids=["in_turn", "overlapped"])
def test_learn_node_reaches_the_victim_in_a_small_arena(
    tmp_path: Path, overlap_updates: bool
) -> None:
    scenario = tmp_path / "small_arena"
    scenario.mkdir()
    shutil.copyfile(SCENARIOS_DIR / "fire_rescue_1" / "scene.xml", scenario / "scene.xml")
    (scenario / "task.yaml").write_text(TASK)
    tree = tmp_path / "reach.yaml"
    tree.write_text(TREE.format(scenario=scenario, overlap_updates=str(overlap_updates).lower()))
    rows: list[Progress] = []
    train(tree, 36_000, tmp_path / "run", seed=0, n_envs=16, log_every=4000, progress=rows.append)
    print([(row.steps, row.score_mean) for row in rows])
    assert rows[0].score_mean < 50.0
    assert rows[-1].score_mean >= 90.0
    greedy, _ = evaluate(str(tmp_path / "run"), episodes=32, seed=1, envs=16)
    assert greedy.completion_rate >= 0.9
