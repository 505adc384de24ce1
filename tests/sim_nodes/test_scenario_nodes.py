"""Scenario conditions and actions read and act on their own copy of the world."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from sim_trees import Copies, tree_file

from mdrlbt.compiler.scenario_checks import check_scenario_names
from mdrlbt.dsl.loader import load_document
from mdrlbt.run.scenario import GroupsObserver, SimWorld
from mdrlbt.sim.navigation import build_grid
from mdrlbt.sim.world import World

COPIES = 3


@pytest.fixture(scope="module")
def world2() -> World:
    return World("fire_rescue_2", COPIES, seed=3)


@pytest.fixture(autouse=True)
def fresh(world2: World) -> None:
    world2.reset()


def _one_node(tmp_path: Path, world: World, node: str) -> Copies:
    return Copies(world, tree_file(tmp_path, world.config.scenario, f"  {node}\n"))


@pytest.mark.parametrize(
    ("node", "array", "column"),
    [
        ("TaskDone: {task: put_out_fire}", "done", 1),
        ("TaskRequired: {task: catch_criminal}", "required", 2),
        ("Holding: {item: extinguisher}", "holding", 0),
        ("ObjectVisible: {object: criminal}", "visible", 2),
    ],
)
def test_flag_conditions_read_their_own_copy(
    tmp_path: Path, world2: World, node: str, array: str, column: int
) -> None:
    copies = _one_node(tmp_path, world2, node)
    flags = getattr(world2.state, array)
    flags[:, column] = [False, True, False]
    assert copies.tick() == ["FAILURE", "SUCCESS", "FAILURE"]
    flags[:, column] = [True, False, True]
    assert copies.tick() == ["SUCCESS", "FAILURE", "SUCCESS"]


def test_near_measures_from_the_copys_agent(tmp_path: Path, world2: World) -> None:
    copies = _one_node(tmp_path, world2, "Near: {object: fire, radius: 2.0}")
    fire = world2.object_index("fire")
    for copy, gap in enumerate([1.9, 2.1, 0.5]):
        world2.pose_agent(copy, (0.0, 0.0))
        world2.move_object(copy, fire, (gap, 0.0))
    assert copies.tick() == ["SUCCESS", "FAILURE", "SUCCESS"]
    world2.state.visible[2, fire] = False
    assert copies.tick()[2] == "FAILURE"


def test_set_target_points_only_its_copy(tmp_path: Path, world2: World) -> None:
    world2.target[:] = -1
    copies = _one_node(tmp_path, world2, "SetTarget: {object: extinguisher}")
    copies.trees[1].tick_once()
    assert world2.target.tolist() == [-1, world2.object_index("extinguisher"), -1]


def test_set_target_is_seen_by_an_observer_that_gathered_before(
    tmp_path: Path, world2: World
) -> None:
    observer = GroupsObserver(SimWorld(world2), ("target",))
    before = np.zeros((COPIES, observer.size), np.float32)
    observer.gather(np.arange(COPIES), before)
    copies = _one_node(tmp_path, world2, "SetTarget: {object: extinguisher}")
    copies.trees[1].tick_once()
    after = np.zeros((COPIES, observer.size), np.float32)
    observer.gather(np.arange(COPIES), after)
    np.testing.assert_array_equal(after, world2.observe(("target",)))
    assert (after[1] != before[1]).any()


def test_blackboard_ports_resolve_the_name_they_hold(tmp_path: Path, world2: World) -> None:
    root = (
        "  Sequence:\n    children:\n"
        '      - SetBlackboard: {output_key: which, value: "put_out_fire"}\n'
        '      - TaskDone: {task: "{which}"}\n'
    )
    copies = Copies(world2, tree_file(tmp_path, "fire_rescue_2", root))
    world2.state.done[:, 1] = [True, False, True]
    assert copies.tick() == ["SUCCESS", "FAILURE", "SUCCESS"]


def test_move_to_fails_at_once_when_the_object_is_absent(tmp_path: Path, world2: World) -> None:
    copies = _one_node(tmp_path, world2, "MoveTo: {object: criminal}")
    world2.state.visible[:, world2.object_index("criminal")] = [True, False, True]
    assert copies.tick() == ["RUNNING", "FAILURE", "RUNNING"]


def test_move_to_fails_when_the_object_is_walled_off(tmp_path: Path, world2: World) -> None:
    copies = _one_node(tmp_path, world2, "MoveTo: {object: fire}")
    walls = world2.scene.walls
    sealed = type(walls)(
        np.vstack([walls.centre, [[3.0, 3.0], [5.5, 1.0]]]),
        np.vstack([walls.half, [[0.125, 5.0], [2.5, 0.125]]]),
        np.ones(walls.count + 2),
        np.zeros(walls.count + 2),
    )
    copies.navigator.grid = build_grid(sealed, world2.config.agent.radius)
    fire = world2.object_index("fire")
    for copy in range(COPIES):
        world2.pose_agent(copy, (-4.0, -4.0))
        world2.move_object(copy, fire, (5.5 if copy == 0 else -6.0, 5.5))
    assert copies.tick() == ["FAILURE", "RUNNING", "RUNNING"]


def test_move_to_goes_around_an_interior_wall(tmp_path: Path) -> None:
    world = World("fire_rescue_3", 1, seed=0)
    victim = world.object_index("victim1")
    world.state.present[0, victim] = world.state.visible[0, victim] = True
    world.pose_agent(0, (-3.0, 0.0), yaw=np.pi)
    world.move_object(0, victim, (3.0, 0.0))  # the centre wall spans x = 0, y in [-3, 4]
    copies = Copies(world, tree_file(tmp_path, "fire_rescue_3", "  MoveTo: {object: victim1}\n"))
    lowest, steps, status = 0.0, 0, "RUNNING"
    while status == "RUNNING" and steps < 200:
        status = copies.control_step()[0]
        lowest = min(lowest, float(world.agent_xy[0, 1]))
        steps += 1
    assert (status, world.state.wall_contacts[0]) == ("SUCCESS", 0)
    assert lowest < -3.0  # it went round the wall's southern end, the shorter way
    assert steps < 120


def test_scenario_names_are_checked_against_the_task_file(tmp_path: Path, world2: World) -> None:
    root = (
        "  Sequence:\n    children:\n"
        "      - TaskDone: {task: save_victm}\n"
        "      - Holding: {item: fire}\n"
        '      - MoveTo: {object: "{anything}"}\n'
    )
    path = tree_file(tmp_path, "fire_rescue_2", root)
    found = check_scenario_names(load_document(str(path)), world2.rules, "fire_rescue_2")
    assert [str(d) for d in found] == [
        f"{path}:6:20: error: TaskDone: task 'save_victm' is not in scenario fire_rescue_2 "
        "(did you mean 'save_victim'? valid: catch_criminal, put_out_fire, save_victim)",
        f"{path}:7:19: error: Holding: item 'fire' is not in scenario fire_rescue_2 "
        "(valid: extinguisher)",
    ]


def test_an_unknown_name_met_while_ticking_says_what_is_valid(
    tmp_path: Path, world2: World
) -> None:
    message = (
        "TaskDone: task 'nothing' is not in scenario fire_rescue_2 "
        "(valid: save_victim, put_out_fire, catch_criminal)"
    )
    with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
        _one_node(tmp_path, world2, "TaskDone: {task: nothing}")


def test_move_to_goes_around_a_fire_it_may_not_approach(tmp_path: Path) -> None:
    world = World("fire_rescue_2", 1, seed=0)
    fire, victim = world.object_index("fire"), world.object_index("victim")
    world.pose_agent(0, (-5.0, 0.0))
    world.move_object(0, fire, (0.0, 0.0))
    world.move_object(0, victim, (5.0, 0.0))
    world.move_object(0, world.object_index("extinguisher"), (-6.0, -6.0))
    world.move_object(0, world.object_index("criminal"), (6.0, 6.0))
    copies = Copies(world, tree_file(tmp_path, "fire_rescue_2", "  MoveTo: {object: victim}\n"))
    closest, steps, status = np.inf, 0, "RUNNING"
    while status == "RUNNING" and steps < 200:
        status = copies.control_step()[0]
        closest = min(closest, float(np.hypot(*world.agent_xy[0])))
        steps += 1
    assert status == "SUCCESS" and world.state.done[0, world.task_index("save_victim")]
    assert closest > world.config.rules.hazard_radius
    assert world.state.violations[0].tolist() == [0, 0, 0]
