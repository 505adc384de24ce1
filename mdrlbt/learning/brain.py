"""A brain: one learner (network, buffer, optimizer) shared by every node and copy naming it.

Every learning node instance in every copy of the scenario owns a *slot* of its brain. A slot
has at most one open transition: the observation and action of its last decision, and the
reward and control steps accumulated since. During a control step nodes only *register*
requests (``request``); ``answer`` then serves all of them with one gather of observation
rows, one batched ``act`` and one scatter of the actions, and closes the slots' previous
transitions with the new observations as their next states (SMDP transitions: ``steps`` is
the number of control steps the decision lasted, the learner discounts by ``gamma**steps``).

Rewards of learning action nodes (per-step cost, wall and rule penalties) are added to every
open slot after each physics step in one numpy pass (``after_world_step``); terminal bonuses
come with ``end``. Everything a learning action node earns is also added to its copy's
*ledger*, from which an option node reads the learned reward of a child (equation 11).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING

import numpy as np

from mdrlbt.learning.observers import Observer
from mdrlbt.learning.plans import Plans
from mdrlbt.learning.staging import Staging
from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.transitions import ActionSpace, Decision

if TYPE_CHECKING:
    from mdrlbt.rl.driver import Learner
    from mdrlbt.rl.sampling import ActionNoise

LearnerFactory = Callable[[int, ActionSpace, int], "Learner"]
"""Builds the learner of a brain from (observation size, action space, largest batch)."""


class BrainKind(StrEnum):
    ACTION = "action"
    """Drives learning action nodes: its actions become the controls of the copies."""
    OPTION = "option"
    """Drives learning composite nodes: its actions choose children; it sees which are left."""


EVENTS = ("wall_contact", "rule_break", "task_completed", "item_picked")
"""Events of a copy's episode that earn learning action nodes a reward, in the column order
of ``ScenarioWorld.event_counts``."""


@dataclass(frozen=True, slots=True)
class StepRewards:
    """Reward a learning action node gets after every control step it acted in (negative
    values are costs): ``per_step`` always, and per event of its copy in that step:
    ``wall_contact`` per new wall contact, ``rule_break`` per broken rule of the scenario,
    ``task_completed`` per task done and ``item_picked`` per item picked up."""

    per_step: float = 0.0
    wall_contact: float = 0.0
    rule_break: float = 0.0
    task_completed: float = 0.0
    item_picked: float = 0.0

    def per_event(self) -> tuple[float, ...]:
        return tuple(getattr(self, name) for name in EVENTS)


NO_STEP_REWARDS = StepRewards()


@dataclass(frozen=True)
class BrainSpec:
    """A brain to build, with its sizes: ``space`` is the scenario's action space for action
    brains, one discrete choice per child for option brains."""

    name: str
    settings: BrainSettings
    kind: BrainKind
    space: ActionSpace
    world_obs_size: int


class Brain:
    def __init__(
        self,
        name: str,
        settings: BrainSettings,
        kind: BrainKind,
        space: ActionSpace,
        world_obs_size: int,
        ledger: np.ndarray,
    ) -> None:
        self.name = name
        self.settings = settings
        self.kind = kind
        self.space = space
        self.world_obs_size = world_obs_size
        self.obs_size = world_obs_size + (space.size if kind is BrainKind.OPTION else 0)
        self.ledger = ledger
        self.learner: Learner | None = None
        self.learning = not settings.frozen
        self.action_repeat = settings.action_repeat if kind is BrainKind.ACTION else 1
        self.deterministic = False
        self.action_noise: Callable[[np.ndarray], ActionNoise] | None = None
        """Noise of a batch of requests from their copies (a stochastic evaluation's
        per-episode streams); ``None``: the learner's own generator."""
        self.action_out: np.ndarray | None = None
        self.tick_id = 0
        self.updates: list[dict[str, float]] = []
        self.returns_sum = 0.0
        self.returns_count = 0
        self._copies: list[int] = []
        self._observers: list[Observer] = []
        self._observer_ids: list[int] = []
        self._step_rewards: list[StepRewards] = []

    # -- building -------------------------------------------------------------------------
    def add_slot(
        self, copy: int, observer: Observer, rewards: StepRewards = NO_STEP_REWARDS
    ) -> int:
        """Register one node instance of one copy; returns its slot number."""
        if self.learner is not None:
            raise RuntimeError(f"brain {self.name!r}: slots must be added before finalize()")
        if observer.size != self.world_obs_size:
            raise ValueError(
                f"brain {self.name!r} expects {self.world_obs_size} observations from the "
                f"world, a node of copy {copy} gives {observer.size}"
            )
        known = [i for i, seen in enumerate(self._observers) if seen is observer]
        index = known[0] if known else len(self._observers)
        if not known:
            self._observers.append(observer)
        self._copies.append(copy)
        self._observer_ids.append(index)
        self._step_rewards.append(rewards)
        return len(self._copies) - 1

    @property
    def slot_count(self) -> int:
        return len(self._copies)

    def finalize(self, make_learner: LearnerFactory, action_out: np.ndarray | None) -> None:
        """Build the learner and every per-slot array once all slots are known."""
        slots, actions = max(self.slot_count, 1), self.space.size
        self.learner = make_learner(self.obs_size, self.space, slots)
        self.action_out = action_out
        self.slot_copy = np.asarray(self._copies, dtype=np.int64).reshape(-1)
        self.slot_observer = np.asarray(self._observer_ids, dtype=np.int64).reshape(-1)
        self.per_step = np.array([r.per_step for r in self._step_rewards], dtype=np.float64)
        self.event_reward = np.array(
            [r.per_event() for r in self._step_rewards], dtype=np.float64
        ).reshape(-1, len(EVENTS))
        action_shape = (slots,) if self.space.discrete else (slots, actions)
        action_dtype = np.int64 if self.space.discrete else np.float32
        self.pending = np.zeros(slots, dtype=bool)
        self.pending_obs = np.zeros((slots, self.obs_size), dtype=np.float32)
        self.pending_action = np.zeros(action_shape, dtype=action_dtype)
        self.pending_log_prob = np.zeros(slots, dtype=np.float32)
        self.pending_mask = np.ones((slots, actions), dtype=bool)
        self.pending_reward = np.zeros(slots, dtype=np.float64)
        self.pending_steps = np.zeros(slots, dtype=np.int64)
        self.slot_return = np.zeros(slots, dtype=np.float64)
        self.choice = np.full(slots, -1, dtype=np.int64)
        self.requested_tick = np.full(slots, -1, dtype=np.int64)
        self.decided_tick = np.zeros(slots, dtype=np.int64)
        self._request_slots = np.zeros(slots, dtype=np.int64)
        self._request_index = np.zeros(slots, dtype=np.int64)
        self._request_masks = np.ones((slots, actions), dtype=bool)
        self._request_plan = np.zeros(slots, dtype=bool)
        self._cancelled = np.zeros(slots, dtype=bool)
        self._request_count = 0
        self._world_rows = np.zeros((slots, self.world_obs_size), dtype=np.float32)
        self._obs_rows = np.zeros((slots, self.obs_size), dtype=np.float32)
        self._reward_scratch = np.zeros(slots, dtype=np.float64)
        self._onset_scratch = np.zeros((slots, len(EVENTS)), dtype=np.float64)
        used = self.event_reward.any(axis=0)
        self._event_columns = [int(c) for c in np.flatnonzero(used[1:]) + 1]
        self.staging = Staging(slots, self.obs_size, self.space)
        self.plans = Plans(slots, self.obs_size, actions) if self.kind is BrainKind.OPTION else None

    # -- requests (during ticks) ----------------------------------------------------------
    def new_control_step(self) -> None:
        self.tick_id += 1

    def request(self, slot: int, mask: np.ndarray | None = None, plan: bool = False) -> None:
        """Ask for a decision of ``slot`` in this control step (a repeat in the same step is
        ignored). ``mask`` (bool, True = allowed) is required for option brains; ``plan``
        asks for a whole order of the allowed actions (Algorithm 1's literal mode)."""
        if self.requested_tick[slot] == self.tick_id:
            if not self._cancelled[slot]:
                return
            index = int(self._request_index[slot])  # re-asked after a halt: reuse its row
        else:
            index = self._request_count
            self._request_count = index + 1
            self._request_index[slot] = index
            self._request_slots[index] = slot
        self.requested_tick[slot] = self.tick_id
        self._cancelled[slot] = False
        if mask is not None:
            self._request_masks[index] = mask
        self._request_plan[index] = plan

    def cancel_request(self, slot: int) -> None:
        if self.requested_tick[slot] == self.tick_id:
            self._cancelled[slot] = True

    @property
    def has_requests(self) -> bool:
        return self._request_count > 0

    # -- answering (between ticks and physics) --------------------------------------------
    def answer(self) -> np.ndarray:
        """Serve every pending request in one batch; returns the answered slots."""
        count = self._request_count
        self._request_count = 0
        if count == 0:
            return self._request_slots[:0]
        slots = self._request_slots[:count]
        keep = ~self._cancelled[slots]
        # An option may ask again in this control step once answered (its next child may end
        # at once); an action node asks once per step. Cancelled rows are forgotten.
        self.requested_tick[slots] = -1
        if not keep.all():
            slots = slots[keep]
        masks = self._request_masks[:count][keep] if self.kind is BrainKind.OPTION else None
        plan_rows = self._request_plan[:count][keep]
        if self.kind is BrainKind.ACTION:
            self.requested_tick[slots] = self.tick_id
            if self.action_repeat > 1:
                slots = self._hold_actions(slots)
                plan_rows = plan_rows[: slots.shape[0]]  # all False: actions are not planned
        obs = self._observe(slots, masks)
        self._close_open(slots, obs, masks)
        if plan_rows.any():
            assert masks is not None and self.plans is not None
            plain = ~plan_rows
            self._decide(slots[plain], obs[plain], masks[plain])
            first = self.plans.decide(self, slots[plan_rows], obs[plan_rows], masks[plan_rows])
            self.choice[slots[plan_rows]] = first
        else:
            self._decide(slots, obs, masks)
        self.flush()
        return slots

    def _hold_actions(self, slots: np.ndarray) -> np.ndarray:
        """``action_repeat``: a slot whose open decision has lasted fewer control steps than
        the repeat keeps its action (written again, since another node may have driven the
        copy meanwhile); returns the slots that decide anew."""
        # counted in control steps (tick ids), so that loops that route no rewards hold too
        age = self.tick_id - self.decided_tick[slots]
        held = self.pending[slots] & (age < self.action_repeat)
        if not held.any():
            return slots
        holding = slots[held]
        if self.action_out is not None:
            self.action_out[self.slot_copy[holding]] = self.space.to_env(
                self.pending_action[holding]
            )
        return slots[~held]

    def _observe(self, slots: np.ndarray, masks: np.ndarray | None) -> np.ndarray:
        count = slots.shape[0]
        world = self._world_rows[:count]
        observer_ids = self.slot_observer[slots]
        copies = self.slot_copy[slots]
        if len(self._observers) == 1:
            self._observers[0].gather(copies, world)
        else:
            for index, observer in enumerate(self._observers):
                rows = np.flatnonzero(observer_ids == index)
                if rows.size:
                    part = np.empty((rows.size, self.world_obs_size), dtype=np.float32)
                    observer.gather(copies[rows], part)
                    world[rows] = part
        if masks is None:
            return world
        obs = self._obs_rows[:count]
        obs[:, : self.world_obs_size] = world
        obs[:, self.world_obs_size :] = masks
        return obs

    def _decide(self, slots: np.ndarray, obs: np.ndarray, masks: np.ndarray | None) -> None:
        if slots.shape[0] == 0:
            return
        assert self.learner is not None
        decision = self.act(slots, obs, masks)
        self.open(slots, obs, decision.actions, decision.log_probs, masks)
        if self.kind is BrainKind.OPTION:
            self.choice[slots] = decision.actions
        elif self.action_out is not None:
            self.action_out[self.slot_copy[slots]] = self.space.to_env(decision.actions)

    def act(self, slots: np.ndarray, obs: np.ndarray, masks: np.ndarray | None) -> Decision:
        """The learner's decisions for ``slots`` (noise from ``action_noise`` when set)."""
        assert self.learner is not None
        if self.action_noise is None or self.deterministic:
            return self.learner.act(obs, masks, self.deterministic)
        noise = self.action_noise(self.slot_copy[slots])
        return self.learner.act(obs, masks, self.deterministic, noise=noise)

    def open(
        self,
        slots: np.ndarray,
        obs: np.ndarray,
        actions: np.ndarray,
        log_probs: np.ndarray,
        masks: np.ndarray | None,
    ) -> None:
        """Start new transitions of ``slots`` from these decisions."""
        self.pending[slots] = True
        self.pending_obs[slots] = obs
        self.pending_action[slots] = actions
        self.pending_log_prob[slots] = log_probs
        if masks is not None:
            self.pending_mask[slots] = masks
        self.pending_reward[slots] = 0.0
        self.pending_steps[slots] = 0
        self.decided_tick[slots] = self.tick_id

    def _close_open(self, slots: np.ndarray, obs: np.ndarray, masks: np.ndarray | None) -> None:
        """Close the open transitions of ``slots``: the decision now made ends the last one."""
        closing = self.pending[slots]
        if not closing.any():
            return
        closing_slots = slots[closing]
        next_masks = None if masks is None else masks[closing]
        self.close(closing_slots, obs[closing], next_masks, terminated=False, truncated=False)

    def close(
        self,
        slots: np.ndarray,
        next_obs: np.ndarray,
        next_masks: np.ndarray | None,
        terminated: bool,
        truncated: bool,
    ) -> None:
        self.pending[slots] = False
        self.slot_return[slots] += self.pending_reward[slots]
        if not self.learning:
            return
        if self.staging.holds_any(slots):
            self.flush()  # a slot appears at most once per batch (GAE follows slots in order)
        self.staging.add(self, slots, next_obs, next_masks, terminated, truncated)

    # -- rewards and terminations ---------------------------------------------------------
    def add_reward(self, slot: int, value: float) -> None:
        """Reward for ``slot``'s open transition (option nodes: a child's reward, eq. 11)."""
        self.pending_reward[slot] += value

    def end(self, slot: int, terminated: bool, bonus: float = 0.0) -> None:
        """The node's option is over: ``terminated`` (goal reached or impossible: no bootstrap)
        or truncated (halted, out of time: bootstrap from the current observation)."""
        self.cancel_request(slot)
        if not self.pending[slot]:
            return
        self.pending_reward[slot] += bonus
        if self.kind is BrainKind.ACTION:
            self.ledger[self.slot_copy[slot]] += bonus
        one = np.array([slot], dtype=np.int64)
        if terminated:
            next_obs = self.pending_obs[one]
        else:
            masks = self.pending_mask[one] if self.kind is BrainKind.OPTION else None
            next_obs = self._observe(one, masks).copy()
        next_mask = self.pending_mask[one] if self.kind is BrainKind.OPTION else None
        if terminated and next_mask is not None:
            next_mask = np.ones_like(next_mask)
        self.close(one, next_obs, next_mask, terminated=terminated, truncated=not terminated)
        self.returns_sum += float(self.slot_return[slot])
        self.returns_count += 1
        self.slot_return[slot] = 0.0
        if self.plans is not None:
            self.plans.clear(slot)

    def after_world_step(self, onsets: np.ndarray) -> None:
        """One control step passed: count it for every open transition, and give learning
        action nodes their per-step rewards: the per-step cost and, per event of ``EVENTS``
        their copy had in this step (``onsets``, one row per copy), that event's reward."""
        if self.slot_count == 0:
            return
        self.pending_steps += self.pending
        if self.kind is not BrainKind.ACTION:
            return
        reward, per_slot = self._reward_scratch, self._onset_scratch
        np.take(onsets, self.slot_copy, axis=0, out=per_slot)
        per_slot *= self.event_reward
        # summed event by event, in EVENTS order, so that the float sums stay the same
        reward[:] = per_slot[:, 0]
        for column in self._event_columns:
            reward += per_slot[:, column]
        reward += self.per_step
        reward *= self.pending
        self.pending_reward += reward
        np.add.at(self.ledger, self.slot_copy, reward)

    # -- learning -------------------------------------------------------------------------
    def flush(self) -> None:
        """Hand the staged transitions to the learner; update when its buffer is ready."""
        assert self.learner is not None
        batch = self.staging.take()
        if batch is None:
            return
        self.learner.record(batch)
        if self.learner.ready():
            self.updates.append(self.learner.update())

    def take_mean_return(self) -> float | None:
        """Mean return of the node options that ended since the last call."""
        if self.returns_count == 0:
            return None
        mean = self.returns_sum / self.returns_count
        self.returns_sum, self.returns_count = 0.0, 0
        return mean
