"""A tree whose running MoveTo or Learn only waits is parked: the episode loop leaves it
alone until the navigator (or the brain's ``ParkedSlots``) says a tick would change
something, and no result changes for it."""

from __future__ import annotations

import pickle
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from sim_trees import Copies, tree_file

from mdrlbt.compiler import compile_tree
from mdrlbt.dsl.loader import load_document
from mdrlbt.evaluation import prepare as prepare_eval
from mdrlbt.evaluation.evaluate import record
from mdrlbt.run.prepare import learning_registry, prepare
from mdrlbt.sim.world import World
from mdrlbt.testing import small_tree

ROOT = Path(__file__).resolve().parents[2]


def parked_names(tmp_path: Path, root: str) -> list[str]:
    """The names of the nodes that may park their tree when ``root`` is compiled."""
    blueprint = compile_tree(load_document(str(tree_file(tmp_path, "fire_rescue_1", root))))
    return [blueprint.nodes[index].name for index in blueprint.parkable]


def test_a_move_to_parks_below_nodes_that_only_pass_running_up(tmp_path: Path) -> None:
    root = """\
  Sequence:
    children:
      - Fallback:
          children:
            - TaskDone: {task: save_victim}
            - Inverter:
                child:
                  ForceSuccess:
                    child:
                      MoveTo: {name: deep, object: victim}
      - SequenceWithMemory:
          children:
            - MoveTo: {name: memory, object: fire}
      - KeepRunningUntilFailure:
          child:
            Repeat:
              num_cycles: "{cycles}"
              child:
                MoveTo: {name: kept, object: "{goal}"}
"""
    assert parked_names(tmp_path, root) == ["deep", "memory", "kept"]


@pytest.mark.parametrize(
    ("root", "why"),
    [
        (
            "  ReactiveSequence:\n    children:\n      - TaskDone: {task: save_victim}\n"
            "      - MoveTo: {name: m, object: victim}\n",
            "a reactive control ticks its conditions again",
        ),
        (
            "  Parallel:\n    children:\n      - MoveTo: {name: m, object: victim}\n"
            "      - AlwaysSuccess: {}\n",
            "a Parallel ticks its other children",
        ),
        (
            "  Timeout:\n    msec: 5000\n    child:\n      MoveTo: {name: m, object: victim}\n",
            "a Timeout reads the clock",
        ),
        (
            "  Sequence:\n    _while: 'true'\n    children:\n"
            "      - MoveTo: {name: m, object: victim}\n",
            "a _while above is checked on every tick",
        ),
        ("  MoveTo: {name: m, object: victim, _while: 'true'}\n", "so is its own _while"),
    ],
)
def test_a_move_to_does_not_park_where_a_tick_could_change_something(
    tmp_path: Path, root: str, why: str
) -> None:
    assert parked_names(tmp_path, root) == [], why


def test_learn_nodes_park_below_nodes_that_only_pass_running_up(tmp_path: Path) -> None:
    def parkable(text: str) -> list[str]:
        path = tmp_path / "tree.yaml"
        path.write_text(text, encoding="utf-8")
        blueprint = compile_tree(load_document(str(path)), learning_registry())
        return [blueprint.nodes[index].kind for index in blueprint.parkable]

    assert parkable(small_tree()) == ["Learn", "Learn"]
    reactive = small_tree().replace("  Sequence:", "  ReactiveSequence:")
    assert reactive != small_tree() and parkable(reactive) == []


def test_the_navigator_wakes_a_parked_tree_when_its_move_to_would_end(tmp_path: Path) -> None:
    world = World("fire_rescue_1", 2, seed=0)
    copies = Copies(world, tree_file(tmp_path, "fire_rescue_1", "  MoveTo: {object: victim}\n"))
    victim = world.object_index("victim")
    for copy in range(2):
        world.pose_agent(copy, (0.0, 0.0))
        world.move_object(copy, victim, (3.0, 0.0))
    assert copies.tick() == ["RUNNING", "RUNNING"]
    assert [tree.waker for tree in copies.trees] == [copies.navigator, copies.navigator]
    navigator = copies.navigator
    navigator.requested[:] = False
    assert navigator.wake(np.array([0, 1])).tolist() == [False, False]
    assert navigator.requested.tolist() == [True, True]  # renewed, as a tick would
    world.move_object(1, victim, (0.1, 0.0))  # within reach: its tick would succeed
    world.state.visible[0, victim] = False  # gone: its tick would succeed too
    assert navigator.wake(np.array([0, 1])).tolist() == [True, True]
    assert copies.tick() == ["SUCCESS", "SUCCESS"]
    assert [tree.waker for tree in copies.trees] == [None, None]


class ParkedCounter:
    """Counts the trees found parked at each measured step of ``loop``."""

    def __init__(self, loop: Any) -> None:
        self.loop, self.step, self.parked = loop, loop.measure_step, 0

    def measure_step(self) -> np.ndarray:
        self.parked += int((self.loop.parked_on >= 0).sum())
        return self.step()


def evaluate_both_ways(
    path: str, episodes: int, deterministic: bool = True
) -> list[tuple[Any, Any, int]]:
    """The log, the recording of its first 3 episodes and how many trees were found parked,
    with and without parking."""
    results = []
    for parking in (True, False):
        run = prepare_eval(path, 16, seed=5, deterministic=deterministic)
        if not parking:
            run.loop.wakers.clear()
        recorder = record(run, 3, path, seed=5, stochastic=not deterministic)
        counter = ParkedCounter(run.loop)
        run.loop.measure_step = counter.measure_step  # type: ignore[method-assign]
        log = run.loop.run(episodes)
        results.append((log, replace(recorder.recording(), created_us=0), counter.parked))
    return results


def assert_same_evaluations(path: str, deterministic: bool = True) -> None:
    (parked, parked_recording, count), (ticked, ticked_recording, none) = evaluate_both_ways(
        path, 24, deterministic
    )
    assert count > 0 and none == 0  # trees did park, and only with wakers
    for field in ("scores", "times", "completed", "wall_contacts", "violations"):
        assert np.array_equal(getattr(parked, field), getattr(ticked, field)), field
    # every status change and decision, step by step, as a Groot2 trace shows them
    assert pickle.dumps(parked_recording) == pickle.dumps(ticked_recording)


@pytest.mark.parametrize("tree", ["exp1_bt", "exp3_bt"])
def test_parking_changes_no_evaluation(tree: str) -> None:
    assert_same_evaluations(str(ROOT / "trees" / f"{tree}.yaml"))


@pytest.mark.parametrize("deterministic", [True, False], ids=["greedy", "stochastic"])
def test_parking_learn_nodes_changes_no_evaluation_of_a_trained_tree(
    deterministic: bool,
) -> None:
    run_dir = ROOT / "experiments" / "results" / "runs" / "exp1_bt_ppo" / "seed_0"
    assert_same_evaluations(str(run_dir), deterministic)


FETCH = "Learn: {brain: navigator, goal: reach, target: victim, max_steps: 12}\n"
LEARN_THEN_MOVE = small_tree(max_steps=12).replace(
    f"      - {FETCH}",
    f"      - ForceSuccess:\n          child:\n            {FETCH}"
    "      - MoveTo: {object: fire}\n",
)
"""A Learn node that gives up after 12 decisions, then a MoveTo, then another Learn node."""


def test_parking_changes_no_training(tmp_path: Path) -> None:
    path = tmp_path / "tree.yaml"
    path.write_text(LEARN_THEN_MOVE, encoding="utf-8")
    runs = []
    for parking in (True, False):
        run = prepare(path, 8, seed=2)
        if not parking:
            run.loop.wakers.clear()
        actions, parked, kinds = [], 0, set()
        for _ in range(400):
            run.loop.step()
            actions.append(run.loop.action_out.copy())
            parked += int((run.loop.parked_on >= 0).sum())
            kinds |= {type(tree.waker).__name__ for tree in run.loop.trees if tree.waker}
        assert kinds == {"Navigator", "ParkedSlots"}  # both kinds of leaf parked
        assert run.brains["navigator"].learner.updates > 2  # the policy moved meanwhile
        runs.append((np.array(actions), run.world.agent_xy.copy(), parked))
    (actions_parked, xy_parked, parked), (actions_ticked, xy_ticked, none) = runs
    assert parked > 0 and none == 0  # the trees did park, and only with wakers
    assert np.array_equal(actions_parked, actions_ticked)
    assert np.array_equal(xy_parked, xy_ticked)


def test_goals_settled_all_at_once_as_each_goal_says() -> None:
    from mdrlbt.run.scenario import GoalFactory, SimWorld

    world = World("fire_rescue_2", 8, seed=3)
    goals = GoalFactory(SimWorld(world))
    made = [
        goals(predicate, target, copy)
        for copy in range(8)
        for predicate, target in (
            ("reach", "victim"), ("hold", "extinguisher"), ("complete", ""), ("", ""),
        )
    ]  # fmt: skip
    rows = np.array([goal.row for goal in made])
    actions = np.random.default_rng(0).integers(0, 4, size=(40, 8))
    seen = set()
    for index, step in enumerate(actions):
        if index == 20:  # two copies reach the victim and the extinguisher
            for copy, name in ((0, "victim"), (1, "extinguisher")):
                xy = world.state.object_xy[copy, world.object_index(name)]
                world.pose_agent(copy, (float(xy[0]), float(xy[1])))
        world.set_actions(step)
        world.step()
        each = [goal.reached() or goal.impossible() for goal in made]
        assert goals.settled(rows).tolist() == each
        seen |= set(each)
    assert seen == {True, False}
