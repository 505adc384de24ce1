"""Brains: one learner (network, buffer, optimizer) shared by every node and copy naming it.

Every learning node instance in every copy of the scenario owns a *slot* of its brain. A slot
has at most one open transition (``open_transitions``). During a control step nodes only
*register* requests (``requests``, a ``RequestQueue``); ``answer`` then serves all of them
with one gather of observation rows, one batched ``act`` and one scatter of the actions,
and closes the slots' previous transitions with the new observations as their next states
(SMDP transitions: ``steps`` is the number of control steps the decision lasted, the learner
discounts by ``gamma**steps``). Closed transitions are staged (``closed_transitions``) and
handed to the learner in one batch per answer.

- ``ActionBrain`` drives learning action nodes: its actions become the controls of the
  copies (``action_out``); a decision may be held ``action_repeat`` control steps. The
  per-step rewards of its nodes (costs, wall and rule penalties, task and item rewards) are
  added to every open slot after each physics step in one numpy pass
  (``after_world_step``), terminal bonuses come with ``end``; everything its nodes earn is
  credited to their copy's ``RewardLedger`` too, from which an option node reads the learned
  reward of a child (equation 11).
- ``OptionBrain`` drives learning composite nodes: its actions choose children, its
  observation ends with the mask of the children left, and it may choose a whole order at
  once (``child_orders``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from mdrlbt.learning.child_orders import ChildOrders
from mdrlbt.learning.closed_transitions import Staging
from mdrlbt.learning.decision_requests import RequestQueue
from mdrlbt.learning.observers import Observer
from mdrlbt.learning.open_transitions import OpenTransitions
from mdrlbt.learning.rewards import EVENTS, NO_STEP_REWARDS, RewardLedger, StepRewards
from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.transitions import ActionSpace, Decision

if TYPE_CHECKING:
    from mdrlbt.rl.driver import Learner
    from mdrlbt.rl.sampling import ActionNoise

LearnerFactory = Callable[[int, ActionSpace, int], "Learner"]
"""Builds the learner of a brain from (observation size, action space, largest batch)."""


class BrainKind(StrEnum):
    """A brain's role, as a tree declares it (with ``actions:`` or without)."""

    ACTION = "action"
    """Drives learning action nodes: its actions become the controls of the copies."""
    OPTION = "option"
    """Drives learning composite nodes: its actions choose children; it sees which are left."""


@dataclass(frozen=True)
class BrainSpec:
    """A brain to build, with its sizes: ``space`` is the scenario's action space for action
    brains, one discrete choice per child for option brains."""

    name: str
    settings: BrainSettings
    kind: BrainKind
    space: ActionSpace
    world_obs_size: int


def learner_factory(settings: BrainSettings, seed: int) -> LearnerFactory:
    """A factory that builds the brain's learner (``rl.algorithms.make_learner``) once its
    sizes are known; the brain's own ``seed`` (if its settings give one) wins over ``seed``."""
    seeded = settings if settings.seed is not None else settings.model_copy(update={"seed": seed})

    def build(obs_size: int, space: ActionSpace, max_batch: int) -> Learner:
        from mdrlbt.rl.algorithms import make_learner

        return make_learner(seeded, obs_size, space, max_batch)

    return build


class Brain:
    """What both kinds of brain share: slots, observations, the request queue, the open and
    the staged transitions, the learner."""

    kind: ClassVar[BrainKind]
    once_per_step: ClassVar[bool]
    """Whether a slot answered in a control step may not ask again in it."""
    observes_masks: ClassVar[bool]
    """Whether requests bring masks of the allowed actions, seen as part of the observation."""

    def __init__(self, spec: BrainSpec, ledger: RewardLedger) -> None:
        self.name = spec.name
        self.settings = spec.settings
        self.space = spec.space
        self.world_obs_size = spec.world_obs_size
        self.obs_size = spec.world_obs_size
        self.ledger = ledger
        self.learner: Learner | None = None
        self.learning = not spec.settings.frozen
        self.deterministic = False
        self.action_noise: Callable[[np.ndarray], ActionNoise] | None = None
        """Noise of a batch of requests from their copies (a stochastic evaluation's
        per-episode streams); ``None``: the learner's own generator."""
        self.updates: list[dict[str, float]] = []
        self._copies: list[int] = []
        self._observers: list[Observer] = []
        self._observer_ids: list[int] = []

    # -- building -------------------------------------------------------------------------
    def add_slot(self, copy: int, observer: Observer) -> int:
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
        return len(self._copies) - 1

    @property
    def slot_count(self) -> int:
        return len(self._copies)

    def finalize(self, make_learner: LearnerFactory, action_out: np.ndarray | None) -> None:
        """Build the learner and every per-slot array once all slots are known."""
        slots = max(self.slot_count, 1)
        self.learner = make_learner(self.obs_size, self.space, slots)
        self.slot_copy = np.asarray(self._copies, dtype=np.int64).reshape(-1)
        self.slot_observer = np.asarray(self._observer_ids, dtype=np.int64).reshape(-1)
        self.requests = RequestQueue(slots, self.space.size)
        self.transitions = OpenTransitions(slots, self.obs_size, self.space)
        self.staging = Staging(slots, self.obs_size, self.space)
        self._world_rows = np.zeros((slots, self.world_obs_size), dtype=np.float32)
        self._no_slots = np.zeros(0, dtype=np.int64)

    # -- requests (during ticks) ----------------------------------------------------------
    def new_control_step(self) -> None:
        self.requests.new_control_step()

    def request(self, slot: int, mask: np.ndarray | None = None, plan: bool = False) -> None:
        """Ask for a decision of ``slot`` in this control step (``RequestQueue.add``)."""
        self.requests.add(slot, mask, plan)

    def cancel_request(self, slot: int) -> None:
        self.requests.cancel(slot)

    @property
    def has_requests(self) -> bool:
        return self.requests.pending

    # -- answering (between ticks and physics) --------------------------------------------
    def answer(self) -> np.ndarray:
        """Serve every pending request in one batch; returns the answered slots."""
        taken = self.requests.take(self.once_per_step, self.observes_masks)
        if taken is None:
            return self._no_slots
        slots, masks, plan = taken
        slots, plan = self._deciding(slots, plan)
        obs = self._observe(slots, masks)
        self._close_open(slots, obs, masks)
        self._decide(slots, obs, masks, plan)
        self.flush()
        return slots

    def _deciding(self, slots: np.ndarray, plan: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The requests that get a new decision (all of them, unless held)."""
        return slots, plan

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

    def _decide(
        self, slots: np.ndarray, obs: np.ndarray, masks: np.ndarray | None, plan: np.ndarray
    ) -> None:
        raise NotImplementedError

    def act(self, slots: np.ndarray, obs: np.ndarray, masks: np.ndarray | None) -> Decision:
        """The learner's decisions for ``slots`` (noise from ``action_noise`` when set)."""
        assert self.learner is not None
        if self.action_noise is None or self.deterministic:
            return self.learner.act(obs, masks, self.deterministic)
        noise = self.action_noise(self.slot_copy[slots])
        return self.learner.act(obs, masks, self.deterministic, noise=noise)

    def _start(self, slots: np.ndarray, obs: np.ndarray, masks: np.ndarray | None) -> Decision:
        """Decide for ``slots`` and open their transitions from the decisions."""
        decision = self.act(slots, obs, masks)
        self.transitions.start(
            slots, obs, decision.actions, decision.log_probs, masks, self.requests.tick
        )
        return decision

    def _close_open(self, slots: np.ndarray, obs: np.ndarray, masks: np.ndarray | None) -> None:
        """Close the open transitions of ``slots``: the decision now made ends the last one."""
        closing = self.transitions.open[slots]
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
        self.transitions.close(slots)
        if not self.learning:
            return
        if self.staging.holds_any(slots):
            self.flush()  # a slot appears at most once per batch (GAE follows slots in order)
        self.staging.add(self.transitions, slots, next_obs, next_masks, terminated, truncated)

    # -- rewards and terminations ---------------------------------------------------------
    def add_reward(self, slot: int, value: float) -> None:
        """Reward for ``slot``'s open transition (option nodes: a child's reward, eq. 11)."""
        self.transitions.add_reward(slot, value)

    def end(self, slot: int, terminated: bool, bonus: float = 0.0) -> None:
        """The node's option is over: ``terminated`` (goal reached or impossible: no bootstrap)
        or truncated (halted, out of time: bootstrap from the current observation)."""
        self.requests.cancel(slot)
        transitions = self.transitions
        if not transitions.open[slot]:
            return
        transitions.add_reward(slot, bonus)
        self._earned(slot, bonus)
        one = np.array([slot], dtype=np.int64)
        next_obs, next_mask = self._last_observation(one, terminated)
        self.close(one, next_obs, next_mask, terminated=terminated, truncated=not terminated)
        transitions.end_option(slot)
        self._ended(slot)

    def _earned(self, slot: int, bonus: float) -> None:
        """What the slot's node earns at its end besides its transition's reward."""

    def _ended(self, slot: int) -> None:
        """The slot's option has ended."""

    def _last_observation(
        self, one: np.ndarray, terminated: bool
    ) -> tuple[np.ndarray, np.ndarray | None]:
        """The next observation (and mask) of the transition an end closes."""
        raise NotImplementedError

    def after_world_step(self, onsets: np.ndarray) -> None:
        """One control step passed: count it for every open transition."""
        if self.slot_count == 0:
            return
        self.transitions.pass_step()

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
        return self.transitions.take_mean_return()


class ActionBrain(Brain):
    kind = BrainKind.ACTION
    once_per_step = True
    observes_masks = False

    def __init__(self, spec: BrainSpec, ledger: RewardLedger) -> None:
        super().__init__(spec, ledger)
        self.action_repeat = spec.settings.action_repeat
        self.action_out: np.ndarray | None = None
        self._step_rewards: list[StepRewards] = []

    def add_slot(
        self, copy: int, observer: Observer, rewards: StepRewards = NO_STEP_REWARDS
    ) -> int:
        """Register one node instance of one copy, with what it earns per control step."""
        slot = super().add_slot(copy, observer)
        self._step_rewards.append(rewards)
        return slot

    def finalize(self, make_learner: LearnerFactory, action_out: np.ndarray | None) -> None:
        super().finalize(make_learner, action_out)
        slots = max(self.slot_count, 1)
        self.action_out = action_out
        self.per_step = np.array([r.per_step for r in self._step_rewards], dtype=np.float64)
        self.event_reward = np.array(
            [r.per_event() for r in self._step_rewards], dtype=np.float64
        ).reshape(-1, len(EVENTS))
        self._reward_scratch = np.zeros(slots, dtype=np.float64)
        self._onset_scratch = np.zeros((slots, len(EVENTS)), dtype=np.float64)
        used = self.event_reward.any(axis=0)
        self._event_columns = [int(c) for c in np.flatnonzero(used[1:]) + 1]

    def _deciding(self, slots: np.ndarray, plan: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if self.action_repeat > 1:
            slots = self._hold_actions(slots)
            plan = plan[: slots.shape[0]]  # all False: actions are not planned
        return slots, plan

    def _hold_actions(self, slots: np.ndarray) -> np.ndarray:
        """``action_repeat``: a slot whose open decision has lasted fewer control steps than
        the repeat keeps its action (written again, since another node may have driven the
        copy meanwhile); returns the slots that decide anew."""
        # counted in control steps (ticks), so that loops that route no rewards hold too
        transitions = self.transitions
        age = self.requests.tick - transitions.decided_at[slots]
        held = transitions.open[slots] & (age < self.action_repeat)
        if not held.any():
            return slots
        holding = slots[held]
        if self.action_out is not None:
            self.action_out[self.slot_copy[holding]] = self.space.to_env(
                transitions.actions[holding]
            )
        return slots[~held]

    def _decide(
        self, slots: np.ndarray, obs: np.ndarray, masks: np.ndarray | None, plan: np.ndarray
    ) -> None:
        if slots.shape[0] == 0:
            return
        decision = self._start(slots, obs, None)
        if self.action_out is not None:
            self.action_out[self.slot_copy[slots]] = self.space.to_env(decision.actions)

    def _earned(self, slot: int, bonus: float) -> None:
        self.ledger.credit_one(self.slot_copy[slot], bonus)

    def _last_observation(
        self, one: np.ndarray, terminated: bool
    ) -> tuple[np.ndarray, np.ndarray | None]:
        if terminated:
            return self.transitions.obs[one], None
        return self._observe(one, None).copy(), None

    def after_world_step(self, onsets: np.ndarray) -> None:
        """One control step passed: count it for every open transition, and give the nodes
        their per-step rewards: the per-step cost and, per event of ``EVENTS`` their copy had
        in this step (``onsets``, one row per copy), that event's reward."""
        if self.slot_count == 0:
            return
        self.transitions.pass_step()
        reward, per_slot = self._reward_scratch, self._onset_scratch
        np.take(onsets, self.slot_copy, axis=0, out=per_slot)
        per_slot *= self.event_reward
        # summed event by event, in EVENTS order, so that the float sums stay the same
        reward[:] = per_slot[:, 0]
        for column in self._event_columns:
            reward += per_slot[:, column]
        reward += self.per_step
        self.ledger.credit(self.slot_copy, self.transitions.add_step_rewards(reward))


class OptionBrain(Brain):
    kind = BrainKind.OPTION
    once_per_step = False
    observes_masks = True

    def __init__(self, spec: BrainSpec, ledger: RewardLedger) -> None:
        super().__init__(spec, ledger)
        self.obs_size = spec.world_obs_size + spec.space.size

    def finalize(self, make_learner: LearnerFactory, action_out: np.ndarray | None) -> None:
        super().finalize(make_learner, action_out)
        slots = max(self.slot_count, 1)
        self.choice = np.full(slots, -1, dtype=np.int64)
        """The child each slot's last answer chose (-1: none waiting)."""
        self.orders = ChildOrders(slots, self.obs_size, self.space.size)
        self._obs_rows = np.zeros((slots, self.obs_size), dtype=np.float32)

    def _decide(
        self, slots: np.ndarray, obs: np.ndarray, masks: np.ndarray | None, plan: np.ndarray
    ) -> None:
        assert masks is not None
        if plan.any():
            plain = ~plan
            self._choose(slots[plain], obs[plain], masks[plain])
            self._choose_orders(slots[plan], obs[plan], masks[plan])
        else:
            self._choose(slots, obs, masks)

    def _choose(self, slots: np.ndarray, obs: np.ndarray, masks: np.ndarray) -> None:
        if slots.shape[0] == 0:
            return
        self.choice[slots] = self._start(slots, obs, masks).actions

    def _choose_orders(self, slots: np.ndarray, obs: np.ndarray, masks: np.ndarray) -> None:
        """A whole order for each slot; the first choice's transition opens."""
        orders = self.orders
        orders.choose(self.act, slots, obs, masks, self.world_obs_size)
        first = orders.actions[slots, 0]
        self.transitions.start(
            slots,
            orders.obs[slots, 0],
            first,
            orders.log_probs[slots, 0],
            orders.masks[slots, 0],
            self.requests.tick,
        )
        self.choice[slots] = first

    def advance_order(self, slot: int) -> int:
        """The running child of ``slot``'s order finished: close its transition, open the
        next choice's; returns the next child, or -1 when the order is exhausted."""
        orders = self.orders
        position = orders.next_position(slot)
        if position < 0:
            return -1
        one = np.array([slot], dtype=np.int64)
        self.close(one, orders.obs[one, position], orders.masks[one, position], False, False)
        self.transitions.start(
            one,
            orders.obs[one, position],
            orders.actions[one, position],
            orders.log_probs[one, position],
            orders.masks[one, position],
            self.requests.tick,
        )
        return int(orders.actions[slot, position])

    def _last_observation(
        self, one: np.ndarray, terminated: bool
    ) -> tuple[np.ndarray, np.ndarray | None]:
        transitions = self.transitions
        if terminated:
            return transitions.obs[one], np.ones_like(transitions.masks[one])
        masks = transitions.masks[one]
        return self._observe(one, masks).copy(), transitions.masks[one]

    def _ended(self, slot: int) -> None:
        self.orders.clear(slot)


def make_brain(spec: BrainSpec, ledger: RewardLedger) -> Brain:
    """The brain a spec describes: an ``ActionBrain`` or an ``OptionBrain``."""
    kind = ActionBrain if spec.kind is BrainKind.ACTION else OptionBrain
    return kind(spec, ledger)
