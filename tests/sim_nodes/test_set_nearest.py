"""SetNearest writes the nearest listed object worth visiting now, by path around the walls."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from sim_trees import Copies, tree_file

from mdrlbt.sim.world import World

ALL3 = (
    "victim1, victim2, victim3, fire1, fire2, extinguisher1, extinguisher2, extinguisher3, "
    "criminal, door"
)


def _exp3_world(present: dict[str, tuple[float, float]], agent: tuple[float, float]) -> World:
    """One copy of experiment 3 with exactly the ``present`` objects, at those places."""
    world = World("fire_rescue_3", 1, seed=0)
    state = world.state
    state.present[0] = state.visible[0] = False
    for name, xy in present.items():
        index = world.object_index(name)
        state.present[0, index] = state.visible[0, index] = True
        world.move_object(0, index, xy)
    from mdrlbt.sim.task_rules import required_tasks

    state.required[:] = required_tasks(world.rules, state.present)
    world.pose_agent(0, agent)
    return world


def _choose(tmp_path: Path, world: World, objects: str = ALL3) -> tuple[str, object]:
    root = f'  SetNearest: {{objects: "{objects}", output_key: "{{next}}"}}\n'
    copies = Copies(world, tree_file(tmp_path, "fire_rescue_3", root))
    status = copies.tick()[0]
    return status, copies.trees[0].blackboard.get("next")


CASES = [
    pytest.param(
        # the centre wall spans x = 0, y in [-3, 4]: victim1 is 2 m away in a straight line
        # but behind it; victim2 is 3.5 m away in the open
        {"victim1": (1.0, 0.0), "victim2": (-4.5, 0.0), "criminal": (6.0, -6.0)},
        (-1.0, 0.0),
        ("SUCCESS", "victim2"),
        id="by-path-not-straight-line",
    ),
    pytest.param(
        {"victim3": (5.0, -6.0), "criminal": (-3.0, -6.0)},
        (-5.0, -6.0),
        ("SUCCESS", "victim3"),
        id="passes-over-a-task-whose-stage-has-not-come",
    ),
    pytest.param(
        {"fire1": (-3.0, -6.0), "extinguisher1": (6.0, -6.0), "extinguisher2": (-6.0, -8.0)},
        (-5.0, -6.0),
        ("SUCCESS", "extinguisher1"),
        id="fetches-a-fitting-extinguisher-before-the-fire",
    ),
    pytest.param(
        {"criminal": (6.0, -6.0), "door": (0.0, 9.7)},
        (-5.0, -6.0),
        ("SUCCESS", "criminal"),
        id="the-next-stage-opens-when-the-last-is-done",
    ),
    pytest.param(
        {"victim1": (-4.5, -6.0), "criminal": (6.0, -6.0)},
        (-5.0, -6.0),
        ("RUNNING", None),
        id="waits-while-the-only-one-is-within-reach",
    ),
]


@pytest.mark.parametrize(("present", "agent", "expected"), CASES)
def test_set_nearest_chooses_the_nearest_worth_visiting(
    tmp_path: Path,
    present: dict[str, tuple[float, float]],
    agent: tuple[float, float],
    expected: tuple[str, object],
) -> None:
    assert _choose(tmp_path, _exp3_world(present, agent)) == expected


def test_set_nearest_fails_when_nothing_is_left(tmp_path: Path) -> None:
    world = _exp3_world({"criminal": (6.0, -6.0)}, (-5.0, -6.0))
    world.state.done[0, world.task_index("catch_criminal")] = True
    world.state.visible[0, world.object_index("criminal")] = False
    assert _choose(tmp_path, world) == ("FAILURE", None)


def test_an_unknown_name_in_the_list_says_what_is_valid(tmp_path: Path) -> None:
    world = _exp3_world({"victim1": (1.0, 0.0)}, (-1.0, 0.0))
    message = (
        "SetNearest: object 'victm1' is not in scenario fire_rescue_3 (valid: victim1, "
        "victim2, victim3, fire1, fire2, extinguisher1, extinguisher2, extinguisher3, "
        "criminal, door)"
    )
    with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
        _choose(tmp_path, world, "victm1, victim2")


def test_a_loop_of_set_nearest_and_move_to_visits_everything(tmp_path: Path) -> None:
    world = _exp3_world(
        {"victim1": (-6.0, 6.0), "victim2": (4.0, -6.0), "criminal": (7.0, 7.0)}, (-5.0, -6.0)
    )
    root = (
        "  Repeat:\n    num_cycles: -1\n    child:\n      Sequence:\n        children:\n"
        f'          - SetNearest: {{objects: "{ALL3}", output_key: "{{next}}"}}\n'
        '          - MoveTo: {object: "{next}"}\n'
    )
    copies = Copies(world, tree_file(tmp_path, "fire_rescue_3", root))
    visits: list[str] = []
    status = "RUNNING"
    for _ in range(600):
        status = copies.control_step()[0]
        chosen = copies.trees[0].blackboard.get("next")
        if status != "RUNNING" or world.state.succeeded[0]:
            break
        if not visits or visits[-1] != chosen:
            visits.append(chosen)
    assert visits == ["victim2", "victim1", "criminal"]
    assert world.state.succeeded[0]
