"""Learning composite nodes on the line world: order learning, masks, SMDP steps, rewards."""

from __future__ import annotations

from collections import Counter
from dataclasses import replace

import numpy as np
import pytest
from learning_fakes import (
    ArrayObserver,
    Fail,
    LineWorld,
    PointWorld,
    ReachedAfter,
    Spec,
    WalkTo,
    line_observer,
    recording,
    session,
    settings,
)

from mdrlbt.bt.sequences import Sequence
from mdrlbt.bt.timing import Timeout
from mdrlbt.learning.action_node import Learn
from mdrlbt.learning.brain_specs import BrainKind
from mdrlbt.learning.option_node import LearningFallback, LearningSequence
from mdrlbt.learning.transitions import SIGNALS
from mdrlbt.rl.transitions import ActionSpace

MOVE4 = ActionSpace(True, 4)
JOBS = [3, -1, 1]
"""From 0, visiting -1, 1, 3 (jobs 1, 2, 0) walks 5 units; the worst order walks 9."""
CHEAPEST = (1, 2, 0)
PLANNER = settings("ppo", buffer_size=96, batch_size=32, learning_rate=3e-3, num_epoch=4)


def planner_session(world: LineWorld, node: type, mode: str, children: list[Spec], **kw):
    tree = Spec(node, {"brain": "planner", "time_reward": -1.0, "mode": mode}, children)
    brains = {
        "planner": (kw.pop("brain_settings", PLANNER), BrainKind.OPTION, ActionSpace(True, 3))
    }
    return session(world, tree, brains, {"planner": line_observer(world)}, **kw)


def walks() -> list[Spec]:
    return [Spec(WalkTo, {"job": job}) for job in range(3)]


SAC_PLANNER = settings(
    "sac",
    batch_size=64,
    buffer_size=5000,
    learning_rate=3e-3,
    steps_per_update=4,
    buffer_init_steps=64,
)


@pytest.mark.parametrize(
    ("brain", "mode", "budget"),
    [(PLANNER, "step", 500), (PLANNER, "order", 500), (SAC_PLANNER, "step", 400)],
    ids=["ppo-step", "ppo-order", "sac-step"],
)
def test_option_node_learns_the_cheapest_child_order(brain, mode: str, budget: int) -> None:  # noqa: ANN001
    world = LineWorld(16, JOBS)
    run = planner_session(world, LearningSequence, mode, walks(), seed=3, brain_settings=brain)
    for _ in range(budget):
        run.loop.step()
    planner = run.brains["planner"]
    planner.learning, planner.deterministic = False, True
    trained = len(world.completed_orders) + 16  # episodes begun before the switch end first
    for _ in range(40):
        run.loop.step()
    print(run.trees[0])
    greedy = Counter(world.completed_orders[trained:])
    assert list(greedy) == [CHEAPEST]


@pytest.mark.parametrize("mode", ["step", "order"])
def test_masking_never_reruns_a_finished_child(mode: str) -> None:
    world = LineWorld(8, JOBS)
    run = planner_session(world, LearningSequence, mode, walks(), seed=1)
    for _ in range(150):
        run.loop.step()
    assert len(world.completed_orders) >= 40
    assert all(sorted(order) == [0, 1, 2] for order in world.completed_orders)


def test_fallback_tries_each_failing_child_once_then_fails() -> None:
    world = LineWorld(4, JOBS)
    children = [Spec(Fail), Spec(Fail), Spec(Fail)]
    run = planner_session(world, LearningFallback, "step", children, learners=recording())
    results = run.loop.step()
    assert results is not None
    assert results.succeeded.tolist() == [False] * 4
    learner = run.brains["planner"].learner
    actions = learner.column("actions").reshape(-1)
    slots = learner.column("slots")
    for slot in range(4):
        assert sorted(actions[slots == slot].tolist()) == [0, 1, 2]


def test_option_transition_spans_the_childs_control_steps() -> None:
    world = LineWorld(1, JOBS)
    run = planner_session(world, LearningSequence, "step", walks(), learners=recording())
    while world.resets == 0:
        run.loop.step()
    learner = run.brains["planner"].learner
    order = world.completed_orders[0]
    position, expected = 0, []
    for job in order:
        expected.append(abs(JOBS[job] - position))
        position = JOBS[job]
    steps = learner.column("steps")
    assert learner.column("actions").tolist() == list(order)
    assert steps.tolist() == expected
    gamma = PLANNER.reward_signals.extrinsic.gamma
    assert np.power(gamma, steps.astype(np.float64)).tolist() == [gamma**k for k in expected]
    # equation (11) for normal children: time_reward * seconds + success value
    assert learner.column("rewards").tolist() == [1.0 - k for k in expected]
    assert learner.column("terminated").tolist() == [False, False, True]


def test_choice_costs_no_control_step() -> None:
    world = LineWorld(1, [1, 2, 3])
    run = planner_session(world, LearningSequence, "step", walks())
    while world.resets == 0:
        run.loop.step()
    # one unit walked per step, three decisions that add no step, and the final tick that
    # sees the last arrival
    order = world.completed_orders[0]
    position, walked = 0, 0
    for job in order:
        walked += abs([1, 2, 3][job] - position)
        position = [1, 2, 3][job]
    assert run.loop.total_steps == walked + 1


def test_nested_options_decide_in_one_step() -> None:
    world = LineWorld(2, [1, 2, 3])
    inner = Spec(LearningSequence, {"brain": "inner", "mode": "step"}, walks())
    outer = Spec(Sequence, {}, [inner])
    brains = {
        "inner": (PLANNER, BrainKind.OPTION, ActionSpace(True, 3)),
    }
    run = session(world, outer, brains, {"inner": line_observer(world)})
    run.loop.step()
    assert world.goal.tolist() != [0, 0]
    assert run.loop.rounds_used == 1


def test_an_option_inside_an_option_decides_both_in_one_step() -> None:
    world = LineWorld(2, [1, 2, 3])
    inner = Spec(LearningSequence, {"brain": "inner"}, walks()[:2])
    outer = Spec(LearningSequence, {"brain": "outer"}, [inner, Spec(WalkTo, {"job": 2})])
    brains = {
        "outer": (PLANNER, BrainKind.OPTION, ActionSpace(True, 2)),
        "inner": (PLANNER, BrainKind.OPTION, ActionSpace(True, 2)),
    }
    observers = {"outer": line_observer(world), "inner": line_observer(world)}
    run = session(world, outer, brains, observers, learners=recording())
    run.loop.step()
    # both copies walk in the very first step, the outer and (if chosen) the inner option
    # having decided within it
    assert world.position.tolist() != [0, 0] and 0 not in world.goal.tolist()
    while world.resets < 2:
        run.loop.step()
    for copy, order in enumerate(world.completed_orders[:2]):
        assert sorted(order) == [0, 1, 2], copy
        assert abs(order.index(0) - order.index(1)) == 1  # the inner option's jobs run together
    outer_learner = run.brains["outer"].learner
    assert outer_learner.column("terminated").tolist().count(True) == 2


def test_timeout_over_an_option_truncates_its_open_decision() -> None:
    world = LineWorld(1, [5, -5, 9])
    option = Spec(LearningSequence, {"brain": "planner", "time_reward": -1.0}, walks())
    tree = Spec(Timeout, {"msec": 3000}, [option])
    brains = {"planner": (PLANNER, BrainKind.OPTION, ActionSpace(True, 3))}
    run = session(world, tree, brains, {"planner": line_observer(world)}, learners=recording())
    for _ in range(4):  # decisions at t = 0; the Timeout fires at t = 3 s
        run.loop.step()
    learner = run.brains["planner"].learner
    assert learner.column("truncated").tolist() == [True]
    assert learner.column("terminated").tolist() == [False]
    assert learner.column("steps").tolist() == [3.0]
    assert learner.column("rewards").tolist() == [0.0]  # the child never finished
    # the bootstrap state is the one at the halt: position 3 units along, no child finished
    assert learner.column("next_obs")[0, -3:].tolist() == [1.0, 1.0, 1.0]


def test_discounted_reward_mode_discounts_the_time_reward_within_each_child() -> None:
    world = LineWorld(1, JOBS)
    run = planner_session(world, LearningSequence, "step", walks(), learners=recording())
    run.trees[0].root.settings = replace(run.trees[0].root.settings, reward_mode="discounted")
    while world.resets == 0:
        run.loop.step()
    learner = run.brains["planner"].learner
    gamma = PLANNER.reward_signals.extrinsic.gamma
    steps = learner.column("steps").astype(int).tolist()
    expected = [1.0 - sum(gamma**j for j in range(k)) for k in steps]
    assert learner.column("rewards").tolist() == pytest.approx(expected, rel=1e-6)


def one_learning_child_session(world: PointWorld, learn: dict, option: dict, **planner):
    """An option over one ``Learn`` child that reaches its goal at its third step, each
    step costing 1, run until the episode ends."""
    navigator = settings("ppo", buffer_size=512, batch_size=128)
    child = Spec(Learn, {"brain": "nav", "goal": "reach", **learn})
    run = session(
        world,
        Spec(LearningSequence, {"brain": "planner", **option}, [child]),
        {
            "nav": (navigator, BrainKind.ACTION, MOVE4),
            "planner": (
                settings("ppo", buffer_size=512, batch_size=128, **planner),
                BrainKind.OPTION,
                ActionSpace(True, 1),
            ),
        },
        {"nav": ArrayObserver(world.obs), "planner": ArrayObserver(world.obs)},
        goal=lambda predicate, target, copy: ReachedAfter(world, 3.0),
        learners=recording(),
        reward_defaults=lambda goal: {"step_penalty": -1.0},
    )
    while run.loop.step() is None:
        pass
    return run


def test_discounted_reward_mode_discounts_a_learning_child_s_rewards_by_when_they_came() -> None:
    world = PointWorld(1, seed=4, speed=0.01)
    run = one_learning_child_session(
        world, {"success_reward": 8.0}, {"reward_mode": "discounted"}, gamma=0.5
    )
    # three steps at -1 each (discounted 1, .5, .25), then the success bonus at the third
    assert run.brains["planner"].learner.column("rewards").tolist() == [-1.75 + 0.25 * 8.0]


class ProgressingPointWorld(PointWorld):
    """A ``PointWorld`` whose copies move half a metre toward their targets every step."""

    def signal_totals(self) -> np.ndarray:
        counts = super().signal_totals()
        counts[:, SIGNALS.index("progress")] = 0.5 * self.time
        return counts


def test_an_option_counts_its_learning_child_s_rewards_but_not_its_progress_reward() -> None:
    world = ProgressingPointWorld(1, seed=4, speed=0.01)
    run = one_learning_child_session(world, {"success_reward": 8.0, "progress_reward": 2.0}, {})
    # the navigator learns from -1 and +1 of progress (2 per metre, half a metre) per step
    # and the success bonus at the third; the planner counts the -1s and the bonus only
    assert run.brains["nav"].learner.column("rewards").tolist() == [0.0, 0.0, 8.0]
    assert run.brains["planner"].learner.column("rewards").tolist() == [-3.0 + 8.0]
