"""A brain's transitions: the open one of every slot with the rewards it gathers, the closed
ones staged for the learner, and the per-copy ledger of what learning action nodes earn.

- ``OpenTransitions``: a slot (one learning node in one copy) has at most one open
  transition: the observation, action, log-probability and mask of its last decision, the
  control step it was made in, and the reward and control steps accumulated since (an SMDP
  transition: the learner discounts it by ``gamma**steps``). An action brain's slots earn
  their node's ``StepRewards`` after every control step (``earn``: one numpy pass for all
  slots); option nodes add a child's reward when it finishes. ``returns`` are the rewards of
  an option's closed transitions summed until the option ends, for the mean return a run
  logs.
- ``StagedTransitions``: what the brain closes is copied column-wise into preallocated
  arrays and handed to the learner as one ``Transitions`` batch per answer round, where
  each slot appears at most once (the learner's GAE follows each slot's transitions in
  batch order).
- ``RewardLedger``: everything the learning action nodes of a copy earned since its episode
  began; an option node reads from it the learned reward of a child that learns (equation
  11 of the paper). It is written only through its methods: action brains credit what their
  nodes earn, the episode loop clears a copy whose episode begins.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mdrlbt.rl.buffers import TransitionStore
from mdrlbt.rl.transitions import ActionSpace, Transitions

EVENTS = ("wall_contact", "rule_break", "task_completed", "item_picked")
"""Events of a copy's episode that earn learning action nodes a reward (counts)."""
SIGNALS = (*EVENTS, "progress")
"""What learning action nodes are rewarded for after a control step, in the column order of
the world's ``signal_totals``: the ``EVENTS`` counted, and the metres the copy moved toward
its current target (negative when it moved away)."""


@dataclass(frozen=True, slots=True)
class StepRewards:
    """Reward a learning action node gets after every control step it acted in (negative
    values are costs): ``per_step`` always, and per event of its copy in that step:
    ``wall_contact`` per new wall contact, ``rule_break`` per broken rule of the scenario,
    ``task_completed`` per task done and ``item_picked`` per item picked up; ``progress`` per
    metre its copy moved toward its target."""

    per_step: float = 0.0
    wall_contact: float = 0.0
    rule_break: float = 0.0
    task_completed: float = 0.0
    item_picked: float = 0.0
    progress: float = 0.0

    def per_signal(self) -> tuple[float, ...]:
        return tuple(getattr(self, name) for name in SIGNALS)


NO_STEP_REWARDS = StepRewards()


class OpenTransitions:
    """``slot_copy`` is each slot's copy; ``step_rewards`` what each slot's node earns per
    control step (none for option nodes: their rewards come from their children)."""

    def __init__(
        self,
        slots: int,
        obs_size: int,
        space: ActionSpace,
        slot_copy: np.ndarray,
        step_rewards: Sequence[StepRewards] = (),
    ) -> None:
        action_shape = (slots,) if space.discrete else (slots, space.size)
        self.open = np.zeros(slots, dtype=bool)
        self.obs = np.zeros((slots, obs_size), dtype=np.float32)
        self.actions = np.zeros(action_shape, dtype=np.int64 if space.discrete else np.float32)
        self.log_probs = np.zeros(slots, dtype=np.float32)
        self.masks = np.ones((slots, space.size), dtype=bool)
        self.rewards = np.zeros(slots, dtype=np.float64)
        self.steps = np.zeros(slots, dtype=np.int64)
        """Control steps each open transition has lasted."""
        self.decided_at = np.zeros(slots, dtype=np.int64)
        """The control step (``RequestQueue.tick``) of each slot's last decision."""
        self.returns = np.zeros(slots, dtype=np.float64)
        self._returns_sum = 0.0
        self._returns_count = 0
        self.slot_copy = slot_copy
        self.per_step = np.array([r.per_step for r in step_rewards], dtype=np.float64)
        self.event_reward = np.array(
            [r.per_signal() for r in step_rewards], dtype=np.float64
        ).reshape(-1, len(SIGNALS))
        self._reward = np.zeros(slots, dtype=np.float64)
        self._onsets = np.zeros((slots, len(SIGNALS)), dtype=np.float64)
        used = self.event_reward.any(axis=0)
        self._event_columns = [int(c) for c in np.flatnonzero(used[1:]) + 1]
        progress = SIGNALS.index("progress")
        self._progress_column = progress if used[progress] else None
        self._shaping = np.zeros(slots, dtype=np.float64)

    @property
    def earns_progress(self) -> bool:
        """Whether some slot's node is rewarded for progress toward its target."""
        return self._progress_column is not None

    def start(
        self,
        slots: np.ndarray,
        obs: np.ndarray,
        actions: np.ndarray,
        log_probs: np.ndarray,
        masks: np.ndarray | None,
        tick: int,
    ) -> None:
        """Open transitions of ``slots`` from these decisions, made in control step ``tick``."""
        self.open[slots] = True
        self.obs[slots] = obs
        self.actions[slots] = actions
        self.log_probs[slots] = log_probs
        if masks is not None:
            self.masks[slots] = masks
        self.rewards[slots] = 0.0
        self.steps[slots] = 0
        self.decided_at[slots] = tick

    def close(self, slots: np.ndarray) -> None:
        self.open[slots] = False
        self.returns[slots] += self.rewards[slots]

    def add_reward(self, slot: int, value: float) -> None:
        self.rewards[slot] += value

    def pass_step(self) -> None:
        """One control step passed: every open transition lasted one step more."""
        self.steps += self.open

    def earn(self, onsets: np.ndarray) -> np.ndarray:
        """One control step passed: count it for every open transition and add each open
        slot's per-step rewards: the per-step cost and, for each signal of ``SIGNALS``, what
        its copy had of it in this step (``onsets``, one row per copy) times the slot's
        reward for it. Returns what option nodes above the slots count of it: every slot's
        reward of the step less its progress reward (0 for a slot without an open
        transition). Progress shapes a node's own learning toward its target, and over a
        node's run it sums to the distance the node closed; in an option's reward it would
        pay the option for the length of the routes it chooses."""
        self.pass_step()
        reward, per_slot = self._reward, self._onsets
        np.take(onsets, self.slot_copy, axis=0, out=per_slot)
        per_slot *= self.event_reward
        # summed signal by signal, in SIGNALS order, so that the float sums stay the same
        reward[:] = per_slot[:, 0]
        for column in self._event_columns:
            reward += per_slot[:, column]
        reward += self.per_step
        reward *= self.open
        self.rewards += reward
        if self._progress_column is None:
            return reward
        np.multiply(per_slot[:, self._progress_column], self.open, out=self._shaping)
        return reward - self._shaping

    def end_option(self, slot: int) -> None:
        """The slot's option is over: its return counts towards the mean."""
        self._returns_sum += float(self.returns[slot])
        self._returns_count += 1
        self.returns[slot] = 0.0

    def take_mean_return(self) -> float | None:
        """Mean return of the options that ended since the last call."""
        total, count = self.take_returns()
        return None if count == 0 else total / count

    def take_returns(self) -> tuple[float, int]:
        """Sum and count of the returns of the options that ended since the last call."""
        taken = (self._returns_sum, self._returns_count)
        self._returns_sum, self._returns_count = 0.0, 0
        return taken

    def add_returns(self, total: float, count: int) -> None:
        """Options that ended elsewhere (a rollout worker's) count towards the mean."""
        self._returns_sum += total
        self._returns_count += count


class StagedTransitions(TransitionStore):
    """A batch being staged: :class:`TransitionStore`'s columns, filled from a brain's
    open transitions as it closes them (``add``) and handed over as views (``take``)."""

    def __init__(self, capacity: int, obs_size: int, space: ActionSpace) -> None:
        super().__init__(capacity, obs_size, space)
        # Staged masks exist for every action space (a batch carries them only when its
        # transitions brought them); a buffer keeps them for discrete spaces only.
        self.masks = np.ones((capacity, space.size), dtype=bool)
        self.next_masks = np.ones((capacity, space.size), dtype=bool)
        self.count = 0
        self._staged = np.zeros(capacity, dtype=bool)
        self._with_masks = False

    def holds_any(self, slots: np.ndarray) -> bool:
        return bool(self._staged[slots].any())

    def add(
        self,
        closing: OpenTransitions,
        slots: np.ndarray,
        next_obs: np.ndarray,
        next_masks: np.ndarray | None,
        terminated: bool,
        truncated: bool,
    ) -> None:
        """Stage the transitions of ``slots`` that ``closing`` holds, ending in ``next_obs``."""
        start, end = self.count, self.count + slots.shape[0]
        rows = slice(start, end)
        self.slots[rows] = slots
        self.obs[rows] = closing.obs[slots]
        self.next_obs[rows] = next_obs
        self.actions[rows] = closing.actions[slots]
        self.rewards[rows] = closing.rewards[slots]
        # A child that finishes at once spans zero steps; the learner counts at least one.
        np.maximum(closing.steps[slots], 1, out=self.steps[rows], casting="unsafe")
        self.terminated[rows] = terminated
        self.truncated[rows] = truncated
        self.log_probs[rows] = closing.log_probs[slots]
        if next_masks is not None:
            self._with_masks = True
            self.masks[rows] = closing.masks[slots]
            self.next_masks[rows] = next_masks
        self._staged[slots] = True
        self.count = end

    def take(self) -> Transitions | None:
        """The staged batch (views valid until the next ``add``), or None when empty."""
        count = self.count
        if count == 0:
            return None
        self.count = 0
        self._staged[self.slots[:count]] = False
        with_masks, self._with_masks = self._with_masks, False
        return Transitions(
            slots=self.slots[:count],
            obs=self.obs[:count],
            actions=self.actions[:count],
            rewards=self.rewards[:count],
            steps=self.steps[:count],
            terminated=self.terminated[:count],
            truncated=self.truncated[:count],
            next_obs=self.next_obs[:count],
            log_probs=self.log_probs[:count],
            masks=self.masks[:count] if with_masks else None,
            next_masks=self.next_masks[:count] if with_masks else None,
        )


class RewardLedger:
    """Reward earned by the learning action nodes of each copy since its episode began, less
    their progress reward (``earned``, read by option nodes: see ``OpenTransitions.earn``)."""

    def __init__(self, n_envs: int) -> None:
        self.earned = np.zeros(n_envs, dtype=np.float64)

    def credit(self, copies: np.ndarray, rewards: np.ndarray) -> None:
        """Add ``rewards[i]`` to copy ``copies[i]`` (a copy may appear more than once)."""
        np.add.at(self.earned, copies, rewards)

    def credit_one(self, copy: int, reward: float) -> None:
        self.earned[copy] += reward

    def clear(self, copies: np.ndarray) -> None:
        """The episodes of ``copies`` begin: nothing earned yet."""
        self.earned[copies] = 0.0
