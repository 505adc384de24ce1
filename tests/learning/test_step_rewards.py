"""Rewards a learning action node earns on the way: the scenario's defaults by goal, the
task reward of nodes whose goal spans the episode, and held decisions (``action_repeat``)."""

from __future__ import annotations

from pathlib import Path

import pytest
from learning_fakes import (
    ArrayObserver,
    PointWorld,
    ReachedAfter,
    Spec,
    recording,
    session,
    settings,
)

from mdrlbt.learning.action_node import Learn
from mdrlbt.learning.brain_specs import BrainKind
from mdrlbt.rl.transitions import ActionSpace

MOVE4 = ActionSpace(True, 4)
TREES = Path(__file__).resolve().parents[2] / "trees"


def one_copy(tree: Spec, seconds: float, brain=None, reward_defaults=None):  # noqa: ANN001, ANN201
    world = PointWorld(1, seed=4, speed=0.01)
    brain = brain or settings("ppo", buffer_size=512, batch_size=128)
    run = session(
        world,
        tree,
        {"nav": (brain, BrainKind.ACTION, MOVE4)},
        {"nav": ArrayObserver(world.obs)},
        goal=lambda predicate, target, copy: ReachedAfter(world, seconds),
        learners=recording(),
        reward_defaults=reward_defaults,
    )
    return world, run


def scenario_defaults(goal: str) -> dict[str, float]:
    spanning = {"task_reward": 0.5} if goal == "complete" else {}
    return {"step_penalty": -0.25, **spanning}


def test_a_complete_node_earns_the_task_reward_of_each_task_done_on_the_way() -> None:
    tree = Spec(Learn, {"brain": "nav", "goal": "complete", "success_reward": 2.0})
    world, run = one_copy(tree, 3.0, reward_defaults=scenario_defaults)
    run.loop.step()
    world.tasks[0] += 1  # a task completed in the second step
    run.loop.step()
    run.loop.step()
    results = run.loop.step()
    assert results is not None and results.succeeded.tolist() == [True]
    learner = run.brains["nav"].learner
    assert learner.column("rewards").tolist() == [-0.25, 0.25, 1.75]


def test_a_reach_node_takes_the_scenario_costs_but_no_task_reward() -> None:
    tree = Spec(Learn, {"brain": "nav", "goal": "reach", "target": "point"})
    world, run = one_copy(tree, 2.0, reward_defaults=scenario_defaults)
    run.loop.step()
    world.tasks[0] += 1
    run.loop.step()
    run.loop.step()
    learner = run.brains["nav"].learner
    assert learner.column("rewards").tolist() == [-0.25, 0.75]


def test_the_node_and_the_brain_win_over_the_scenario() -> None:
    brain = settings("ppo", buffer_size=512, batch_size=128, rewards={"task_reward": 3.0})
    tree = Spec(Learn, {"brain": "nav", "goal": "complete", "step_penalty": -0.5})
    world, run = one_copy(tree, 2.0, brain, reward_defaults=scenario_defaults)
    run.loop.step()
    world.tasks[0] += 1
    run.loop.step()
    run.loop.step()
    node = next(n for n in run.trees[0].nodes if isinstance(n, Learn))
    assert (node.settings.step_penalty, node.settings.task_reward) == (-0.5, 3.0)
    assert node.settings.success_reward == 1.0  # neither sets it: the node type's default
    assert run.brains["nav"].learner.column("rewards").tolist() == [-0.5, 3.5]


def test_action_repeat_holds_each_decision_for_its_steps() -> None:
    brain = settings("ppo", buffer_size=512, batch_size=128, action_repeat=3)
    tree = Spec(Learn, {"brain": "nav", "goal": "reach", "target": "point", "step_penalty": -1.0})
    world, run = one_copy(tree, 7.0, brain)
    actions = []
    for _ in range(8):
        run.loop.step()
        actions.append(int(world.actions[0]))
    learner = run.brains["nav"].learner
    assert learner.acts == 3  # at steps 1, 4 and 7
    assert actions[0:3] == [actions[0]] * 3 and actions[3:6] == [actions[3]] * 3
    assert learner.column("steps").tolist() == [3, 3, 1]
    assert learner.column("rewards").tolist() == [-3.0, -3.0, 0.0]
    assert learner.column("terminated").tolist() == [False, False, True]


def test_scenario_rewards_follow_the_task_file() -> None:
    from mdrlbt.run.scenario import ScenarioRewards
    from mdrlbt.sim.world import World

    defaults = ScenarioRewards(World("fire_rescue_2", 1))
    assert defaults("complete") == {
        "step_penalty": -0.001,
        "wall_penalty": -0.1,
        "violation_penalty": -0.1,
        "task_reward": 1.0,
        "item_reward": 0.5,
        "success_reward": 1.0,
    }
    assert defaults("reach") == {
        "step_penalty": -0.001,
        "wall_penalty": -0.1,
        "violation_penalty": -0.1,
        "progress_reward": 0.75 / 7.5,  # PROGRESS_PER_HALF_EXTENT over the arena's 7.5 m
    }


def test_a_task_file_sets_the_progress_reward_of_nodes_with_a_target() -> None:
    from types import SimpleNamespace

    from mdrlbt.run.scenario import ScenarioRewards
    from mdrlbt.sim.task_config import RewardSpec

    world = SimpleNamespace(config=SimpleNamespace(reward=RewardSpec(progress=0.3)), scale=5.0)
    defaults = ScenarioRewards(world)  # type: ignore[arg-type]
    assert defaults("hold")["progress_reward"] == 0.3
    assert "progress_reward" not in defaults("complete")  # no target: nothing to approach
    assert "progress_reward" not in defaults("")


def test_progress_is_the_distance_closed_toward_the_target_set_when_the_step_began() -> None:
    import numpy as np

    from mdrlbt.run.scenario import SimWorld
    from mdrlbt.sim.world import World

    world = World("fire_rescue_1", 2, seed=3, nthread=1)
    sim = SimWorld(world)
    sim.reset()
    victim = world.object_index("victim")
    world.set_target(0, victim)  # copy 1 has no target: no progress
    distance = [np.hypot(*(world.state.object_xy[0, victim] - world.agent_xy[0]))]
    for _ in range(20):
        world.set_actions(np.array([0, 0]))  # forward
        sim.step()
        distance.append(np.hypot(*(world.state.object_xy[0, victim] - world.agent_xy[0])))
    progress = sim.signal_totals()[:, 4]
    assert progress[0] == pytest.approx(distance[0] - distance[-1])
    assert progress[0] != 0.0 and progress[1] == 0.0
    sim.reset(np.array([0]))
    assert sim.signal_totals()[0, 4] == 0.0  # counted per episode


def test_progress_is_measured_only_for_a_brain_rewarded_for_it(tmp_path: Path) -> None:
    from mdrlbt.run.prepare import prepare

    paper = (TREES / "exp1_bt_ppo.yaml").read_text()
    shaped = tmp_path / "shaped.yaml"
    shaped.write_text(paper.replace("progress_reward: 0.0", "progress_reward: 0.1"))
    assert prepare(shaped, 2, seed=0).sim.measures_progress
    assert not prepare(TREES / "exp1_bt_ppo.yaml", 2, seed=0).sim.measures_progress
