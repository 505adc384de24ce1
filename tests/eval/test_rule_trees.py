"""The hand-written trees of experiments 2 and 3 follow their scenario's rules."""

from __future__ import annotations

from pathlib import Path

import pytest

from mdrlbt.evaluation import evaluate
from mdrlbt.sim.task_rules import HAZARD, ORDER, WRONG_ITEM

TREES = Path(__file__).resolve().parents[2] / "trees"


@pytest.mark.parametrize(
    ("tree", "least_score", "most_broken"),
    [("exp2_bt.yaml", 95.0, 0.25), ("exp3_bt.yaml", 93.0, 0.35)],
)
def test_hand_written_trees_complete_their_tasks_by_the_rules(
    tree: str, least_score: float, most_broken: float
) -> None:
    summary, log = evaluate(str(TREES / tree), 64, seed=0, envs=32)
    print(summary)
    per_episode = log.violations.mean(axis=0)
    assert summary.completion_rate >= 0.95
    assert summary.score_mean >= least_score
    assert per_episode[WRONG_ITEM] <= 0.05
    assert per_episode[HAZARD] + per_episode[ORDER] <= most_broken
