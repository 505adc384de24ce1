"""Scores of constructed episode states: 100 x completed / required - penalties."""

from __future__ import annotations

import numpy as np
import pytest

from mdrlbt.sim.world import World

# required, done, wall contacts, violations (hazard, wrong_item, order), score
CASES = [
    ([1, 1, 1, 1, 1, 1, 1], [1, 1, 1, 1, 1, 1, 1], 0, [0, 0, 0], 100.0),
    ([1, 1, 1, 1, 1, 1, 1], [1, 1, 1, 1, 1, 1, 0], 0, [0, 0, 0], 600.0 / 7.0),
    ([0, 0, 1, 0, 0, 1, 1], [0, 0, 1, 0, 0, 1, 1], 3, [0, 0, 0], 97.0),
    ([0, 0, 0, 0, 0, 1, 1], [0, 0, 0, 0, 0, 0, 0], 0, [1, 1, 1], -12.0),
    ([1, 0, 0, 1, 0, 1, 1], [1, 0, 0, 0, 0, 0, 0], 10, [2, 0, 1], 25.0 - 10 - 4 - 5),
    ([0, 0, 0, 0, 0, 1, 1], [0, 1, 0, 0, 0, 1, 0], 0, [0, 0, 0], 50.0),
]


@pytest.mark.parametrize(("required", "done", "walls", "violations", "expected"), CASES)
def test_fire_rescue_3_scores(
    required: list[int], done: list[int], walls: int, violations: list[int], expected: float
) -> None:
    world = World("fire_rescue_3", n_envs=1, seed=0)
    world.state.required[0] = np.array(required, dtype=bool)
    world.state.done[0] = np.array(done, dtype=bool)
    world.state.wall_contacts[0] = walls
    world.state.violations[0] = violations
    assert world.scores()[0] == pytest.approx(expected, abs=1e-12)


def test_fire_rescue_1_scores_every_copy_at_once() -> None:
    world = World("fire_rescue_1", n_envs=3, seed=0)
    world.state.done[:] = [[1, 1, 1], [1, 0, 0], [0, 0, 0]]
    world.state.wall_contacts[:] = [0, 2, 7]
    assert world.scores().tolist() == pytest.approx([100.0, 100.0 / 3.0 - 2.0, -7.0])
