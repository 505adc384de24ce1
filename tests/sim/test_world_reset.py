"""``World.reset`` writes a fresh simulation's integration state into the batch's state rows
instead of calling ``Batch.reset`` (which wakes the batch's threads for a copy or two): the
state and every later step are the same to the bit."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from mdrlbt.sim.world import World, scenario_names


def played(scenario: str) -> World:
    """A world of 6 copies after 20 steps of random move4 actions."""
    world = World(scenario, 6, seed=0)
    actions = np.random.default_rng(0).integers(0, 4, size=(20, 6))
    for step in actions:
        world.set_actions(step)
        world.step()
    return world


@pytest.mark.parametrize("scenario", scenario_names())
def test_writing_the_reset_state_is_the_batchs_own_reset(scenario: str) -> None:
    world = played(scenario)
    batch, rows = world.batch, np.array([1, 4])
    before = batch.state.copy()
    batch.reset(rows.astype(np.int32), stage=mujoco.mjtStage.mjSTAGE_NONE)
    by_mujoco = batch.state.copy()
    batch.state[:] = before
    assert world.initial_state is not None
    batch.state[rows] = world.initial_state
    assert batch.state.tobytes() == by_mujoco.tobytes()
    assert not np.array_equal(by_mujoco[rows], before[rows])  # the copies did move


def test_copies_reset_either_way_step_the_same() -> None:
    runs = []
    for by_mujoco in (True, False):
        world = played("fire_rescue_1")
        if by_mujoco:
            world.initial_state = None  # World.reset falls back to Batch.reset
        world.reset(np.array([0, 3]))
        actions = np.random.default_rng(1).integers(0, 4, size=(30, 6))
        for step in actions:
            world.set_actions(step)
            world.step()
        runs.append(world.batch.state.copy())
    assert runs[0].tobytes() == runs[1].tobytes()
