"""Wiring: brains from their settings, trees attached to them, and the episode runner.

``build_session`` is shared by training, evaluation and tests (with a fake world): it makes
one brain per declared brain, attaches every copy's tree (each learning node registers its
slot), builds each brain's learner for the slots it got, and returns the runner.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from mdrlbt.bt.tree import Tree
from mdrlbt.learning.brain import Brain, BrainKind, LearnerFactory
from mdrlbt.learning.episodes import DecisionSource, EpisodeRunner, ScenarioWorld
from mdrlbt.learning.runtime import (
    NO_REWARD_DEFAULTS,
    GoalFactory,
    LearningRuntime,
    ObserverFactory,
    RewardDefaults,
    attach_tree,
)
from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.transitions import ActionSpace


@dataclass(frozen=True)
class BrainSpec:
    """A brain with its sizes: ``space`` is the scenario's action space for action brains,
    one discrete choice per child for option brains."""

    name: str
    settings: BrainSettings
    kind: BrainKind
    space: ActionSpace
    world_obs_size: int


@dataclass
class Session:
    runtime: LearningRuntime
    brains: dict[str, Brain]
    trees: list[Tree]
    runner: EpisodeRunner


def make_runtime(
    specs: Sequence[BrainSpec],
    n_envs: int,
    times: np.ndarray,
    goal: GoalFactory,
    observer: ObserverFactory,
    reward_defaults: RewardDefaults = NO_REWARD_DEFAULTS,
) -> LearningRuntime:
    ledger = np.zeros(n_envs, dtype=np.float64)
    brains = {
        spec.name: Brain(
            spec.name, spec.settings, spec.kind, spec.space, spec.world_obs_size, ledger
        )
        for spec in specs
    }
    return LearningRuntime(brains, times, ledger, goal, observer, reward_defaults)


def build_session(
    world: ScenarioWorld,
    runtime: LearningRuntime,
    make_tree: Callable[[int], Tree],
    learners: Callable[[Brain], LearnerFactory],
    action_out: np.ndarray,
    max_episode_steps: int,
    answerers: Sequence[DecisionSource] = (),
) -> Session:
    """``make_tree(copy)`` builds copy ``copy``'s tree with a context carrying
    ``runtime.copy(copy)`` as ``context.learning``."""
    trees = [make_tree(copy) for copy in range(world.n_envs)]
    for tree in trees:
        attach_tree(tree)
    brains = runtime.brains
    for brain in brains.values():
        sink = action_out if brain.kind is BrainKind.ACTION else None
        brain.finalize(learners(brain), sink)
    runner = EpisodeRunner(
        world,
        trees,
        list(brains.values()),
        runtime.ledger,
        action_out,
        max_episode_steps,
        answerers,
    )
    return Session(runtime, brains, trees, runner)
