"""The ``waypoint`` and ``waypoints`` groups on hand-placed positions in fire_rescue_3: around
an interior wall they point along the path planner's way, in the open straight at the object;
a world builds the path grid only when one of them is observed."""

from __future__ import annotations

import numpy as np
import pytest

import mdrlbt.sim.waypoints as waypoints_module
from mdrlbt.sim.geometry import Walls
from mdrlbt.sim.navigation import build_grid, segments_clear
from mdrlbt.sim.navigator import PATH_MARGIN, path_aim
from mdrlbt.sim.world import World

STEP = 0.2
"""Metres a point following the waypoint moves per step in the walk test."""


@pytest.fixture(scope="module")
def world() -> World:
    return World("fire_rescue_3", n_envs=4, seed=0)


def place(
    world: World, copy: int, agent: tuple[float, float], yaw: float, goal: tuple[float, float]
):
    victim = world.object_index("victim1")
    world.pose_agent(copy, agent, yaw)
    world.move_object(copy, victim, goal)
    world.state.visible[copy, victim] = True
    world.set_target(copy, victim)


def aim_in_world(world: World, row: np.ndarray, copy: int) -> np.ndarray:
    """The waypoint's world position from its body-frame offset (forward, left)."""
    yaw = world.agent_yaw[copy]
    forward, left = row[0] * world.scale, row[1] * world.scale
    offset = np.array(
        [forward * np.cos(yaw) - left * np.sin(yaw), forward * np.sin(yaw) + left * np.cos(yaw)]
    )
    return world.agent_xy[copy] + offset


def test_sizes_are_five_per_object(world: World) -> None:
    objects = len(world.rules.object_names)
    assert world.sizes["waypoint"] == 5
    assert world.sizes["waypoints"] == 5 * objects
    observed = world.observe(["waypoint", "target", "waypoints"])
    assert observed.shape == (4, 5 + 4 + 5 * objects)


def test_in_the_open_the_waypoint_is_the_target(world: World) -> None:
    place(world, 0, (5.0, 5.0), 0.7, (7.0, 7.5))
    place(world, 1, (-8.0, -8.0), -2.0, (-4.0, -6.0))
    waypoint = world.observe_group("waypoint").copy()
    target = world.observe_group("target").copy()
    for copy in (0, 1):
        np.testing.assert_allclose(waypoint[copy, :3], target[copy, :3], rtol=1e-6)
        assert waypoint[copy, 3] == pytest.approx(target[copy, 2])  # path = straight distance
        assert waypoint[copy, 4] == 1.0


def test_behind_a_wall_the_waypoint_leads_around_it(world: World) -> None:
    # The west interior wall runs along y = 3 from x = -10 to x = -3: north of it to south.
    place(world, 0, (-6.0, 5.0), 0.0, (-6.0, 1.0))
    # The centre wall runs along x = 0 from y = -3 to y = 4: west of it to east.
    place(world, 1, (-1.5, 0.5), 1.0, (1.5, 0.5))
    waypoint = world.observe_group("waypoint").copy()
    target = world.observe_group("target").copy()
    walls, radius = world.scene.walls, world.config.agent.radius + PATH_MARGIN
    for copy in (0, 1):
        agent = world.agent_xy[copy].copy()
        goal = world.state.object_xy[copy, world.object_index("victim1")]
        aim = aim_in_world(world, waypoint[copy], copy)
        assert not segments_clear(walls, agent, goal, radius)  # the straight way is walled
        assert segments_clear(walls, agent, aim, radius)  # the way to the waypoint is not
        straight = target[copy, :2] / np.linalg.norm(target[copy, :2])
        toward = waypoint[copy, :2] / np.linalg.norm(waypoint[copy, :2])
        assert straight @ toward < np.cos(np.radians(30))  # it does not head into the wall
        assert waypoint[copy, 3] > target[copy, 2]  # the way around is longer
    assert aim_in_world(world, waypoint[0], 0)[0] > -6.0  # east, toward the wall's open end


def test_following_the_waypoint_reaches_the_target_without_touching_a_wall() -> None:
    world = World("fire_rescue_3", n_envs=3, seed=0)
    starts = [(-6.0, 5.0), (-1.5, 0.5), (8.0, -5.0)]
    goals = [(-6.0, 1.0), (1.5, 0.5), (8.0, -1.0)]
    for copy, (start, goal) in enumerate(zip(starts, goals, strict=True)):
        place(world, copy, start, 0.3 * copy, goal)
    walls, radius = world.scene.walls, world.config.agent.radius
    reached = np.zeros(3, dtype=bool)
    for _ in range(200):
        waypoint = world.observe_group("waypoint")
        for copy in np.flatnonzero(~reached):
            here = world.agent_xy[copy].copy()
            way = aim_in_world(world, waypoint[copy], copy) - here
            there = here + way / np.linalg.norm(way) * min(STEP, np.linalg.norm(way))
            assert segments_clear(walls, here, there, radius)
            world.pose_agent(copy, tuple(there), world.agent_yaw[copy] + 0.5)
            reached[copy] = np.linalg.norm(there - np.array(goals[copy])) < 0.5
        if reached.all():
            break
    assert reached.all()


def test_no_target_or_a_hidden_one_gives_zeros_as_target_does(world: World) -> None:
    place(world, 0, (-6.0, 5.0), 0.0, (-6.0, 1.0))
    place(world, 1, (-6.0, 5.0), 0.0, (-6.0, 1.0))
    world.target[0] = -1
    world.state.visible[1, world.object_index("victim1")] = False
    waypoint = world.observe_group("waypoint")
    assert not waypoint[:2].any()
    assert not world.observe_group("target")[:2].any()


def test_waypoints_hold_every_objects_waypoint(world: World) -> None:
    place(world, 0, (-6.0, 5.0), 0.0, (-6.0, 1.0))
    world.state.visible[0] = True
    fire = world.object_index("fire1")
    world.state.visible[0, fire] = False
    every = world.observe_group("waypoints").reshape(4, -1, 5).copy()
    for index in range(len(world.rules.object_names)):
        world.set_target(0, index)
        np.testing.assert_array_equal(every[0, index], world.observe_group("waypoint")[0])
    assert not every[0, fire].any()


def test_the_grid_is_built_only_when_a_waypoint_group_is_observed(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    builds = []
    real = waypoints_module.grid_for
    monkeypatch.setattr(waypoints_module, "grid_for", lambda w: builds.append(w) or real(w))
    world = World("fire_rescue_3", n_envs=2, seed=0)
    world.observe(["rays", "self", "target", "tasks", "targets"])
    world.step()
    assert builds == []
    world.observe(["waypoint"])
    world.observe(["waypoints", "waypoint"])
    assert builds == [world]


def test_an_unreachable_goal_gets_the_straight_line_values() -> None:
    # a pocket sealed by walls in the north-east corner of a 10 m square arena
    table = np.array(
        [
            (0, 5.125, 5.25, 0.125),
            (0, -5.125, 5.25, 0.125),
            (5.125, 0, 0.125, 5),
            (-5.125, 0, 0.125, 5),
            (3.0, 3.0, 0.125, 2.0),
            (4.0, 1.125, 1.0, 0.125),
        ]
    )
    walls = Walls(table[:, :2], table[:, 2:], np.ones(len(table)), np.zeros(len(table)))
    grid = build_grid(walls, 0.35)
    inside, outside = np.array([[4.0, 3.0]]), np.array([[-3.0, -3.0]])
    aim, rest, stuck = path_aim(grid, walls, inside, outside, 0.43)
    np.testing.assert_array_equal(aim, outside)
    assert (rest.tolist(), stuck.tolist()) == ([0.0], [True])
    aim, rest, stuck = path_aim(grid, walls, outside, np.array([[-3.0, 3.0]]), 0.43)
    np.testing.assert_array_equal(aim, [[-3.0, 3.0]])  # in the open: the goal itself
    assert (rest.tolist(), stuck.tolist()) == ([0.0], [False])
