"""Episodes of every copy: tick the trees, step the world, route rewards, restart finished ones.

One ``EpisodeRunner.step`` is one control step of all copies (DESIGN.md, "Execution with
learning nodes"): the trees are ticked and every decision answered (``ControlLoop``, then
scripted answerers such as the navigator of ``MoveTo``), the actions become the controls,
the world steps, and the per-step rewards (costs, and the events of ``EVENTS``: new wall
contacts, broken rules, completed tasks, picked items) go to the learning nodes that acted. A copy's
episode ends when its tree's root returns SUCCESS or FAILURE (score and time are taken at
that tick) or at the time limit; the tree is halted (running learning nodes end truncated)
and the copy is reset in place, so its tree starts again on the next step.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from mdrlbt.bt.status import Status
from mdrlbt.bt.tree import Tree
from mdrlbt.learning.brain import EVENTS, Brain
from mdrlbt.learning.control_loop import ControlLoop, finished


class DecisionSource(Protocol):
    """Answers scripted requests (``MoveTo``'s navigator) between the ticks and the step."""

    def answer(self) -> None: ...


class ScenarioWorld(Protocol):
    """What the episode runner needs of a world of ``n_envs`` copies (arrays over copies)."""

    n_envs: int

    def set_actions(self, actions: np.ndarray) -> None: ...

    def step(self) -> None: ...

    def reset(self, copies: np.ndarray) -> None: ...

    def mark_finished(self, mask: np.ndarray) -> None: ...

    def times(self) -> np.ndarray:
        """Simulated seconds of each copy's episode."""
        ...

    def scores(self) -> np.ndarray: ...

    def event_counts(self) -> np.ndarray:
        """(n_envs, len(EVENTS)): each copy's count of every rewarded event in its episode so
        far (counts that only grow within an episode)."""
        ...

    def timed_out(self) -> np.ndarray: ...


@dataclass(frozen=True, slots=True)
class EpisodeResults:
    """Episodes that ended in one control step (one entry per copy)."""

    copies: np.ndarray
    scores: np.ndarray
    times: np.ndarray
    succeeded: np.ndarray
    timed_out: np.ndarray
    """Ended at the time limit, the tree still running."""


class EpisodeRunner:
    def __init__(
        self,
        world: ScenarioWorld,
        trees: Sequence[Tree],
        brains: Sequence[Brain],
        ledger: np.ndarray,
        action_out: np.ndarray,
        max_episode_steps: int,
        answerers: Sequence[DecisionSource] = (),
    ) -> None:
        self.world = world
        self.trees = list(trees)
        self.brains = list(brains)
        self.loop = ControlLoop(trees, brains)
        self.ledger = ledger
        self.action_out = action_out
        self.max_episode_steps = max_episode_steps
        self.answerers = list(answerers)
        self.copies = np.arange(world.n_envs)
        self.episode_steps = np.zeros(world.n_envs, dtype=np.int64)
        self._counts = world.event_counts().astype(np.float64)
        self._onsets = np.zeros((world.n_envs, len(EVENTS)))
        self.total_steps = 0

    def step(self) -> EpisodeResults | None:
        """One control step of every copy; returns the episodes that ended in it, if any."""
        world = self.world
        statuses = self.loop.tick(self.copies)
        tree_done = finished(statuses)
        if tree_done.any():
            world.mark_finished(tree_done)
            done_scores = world.scores()[tree_done]
            done_times = world.times()[tree_done]
        for answerer in self.answerers:
            answerer.answer()
        world.set_actions(self.action_out)
        world.step()
        onsets = self._onsets
        np.subtract(world.event_counts(), self._counts, out=onsets)
        self._counts += onsets
        for brain in self.brains:
            brain.after_world_step(onsets)
        self.episode_steps += 1
        self.total_steps += world.n_envs
        out_of_time = world.timed_out() | (self.episode_steps >= self.max_episode_steps)
        ended = tree_done | out_of_time
        if not ended.any():
            return None
        scores = world.scores().copy()
        times = world.times().copy()
        if tree_done.any():
            scores[tree_done] = done_scores
            times[tree_done] = done_times
        copies = np.flatnonzero(ended)
        succeeded = statuses[copies] == Status.SUCCESS
        self._restart(copies)
        done = tree_done[copies]
        return EpisodeResults(copies, scores[copies], times[copies], succeeded & done, ~done)

    def _restart(self, copies: np.ndarray) -> None:
        self.end_episodes(copies)
        self.begin_episodes(copies)

    def end_episodes(self, copies: np.ndarray) -> None:
        """Halt the trees of ``copies`` (their running learning nodes end truncated) and hand
        every closed transition to the learners."""
        for copy in copies.tolist():
            self.trees[copy].halt()
        for brain in self.brains:
            brain.flush()

    def begin_episodes(self, copies: np.ndarray) -> None:
        """Reset ``copies`` in place; their trees start again on the next step."""
        self.world.reset(copies)
        self.ledger[copies] = 0.0
        self.episode_steps[copies] = 0
        self._counts[copies] = self.world.event_counts()[copies]
