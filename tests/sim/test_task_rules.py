"""Each rule of the experiments, on constructed states (agent and objects posed by hand)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from mdrlbt.sim.task_rules import HAZARD, ORDER, WRONG_ITEM, required_tasks
from mdrlbt.sim.world import World

FAR = (-6.0, -6.0)


def idle(world: World, decisions: int = 1) -> None:
    for _ in range(decisions):
        world.set_actions(np.zeros((world.n_envs, 2)))
        world.step()


def clear_board(world: World) -> None:
    """Agent at the centre, every object parked apart, far from it and from each other."""
    world.pose_agent(0, (0.0, 0.0))
    spots = itertools.cycle([(-6.0, 6.0), (6.0, 6.0), (6.0, -6.0), (-6.0, -6.0), (-6, 0)])
    for index in range(len(world.rules.object_names)):
        world.move_object(0, index, next(spots))


def visit(world: World, name: str) -> None:
    """Stand on object ``name`` for a decision, then walk away for a decision (the door is
    against the north wall: stand 1 m in front of it, within its reach radius)."""
    index = world.object_index(name)
    x, y = world.state.object_xy[0, index]
    world.pose_agent(0, (x, y - 1.0) if name == "door" else (x, y))
    idle(world)
    world.pose_agent(0, (0.0, 0.0))
    idle(world)


@pytest.fixture
def exp2() -> World:
    world = World("fire_rescue_2", n_envs=1, seed=0)
    clear_board(world)
    for index, xy in enumerate([(-6.0, 6.0), (6.0, 6.0), (6.0, -6.0), (-6.0, -6.0)]):
        world.move_object(0, index, xy)
    return world


def test_exp2_fire_without_extinguisher_is_punished_once_per_approach(exp2: World) -> None:
    visit(exp2, "victim")
    fire = exp2.object_index("fire")
    exp2.pose_agent(0, (6.0, 4.8))  # 1.2 m from the fire: inside hazard_radius 1.5
    idle(exp2, 3)
    assert exp2.state.violations[0].tolist() == [1, 0, 0]
    exp2.pose_agent(0, tuple(exp2.state.object_xy[0, fire]))
    idle(exp2, 2)
    assert not exp2.view(0).task_done("put_out_fire")
    assert exp2.state.violations[0, HAZARD] == 1
    exp2.pose_agent(0, (0.0, 0.0))
    idle(exp2)
    exp2.pose_agent(0, (6.0, 4.8))
    idle(exp2)
    assert exp2.state.violations[0, HAZARD] == 2
    assert exp2.scores()[0] == pytest.approx(100.0 / 3.0 - 2 * 5.0)


def test_exp2_fire_goes_out_only_while_holding_the_extinguisher(exp2: World) -> None:
    visit(exp2, "victim")
    visit(exp2, "extinguisher")
    view = exp2.view(0)
    assert view.holding("extinguisher") and not view.visible("extinguisher")
    visit(exp2, "fire")
    assert view.task_done("put_out_fire") and not view.visible("fire")
    assert exp2.state.violations[0].tolist() == [0, 0, 0]


def test_exp2_tasks_complete_only_in_order(exp2: World) -> None:
    visit(exp2, "criminal")
    assert not exp2.view(0).task_done("catch_criminal")
    assert exp2.state.violations[0, ORDER] == 1
    for name in ("victim", "extinguisher", "fire", "criminal"):
        visit(exp2, name)
    assert exp2.state.done[0].tolist() == [True, True, True]
    assert exp2.state.succeeded[0] and exp2.state.finished[0]
    assert exp2.scores()[0] == pytest.approx(100.0)


@pytest.fixture
def exp3() -> World:
    world = World("fire_rescue_3", n_envs=1, seed=0)
    world.state.present[0] = True
    world.state.visible[0] = True
    world.state.required[0] = True
    world.movers.wander_step[:] = 0.0
    world.movers.flee_step[:] = 0.0
    spots = [(-8, 8), (-8, -8), (8, 8), (-4, -6), (4, 6), (-5, 6), (5, -6), (8, -8), (3, -8)]
    world.pose_agent(0, (0.0, -5.0))
    for index, xy in enumerate(spots):
        world.move_object(0, index, xy)
    return world


@pytest.mark.parametrize(
    ("extinguisher", "fire", "done", "wrong_item"),
    [
        ("extinguisher1", "fire1", True, 0),
        ("extinguisher1", "fire2", False, 1),
        ("extinguisher2", "fire2", True, 0),
        ("extinguisher2", "fire1", False, 1),
        ("extinguisher3", "fire1", True, 0),
        ("extinguisher3", "fire2", True, 0),
    ],
)
def test_exp3_extinguishers_fit_only_their_fires(
    exp3: World, extinguisher: str, fire: str, done: bool, wrong_item: int
) -> None:
    visit(exp3, extinguisher)
    visit(exp3, fire)
    task = "put_out_fire1" if fire == "fire1" else "put_out_fire2"
    assert exp3.view(0).task_done(task) is done
    assert exp3.state.violations[0, WRONG_ITEM] == wrong_item


def test_exp3_criminal_and_door_wait_for_victims_and_fires(exp3: World) -> None:
    visit(exp3, "criminal")
    visit(exp3, "door")
    assert exp3.state.violations[0, ORDER] == 2
    for name in ("victim1", "victim2", "victim3", "extinguisher3", "fire1", "fire2"):
        visit(exp3, name)
    visit(exp3, "door")
    assert exp3.state.violations[0, ORDER] == 3
    visit(exp3, "criminal")
    visit(exp3, "door")
    assert exp3.state.succeeded[0]
    assert exp3.state.wall_contacts[0] == 0
    assert exp3.scores()[0] == pytest.approx(100.0 - 3 * 5.0)


@pytest.mark.parametrize(
    ("absent", "not_required"),
    [
        ((), ()),
        (("victim2",), ("save_victim2",)),
        (("fire1",), ("put_out_fire1",)),
        (("extinguisher1", "extinguisher3"), ("put_out_fire1",)),
        (("extinguisher2", "extinguisher3"), ("put_out_fire2",)),
        (("extinguisher1", "extinguisher2", "extinguisher3"), ("put_out_fire1", "put_out_fire2")),
        (("extinguisher1", "extinguisher2"), ()),
    ],
)
def test_exp3_absent_objects_and_unfit_fires_are_not_required(
    absent: tuple[str, ...], not_required: tuple[str, ...]
) -> None:
    world = World("fire_rescue_3", n_envs=1, seed=0)
    present = np.ones((1, len(world.rules.object_names)), dtype=bool)
    for name in absent:
        present[0, world.object_index(name)] = False
    required = required_tasks(world.rules, present)[0]
    expected = [name not in not_required for name in world.rules.task_names]
    assert required.tolist() == expected


def test_exp3_all_256_situations_occur() -> None:
    world = World("fire_rescue_3", n_envs=1024, seed=0)
    optional = [world.object_index(n) for n, o in world.config.objects.items() if o.presence < 1]
    assert len(optional) == 8
    seen: set[int] = set()
    weights = 1 << np.arange(8)
    for _ in range(4):
        seen |= set((world.state.present[:, optional] @ weights).tolist())
        world.reset()
    assert len(seen) == 256
    always = [world.task_index("catch_criminal"), world.task_index("enter_door")]
    assert world.state.required[:, always].all()


def test_exp3_criminal_flees_from_a_near_agent_and_wanders_otherwise() -> None:
    world = World("fire_rescue_3", n_envs=1, seed=0)
    criminal = world.object_index("criminal")
    world.pose_agent(0, (-3.0, -6.0))
    world.move_object(0, criminal, (-1.0, -6.0))
    idle(world)
    flee_step = 0.9 * 0.1
    assert world.state.object_xy[0, criminal].tolist() == pytest.approx([-1.0 + flee_step, -6.0])
    world.pose_agent(0, (-8.0, 8.0))
    start = world.state.object_xy[0, criminal].copy()
    idle(world)
    moved = np.linalg.norm(world.state.object_xy[0, criminal] - start)
    assert moved == pytest.approx(0.3 * 0.1)


def test_wall_contacts_count_onsets() -> None:
    world = World("fire_rescue_1", n_envs=1, seed=0)
    clear_board(world)
    world.pose_agent(0, (7.5, 0.0))  # 0.35 m radius: 0.125 m from the east wall's face at 8
    idle(world)
    assert world.state.wall_contacts[0] == 0
    world.pose_agent(0, (7.64, 0.0))
    idle(world, 3)
    assert world.state.wall_contacts[0] == 1
    world.pose_agent(0, (0.0, 0.0))
    idle(world)
    world.pose_agent(0, (-7.64, 0.0))
    idle(world)
    assert world.state.wall_contacts[0] == 2
    assert world.scores()[0] == pytest.approx(0.0 - 2.0)
