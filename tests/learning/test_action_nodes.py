"""Learning action nodes on the point world: learning, pooled brains, frozen brains, halts."""

from __future__ import annotations

import numpy as np
import torch
from learning_fakes import (
    ArrayObserver,
    PointGoal,
    PointWorld,
    ReachedAfter,
    Spec,
    recording,
    session,
    settings,
)

from mdrlbt.bt.decorators import ForceSuccess
from mdrlbt.bt.sequences import Sequence
from mdrlbt.bt.timing import Timeout
from mdrlbt.learning.action_node import Learn
from mdrlbt.learning.brain_specs import BrainKind
from mdrlbt.rl.transitions import ActionSpace

MOVE4 = ActionSpace(True, 4)
NAVIGATOR = settings(
    "ppo", buffer_size=512, batch_size=128, learning_rate=1e-3, num_epoch=4, beta=0.01
)


def learn(**ports: object) -> Spec:
    base = {"brain": "nav", "goal": "reach", "target": "point", "success_reward": 1.0}
    return Spec(Learn, {**base, **ports})


def point_session(world: PointWorld, tree: Spec, brain=NAVIGATOR, **kw):  # noqa: ANN001, ANN201
    return session(
        world,
        tree,
        {"nav": (brain, BrainKind.ACTION, MOVE4)},
        {"nav": ArrayObserver(world.obs)},
        goal=lambda predicate, target, copy: PointGoal(world, copy),
        max_episode_steps=40,
        **kw,
    )


def test_learn_node_learns_to_reach_the_target_within_budget() -> None:
    world = PointWorld(16, seed=0)
    run = point_session(world, learn(step_penalty=-0.01, wall_penalty=-0.05))
    outcomes: list[bool] = []
    for _ in range(900):
        results = run.loop.step()
        if results is not None:
            outcomes.extend(results.succeeded.tolist())
    print(run.trees[0])
    assert np.mean(outcomes[-100:]) >= 0.9
    assert run.brains["nav"].learner.updates >= 20


def test_two_learn_nodes_pool_their_steps_in_one_brain() -> None:
    world = PointWorld(4, seed=1)
    first, second = learn(max_steps=3), learn(max_steps=5)
    tree = Spec(Sequence, {}, [Spec(ForceSuccess, {}, [first]), Spec(ForceSuccess, {}, [second])])
    run = point_session(world, tree, learners=recording())
    for _ in range(30):
        run.loop.step()
    brain = run.brains["nav"]
    brain.flush()
    learner = brain.learner
    slots = learner.column("slots")
    assert brain.slot_count == 8
    assert sorted(set(slots.tolist())) == list(range(8))
    assert learner.steps == slots.shape[0] == learner.inner.buffer.size
    per_slot = np.bincount(slots, minlength=8)
    # each copy's first node owns the even slot; its option lasts at most 3 decisions
    assert per_slot[0::2].max() <= 3 * 30 and per_slot[1::2].max() <= 5 * 30
    assert per_slot.sum() == learner.steps


def test_frozen_brain_keeps_its_weights() -> None:
    world = PointWorld(4, seed=2)
    frozen = settings("ppo", buffer_size=32, batch_size=16, frozen=True)
    run = point_session(world, learn(), brain=frozen)
    learner = run.brains["nav"].learner
    before = weights(learner)
    for _ in range(100):
        run.loop.step()
    after = weights(learner)
    assert learner.updates == 0
    assert before.keys() == after.keys()
    assert all(torch.equal(before[k], after[k]) for k in before)


def weights(learner) -> dict[str, torch.Tensor]:  # noqa: ANN001
    return {
        f"{part}.{key}": value.clone()
        for part, module in learner.modules().items()
        if isinstance(module, torch.nn.Module)
        for key, value in module.state_dict().items()
    }


def test_timeout_halt_ends_the_option_truncated() -> None:
    world = PointWorld(1, seed=3, speed=0.01)
    tree = Spec(Timeout, {"msec": 3000}, [learn()])
    run = point_session(world, tree, learners=recording())
    # decisions at t = 0, 1, 2 s; at t = 3 s the Timeout halts the node
    for _ in range(4):
        run.loop.step()
    run.brains["nav"].flush()
    learner = run.brains["nav"].learner
    assert learner.column("truncated").tolist() == [False, False, True]
    assert learner.column("terminated").tolist() == [False, False, False]
    assert learner.column("steps").tolist() == [1.0, 1.0, 1.0]


def test_max_steps_fails_the_node_truncated() -> None:
    world = PointWorld(1, seed=3, speed=0.01)
    run = point_session(world, learn(max_steps=2), learners=recording())
    results = run.loop.step(), run.loop.step(), run.loop.step()
    assert [r is None for r in results] == [True, True, False]
    assert results[2].succeeded.tolist() == [False]
    learner = run.brains["nav"].learner
    assert learner.column("truncated").tolist() == [False, True]


def run_until_reached_after_two_seconds(tree: Spec, brain=NAVIGATOR):  # noqa: ANN001, ANN201
    """One copy whose goal holds after 2 s, stepped until its option ends with SUCCESS."""
    world = PointWorld(1, seed=4, speed=0.01)
    run = session(
        world,
        tree,
        {"nav": (brain, BrainKind.ACTION, MOVE4)},
        {"nav": ArrayObserver(world.obs)},
        goal=lambda predicate, target, copy: ReachedAfter(world, 2.0),
        learners=recording(),
    )
    results = [run.loop.step() for _ in range(3)]
    assert results[2] is not None and results[2].succeeded.tolist() == [True]
    return run


def test_success_adds_the_bonus_to_a_terminal_transition() -> None:
    run = run_until_reached_after_two_seconds(learn(success_reward=2.0, step_penalty=-0.5))
    learner = run.brains["nav"].learner
    assert learner.column("terminated").tolist() == [False, True]
    assert learner.column("rewards").tolist() == [-0.5, 1.5]
    assert run.runtime.ledger.earned.tolist() == [0.0]  # cleared by the reset


def test_reward_constants_come_from_the_node_then_the_brain_then_the_defaults() -> None:
    shared = {"success_reward": 3.0, "step_penalty": -0.25, "failure_reward": -2.0}
    brain = settings("ppo", buffer_size=512, batch_size=128, rewards=shared)
    spec = Spec(Learn, {"brain": "nav", "goal": "reach", "target": "point", "step_penalty": -0.5})
    run = run_until_reached_after_two_seconds(spec, brain)
    assert run.brains["nav"].learner.column("rewards").tolist() == [-0.5, 2.5]
    node = next(n for n in run.trees[0].nodes if isinstance(n, Learn))
    assert (node.settings.failure_reward, node.settings.wall_penalty) == (-2.0, 0.0)
