"""Scenes compile, observation groups have their documented sizes, resets place everything
in free space without overlaps, and the same seed gives the same numbers."""

from __future__ import annotations

import numpy as np
import pytest

from mdrlbt.sim.world import World

SCENARIOS = ("fire_rescue_1", "fire_rescue_2", "fire_rescue_3", "coins_2d")

# rays: (2 * rays_per_direction + 1) * (tags + 2); self: 7 + items; tasks: 2 T; targets: 4 O;
# waypoint: 5; waypoints: 5 O
SIZES = {
    "fire_rescue_1": {"rays": 11 * 6, "self": 7, "target": 4, "tasks": 6, "targets": 12,
                      "waypoint": 5, "waypoints": 15},
    "fire_rescue_2": {"rays": 11 * 7, "self": 8, "target": 4, "tasks": 6, "targets": 16,
                      "waypoint": 5, "waypoints": 20},
    "fire_rescue_3": {"rays": 15 * 11, "self": 10, "target": 4, "tasks": 14, "targets": 40,
                      "waypoint": 5, "waypoints": 50},
    "coins_2d": {"rays": 9 * 4, "self": 7, "target": 4, "tasks": 8, "targets": 16,
                 "waypoint": 5, "waypoints": 20},
}  # fmt: skip


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_scene_compiles_with_documented_group_sizes(scenario: str) -> None:
    world = World(scenario, n_envs=2, seed=0)
    assert world.sizes == SIZES[scenario]
    groups = ["rays", "self", "target", "tasks", "targets"]  # waypoints: test_waypoints
    observed = world.observe(groups)
    assert observed.shape == (2, sum(SIZES[scenario][g] for g in groups))
    assert observed.dtype == np.float32


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_reset_places_everything_in_free_space_without_overlaps(scenario: str) -> None:
    world = World(scenario, n_envs=256, seed=3)
    config = world.config
    radii = np.array([o.radius for o in config.objects.values()])
    fixed = np.array([o.placement == "fixed" for o in config.objects.values()])
    xy = world.state.object_xy
    agent = world.agent_xy
    walls = world.scene.walls
    clearance = config.placement.wall_clearance
    assert walls.clear_of(agent, config.agent.radius + clearance).all()
    free = ~fixed
    assert walls.clear_of(xy[:, free], radii[free] + clearance).all()
    to_agent = np.linalg.norm(xy - agent[:, None], axis=-1)
    needed = np.maximum(radii + config.agent.radius, config.placement.min_agent_distance)
    assert (to_agent > needed).all()
    gaps = np.linalg.norm(xy[:, :, None] - xy[:, None, :], axis=-1)
    needed_pairs = radii[:, None] + radii[None, :]
    off_diagonal = ~np.eye(len(radii), dtype=bool)
    assert (gaps[:, off_diagonal] > needed_pairs[off_diagonal]).all()
    low, high = (
        np.array([config.placement.x[0], config.placement.y[0]]),
        np.array([config.placement.x[1], config.placement.y[1]]),
    )
    assert ((agent >= low) & (agent <= high)).all()
    assert ((xy[:, free] >= low) & (xy[:, free] <= high)).all()


def test_reset_mask_rerandomizes_only_masked_copies() -> None:
    world = World("fire_rescue_1", n_envs=4, seed=0)
    before_objects = world.state.object_xy.copy()
    before_agent = world.agent_xy.copy()
    world.reset(np.array([False, True, False, True]))
    unchanged = [0, 2]
    changed = [1, 3]
    assert np.array_equal(world.state.object_xy[unchanged], before_objects[unchanged])
    assert np.array_equal(world.agent_xy[unchanged], before_agent[unchanged])
    assert not np.isclose(world.state.object_xy[changed], before_objects[changed]).any()


def _run(seed: int) -> dict[str, np.ndarray]:
    world = World("fire_rescue_3", n_envs=8, seed=seed)
    actions = np.random.default_rng(11).integers(0, 4, size=(120, 8))
    rays = []
    for action in actions:
        world.set_actions(action)
        world.step()
        rays.append(world.observe_rays().copy())
        world.reset(world.state.finished)
    state = world.state
    return {
        "xy": world.agent_xy.copy(),
        "objects": state.object_xy.copy(),
        "scores": world.scores(),
        "rays": np.array(rays),
        "time": state.time.copy(),
    }


def test_same_seed_gives_identical_numbers() -> None:
    first, second, other = _run(5), _run(5), _run(6)
    for key in first:
        assert np.array_equal(first[key], second[key]), key
    assert not np.array_equal(first["objects"], other["objects"])


def test_time_runs_to_the_limit_and_stops() -> None:
    world = World("fire_rescue_1", n_envs=2, seed=0)
    for _ in range(310):
        world.set_actions(np.zeros((2, 2)))
        world.step()
    assert world.state.time.tolist() == pytest.approx([30.0, 30.0])
    assert world.state.timed_out.all() and world.state.finished.all()
    assert world.state.decisions.tolist() == [300, 300]
