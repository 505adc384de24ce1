"""The episode loop: one control step of every copy, and how episodes end and restart.

One control step (DESIGN.md, "Execution with learning nodes"), the same for training and
evaluation (``EpisodeLoop.tick`` and ``_advance``):

1. every brain starts a new control step; the tree of every copy whose episode counts is
   ticked once (learning nodes register decision requests and return RUNNING);
2. option brains answer their requests (one batched ``act`` each) and the trees of the
   copies whose option node just received its choice are ticked again, at the same simulated
   time, so that choosing a child never costs the copy a step; this repeats while new option
   requests appear, at most ``max_rounds`` times (nested options need one round per level,
   and a child that finishes at once needs another; requests left after the last round are
   answered too, and the tree takes its choice on the next control step); then every brain
   answers what is left (action brains: the copies' controls for this step);
3. a copy whose root returned SUCCESS or FAILURE is marked finished (its clock stops);
4. scripted answerers (the ``Navigator`` of ``MoveTo``) write their actions, the actions
   become the controls and the world steps;
5. while learning, the per-step rewards (costs, and the signals of ``SIGNALS``: new wall
   contacts, broken rules, completed tasks, picked items, progress toward the target) go
   to the learning nodes that acted.

In step 1 a tree that a waiting leaf parked (``Tree.park``: a ``MoveTo`` on its way or a
``Learn`` deciding, below nodes that only pass RUNNING up) is ticked only when its waker (the
navigator, the brain's ``ParkedSlots``) says the tick would change something; otherwise the
waker renews the leaf's request, which is all the tick would have done. Parking changes no
result (with ``wakers`` cleared every tree is ticked).

A tree ticked again in step 2 re-runs, at the same simulated time, whatever its parents tick
before the option node: conditions, reactive re-checks and decorators see an unchanged world
and give the same answers; learning action nodes ask only once per control step. A node
with a side effect per tick (a script incrementing a counter) placed before an option node
would see it twice in such a step.

The two jobs count episodes differently:

- training (``step``): every copy plays all the time. A copy's episode ends when its tree's
  root returns SUCCESS or FAILURE (score and time are taken at that tick), at the world's
  time limit, or after ``max_episode_steps``; its tree is halted (running learning nodes end
  truncated), every closed transition goes to the learners, and the copy is reset in place,
  so its tree starts again on the next step.
- evaluation (``run``): exactly ``episodes`` episodes, without favouring short ones.
  The run plays episodes ``first_episode`` to ``first_episode + episodes - 1``, every one to
  its end (the world finishes it: tree done, every task done, or the time limit); each draws
  its placement and every other random number from (seed, episode index)
  (``sim.episode_seeds``). Results are stored by episode index, so the same tree and seed give
  the same number for every episode whatever the copy count, and two trees evaluated with
  one seed are paired episode by episode. A copy with no episode left to start stops
  counting: its tree is no longer ticked.

Trees with learning nodes are halted and reused when their copy restarts (their nodes own
slots of the brains); trees of normal nodes are built anew (``rebuild``), so each episode
starts with a fresh blackboard.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

from mdrlbt.bt.status import RUNNING, Status
from mdrlbt.bt.tree import Tree
from mdrlbt.learning.brains import Brain
from mdrlbt.learning.option_brain import OptionBrain
from mdrlbt.learning.transitions import SIGNALS, RewardLedger

DEFAULT_MAX_ROUNDS = 8


class DecisionSource(Protocol):
    """Answers scripted requests (``MoveTo``'s navigator) between the ticks and the step."""

    def answer(self) -> None: ...


@runtime_checkable
class Waker(Protocol):
    """Whom waiting leaves park their trees on (``Tree.park``): the ``Navigator`` of
    ``MoveTo``, a brain's ``ParkedSlots`` for ``Learn``."""

    def wake(self, copies: npt.NDArray[np.intp]) -> npt.NDArray[np.bool_]:
        """Of ``copies`` (parked on this waker), those whose tree must be ticked now; the
        requests of the others are renewed as their ticks would renew them."""
        ...

    def ticked(self) -> None:
        """The woken trees were ticked (renewed requests may now be put in order)."""
        ...


class ScenarioWorld(Protocol):
    """What the loop needs of a world of ``n_envs`` copies (arrays over copies)."""

    n_envs: int

    def set_actions(self, actions: np.ndarray) -> None: ...

    def step(self) -> None: ...

    def reset(self, copies: np.ndarray) -> None: ...

    def mark_finished(self, mask: np.ndarray) -> None: ...

    def times(self) -> np.ndarray:
        """Simulated seconds of each copy's episode."""
        ...

    def scores(self) -> np.ndarray: ...

    def signal_totals(self) -> np.ndarray:
        """(n_envs, len(SIGNALS)): each copy's total of every rewarded signal in its episode
        so far (``EVENTS`` counts, which only grow within an episode, then progress)."""
        ...

    def timed_out(self) -> np.ndarray: ...


class MeasuredWorld(ScenarioWorld, Protocol):
    """What ``run`` reads besides: the episode state and the episode numbering."""

    state: Any
    episode: npt.NDArray[np.int64]
    """The index of every copy's current episode."""

    def reset(self, copies: np.ndarray, first_episode: int | None = None) -> None:
        """Start the next episodes (from ``first_episode`` on when given) in ``copies``."""


@dataclass(frozen=True, slots=True)
class EpisodeResults:
    """Training episodes that ended in one control step (one entry per copy)."""

    copies: np.ndarray
    scores: np.ndarray
    times: np.ndarray
    succeeded: np.ndarray
    timed_out: np.ndarray
    """Ended at the time limit, the tree still running."""


@dataclass(frozen=True)
class EpisodeLog:
    """Every measured episode's results, in episode order."""

    scores: npt.NDArray[np.float64]
    times: npt.NDArray[np.float64]
    completed: npt.NDArray[np.bool_]
    """Whether every task the episode required was done."""
    wall_contacts: npt.NDArray[np.int64]
    violations: npt.NDArray[np.int64]
    """(E, 3) broken rules by kind: hazard, wrong item, order (``task_rules.VIOLATIONS``)."""


def finished(statuses: np.ndarray) -> np.ndarray:
    """Mask of copies whose root returned SUCCESS or FAILURE."""
    return (statuses == Status.SUCCESS) | (statuses == Status.FAILURE)


class EpisodeWatch(Protocol):
    """Told of every measured step and of episodes starting and ending while it is not
    ``done`` (``mdrlbt.recording.episode_recorder.EpisodeRecorder``)."""

    done: bool

    def started(self, copies: npt.NDArray[np.intp]) -> None: ...

    def before_tick(self) -> None: ...

    def after_step(self, statuses: np.ndarray) -> None: ...

    def ended(self, copies: npt.NDArray[np.intp]) -> None: ...


class EpisodeLoop:
    def __init__(
        self,
        world: ScenarioWorld,
        trees: Sequence[Tree],
        brains: Sequence[Brain],
        action_out: np.ndarray,
        max_episode_steps: int,
        answerers: Sequence[DecisionSource] = (),
        ledger: RewardLedger | None = None,
        rebuild: Callable[[int], Tree] | None = None,
        learning: bool = True,
        max_rounds: int = DEFAULT_MAX_ROUNDS,
    ) -> None:
        self.world = world
        self.trees = list(trees)
        self.brains = list(brains)
        self.option_brains = [b for b in self.brains if isinstance(b, OptionBrain)]
        self.action_out = action_out
        self.max_episode_steps = max_episode_steps
        self.answerers = list(answerers)
        self.ledger = ledger
        self.rebuild = rebuild
        self.learning = learning
        """Route the per-step rewards to the brains (off when evaluating: nothing learns)."""
        self.max_rounds = max_rounds
        parkings = [brain.parking for brain in self.brains if brain.parking is not None]
        self.wakers = [known for known in [*self.answerers, *parkings] if isinstance(known, Waker)]
        """Whom parked trees wait on (answerers, brains' parkings); cleared, every tree is
        ticked on every step (the same results, more slowly)."""
        n = world.n_envs
        self.parked_on = np.full(n, -1, dtype=np.int8)
        """Each copy's waker (an index into ``wakers``) while its tree is parked, else -1."""
        self.copies = np.arange(n)
        self.statuses = np.zeros(n, dtype=np.int8)
        self.rounds_used = 0
        self.counting = np.ones(n, dtype=bool)
        """Copies whose episodes are ticked and counted (``run`` stops the spare ones)."""
        self.episode_steps = np.zeros(n, dtype=np.int64)
        self._totals = world.signal_totals().copy() if learning else None
        self._onsets = np.zeros((n, len(SIGNALS)))
        self.recorder: EpisodeWatch | None = None
        """Records measured episodes while it is not ``done`` (``run`` calls it)."""
        self.total_steps = 0
        """Control steps summed over copies (training's step counter, as ML-Agents')."""
        self.steps = 0
        """Control steps taken."""

    # -- one control step --------------------------------------------------------------------
    def tick(self, copies: np.ndarray) -> np.ndarray:
        """Tick the trees of ``copies`` (indices) for one control step and answer every
        decision request; returns every copy's last root status (``Status`` values)."""
        for brain in self.brains:
            brain.new_control_step()
        if self.wakers:
            self._tick_trees(self._awake(copies))
            for waker in self.wakers:
                waker.ticked()
        else:
            self._tick_trees(copies)
        self.rounds_used = 0
        for _ in range(self.max_rounds):
            again = self._answer_options()
            if again is None:
                break
            self.rounds_used += 1
            self._tick_trees(again)
        for brain in self.brains:
            brain.answer()
        return self.statuses

    def _awake(self, copies: np.ndarray) -> np.ndarray:
        """``copies`` less those whose tree stays parked this step (their wakers renewed their
        requests)."""
        parked_on = self.parked_on
        waiting = copies[parked_on[copies] >= 0]
        if len(waiting) == 0:
            return copies
        resting = np.zeros(len(parked_on), dtype=bool)
        for index, waker in enumerate(self.wakers):
            mine = waiting[parked_on[waiting] == index]
            if len(mine):
                resting[mine[~waker.wake(mine)]] = True
        return copies[~resting[copies]]

    def _tick_trees(self, copies: np.ndarray) -> None:
        """Tick the trees of ``copies`` once each, noting which of them parked."""
        trees, statuses, parked_on, wakers = self.trees, self.statuses, self.parked_on, self.wakers
        parked_on[copies] = -1
        for copy in copies.tolist():
            tree = trees[copy]
            status = tree.tick_once()
            statuses[copy] = status
            waker = tree.waker
            if waker is not None and status is RUNNING:
                for index, known in enumerate(wakers):
                    if known is waker:
                        parked_on[copy] = index

    def _answer_options(self) -> np.ndarray | None:
        answered: list[np.ndarray] = []
        for brain in self.option_brains:
            if brain.has_requests:
                slots = brain.answer()
                if slots.size:
                    answered.append(brain.slot_copy[slots])
        if not answered:
            return None
        return np.unique(np.concatenate(answered))

    def _advance(self) -> None:
        """The actions of this control step become the controls; the world steps; while
        learning, the per-step rewards go to the brains."""
        world = self.world
        for answerer in self.answerers:
            answerer.answer()
        world.set_actions(self.action_out)
        world.step()
        self.steps += 1
        if self.learning:
            onsets = self._onsets
            totals = world.signal_totals()
            np.subtract(totals, self._totals, out=onsets)
            self._totals[:] = totals
            for brain in self.brains:
                brain.after_world_step(onsets)

    # -- training ------------------------------------------------------------------------------
    def step(self) -> EpisodeResults | None:
        """One control step of every copy; returns the episodes that ended in it, if any
        (their copies are restarted)."""
        world = self.world
        statuses = self.tick(self.copies)
        tree_done = finished(statuses)
        if tree_done.any():
            world.mark_finished(tree_done)
            done_scores = world.scores()[tree_done]
            done_times = world.times()[tree_done]
        self._advance()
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
        self.end_episodes(copies)
        self.begin_episodes(copies)
        done = tree_done[copies]
        return EpisodeResults(copies, scores[copies], times[copies], succeeded & done, ~done)

    def end_episodes(self, copies: np.ndarray) -> None:
        """Halt the trees of ``copies`` (their running learning nodes end truncated) and hand
        every closed transition to the learners; trees of normal nodes are built anew."""
        trees = self.trees
        self.parked_on[copies] = -1
        if self.rebuild is not None:
            for copy in copies.tolist():
                trees[copy] = self.rebuild(copy)
        else:
            for copy in copies.tolist():
                trees[copy].halt()
        for brain in self.brains:
            brain.flush()

    def begin_episodes(self, copies: np.ndarray, first_episode: int | None = None) -> None:
        """Reset ``copies`` in place (the next episodes, from ``first_episode`` on when given);
        their trees start again on the next step."""
        if first_episode is None:
            self.world.reset(copies)
        else:
            self.world.reset(copies, first_episode=first_episode)  # type: ignore[call-arg]
        if self.ledger is not None:
            self.ledger.clear(copies)
        self.episode_steps[copies] = 0
        if self._totals is not None:
            self._totals[copies] = self.world.signal_totals()[copies]

    # -- evaluation ----------------------------------------------------------------------------
    def measure_step(self) -> npt.NDArray[np.intp]:
        """One control step of the counting copies; returns those whose episode ended (their
        results are in the world's state until they are reset)."""
        world, counting = self.world, self.counting
        recorder = self._recording()
        if recorder is not None:
            recorder.before_tick()
        statuses = self.tick(np.flatnonzero(counting))
        done_by_tree = finished(statuses) & counting
        if done_by_tree.any():
            world.mark_finished(done_by_tree)
        self._advance()
        if recorder is not None:
            recorder.after_step(statuses)
        return np.flatnonzero(counting & world.state.finished)  # type: ignore[attr-defined]

    def _recording(self) -> EpisodeWatch | None:
        recorder = self.recorder
        return None if recorder is None or recorder.done else recorder

    def run(
        self,
        episodes: int,
        on_progress: Callable[[int], None] | None = None,
        first_episode: int = 0,
    ) -> EpisodeLog:
        """Play episodes ``first_episode`` to ``first_episode + episodes - 1`` over the
        world's copies (see the module docstring); results in episode order."""
        world: Any = self.world
        n = world.n_envs
        if episodes < 1:
            raise ValueError(f"episodes must be at least 1, got {episodes}")
        if first_episode < 0:
            raise ValueError(f"first_episode must be at least 0, got {first_episode}")
        everyone = np.arange(n)
        self.end_episodes(everyone)
        self.begin_episodes(everyone, first_episode=first_episode)
        if (recorder := self._recording()) is not None:
            recorder.started(everyone)
        started = min(n, episodes)
        self.counting[:] = everyone < started
        scores = np.empty(episodes)
        times = np.empty(episodes)
        completed = np.empty(episodes, dtype=bool)
        walls = np.empty(episodes, dtype=np.int64)
        violations = np.empty((episodes, world.state.violations.shape[1]), dtype=np.int64)
        recorded = 0
        state = world.state
        while recorded < episodes:
            ended = self.measure_step()
            if len(ended) == 0:
                continue
            slots = world.episode[ended] - first_episode
            scores[slots] = world.scores()[ended]
            times[slots] = state.time[ended]
            completed[slots] = state.succeeded[ended]
            walls[slots] = state.wall_contacts[ended]
            violations[slots] = state.violations[ended]
            recorded += len(ended)
            if (recorder := self._recording()) is not None:
                recorder.ended(ended)
            more = min(len(ended), episodes - started)
            self.counting[ended[more:]] = False
            if more:
                again = ended[:more]
                self.end_episodes(again)
                self.begin_episodes(again)  # they take the next episodes, in copy order
                if (recorder := self._recording()) is not None:
                    recorder.started(again)
                started += more
            if on_progress is not None:
                on_progress(recorded)
        return EpisodeLog(scores, times, completed, walls, violations)
