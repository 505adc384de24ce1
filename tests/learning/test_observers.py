"""A brain's observer computes a row once per world change, casting the ray fan only of the
copies that ask: what it gives is what a full observation of every copy gives."""

from __future__ import annotations

import numpy as np

from mdrlbt.run.scenario import GroupsObserver, SimWorld
from mdrlbt.sim.world import World

GROUPS = ("rays", "target", "self")


def test_rows_asked_in_turn_are_the_rows_of_one_full_observation() -> None:
    sim = SimWorld(World("fire_rescue_1", 8, seed=3))
    observer = GroupsObserver(sim, GROUPS)
    for action in np.random.default_rng(0).integers(0, 4, size=(12, 8)):
        sim.world.set_actions(action)
        sim.step()
    width = observer.size
    first, second = np.zeros((3, width), np.float32), np.zeros((2, width), np.float32)
    observer.gather(np.array([6, 1, 3]), first)
    observer.gather(np.array([3, 0]), second)  # the same world: 0 is cast now, 3 is not again
    full = sim.world.observe(GROUPS).copy()  # every copy's fan cast at once
    np.testing.assert_array_equal(first, full[[6, 1, 3]])
    np.testing.assert_array_equal(second, full[[3, 0]])


def test_a_copy_that_does_not_ask_is_not_cast() -> None:
    sim = SimWorld(World("fire_rescue_1", 4, seed=3))
    observer = GroupsObserver(sim, GROUPS)
    sim.world.set_actions(np.zeros(4, dtype=np.int64))
    sim.step()
    sim.world.rays.dist[:] = 99.0  # what no cast writes
    observer.gather(np.array([2]), np.zeros((1, observer.size), np.float32))
    assert (sim.world.rays.dist[[0, 1, 3]] == 99.0).all()
    assert (sim.world.rays.dist[2] != 99.0).all()


def test_a_new_target_is_seen_by_the_next_gather_of_the_same_step() -> None:
    # A tree may aim its copy (SetTarget, MoveTo, a goal's start) after another copy's
    # node has gathered: the rows computed before must not be handed out again.
    sim = SimWorld(World("fire_rescue_1", 3, seed=3))
    observer = GroupsObserver(sim, ("target",))
    out = np.zeros((1, observer.size), np.float32)
    observer.gather(np.array([0]), out)
    sim.world.set_target(1, sim.world.object_index("fire"))
    observer.gather(np.array([1]), out)
    np.testing.assert_array_equal(out[0], sim.world.observe(("target",))[1])
    assert out[0].any()
