"""Brains: one learner (network, buffer, optimizer) shared by every node and copy naming it.

Every learning node instance in every copy of the scenario owns a *slot* of its brain. A slot
has at most one open transition (``transitions.OpenTransitions``). During a control step
nodes only *register* requests (``RequestQueue``: each slot at most once per step; a node
halted after asking cancels its request, and asked again in the same step it reuses its
row); ``answer`` then serves all of them with one gather of observation rows, one batched
``act`` and one scatter of the actions, and closes the slots' previous transitions with the
new observations as their next states (SMDP transitions: ``steps`` is the number of control
steps the decision lasted, the learner discounts by ``gamma**steps``). Closed transitions are
staged (``StagedTransitions``) and handed to the learner in one batch per answer.

While its goal neither holds nor has become impossible and its ``max_steps`` are not used
up, a RUNNING ``Learn`` node's tick only counts a decision and asks its brain for one. Below
nodes that only pass RUNNING up (``TreeNode.passes_running``) it parks its tree
(``Tree.park``) on its brain's ``ParkedSlots``, which checks the goals of every parked copy
at once (``GoalsSettled``) and renews the requests of those that keep waiting, so the
episode loop ticks only the trees whose tick would change something. Renewed requests are
put back in copy order before they are answered (``RequestQueue.in_copy_order``): the
learner sees the same batches as when every tree is ticked.

``Brain`` is what every brain shares; ``ActionBrain`` drives learning action nodes: its
actions become the controls of the copies (``action_out``), and a decision may be held
``action_repeat`` control steps. Its nodes' per-step rewards (costs, wall and rule
penalties, task and item rewards) are added to every open slot after each physics step in
one numpy pass (``after_world_step``), terminal bonuses come with ``end``; everything its
nodes earn is credited to their copy's ``RewardLedger`` too, from which an option node reads
the learned reward of a child (equation 11). The brain of learning composite nodes is
``option_brain.OptionBrain``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, ClassVar, Protocol

import numpy as np
import numpy.typing as npt

from mdrlbt.learning.brain_specs import BrainKind, BrainSpec, LearnerFactory
from mdrlbt.learning.observers import Observer
from mdrlbt.learning.transitions import (
    NO_STEP_REWARDS,
    OpenTransitions,
    RewardLedger,
    StagedTransitions,
    StepRewards,
)
from mdrlbt.rl.transitions import Decision, Transitions

if TYPE_CHECKING:
    from mdrlbt.rl.driver import Learner
    from mdrlbt.rl.sampling import ActionNoise


class RequestQueue:
    """A brain's decision requests of one control step; ``tick`` counts control steps and
    ``asked_at[slot]`` is the step a slot last asked in (nodes read it to count their
    decisions, in ``decisions[slot]``).

    Requests are answered in the order asked, which in the first round of ticks is copy
    order. The requests of parked nodes are renewed (``renew``) before any tree is ticked,
    so once the woken trees have asked, ``in_copy_order`` puts the renewed rows back where
    those nodes' ticks would have asked."""

    def __init__(self, slots: int, actions: int, slot_copy: np.ndarray) -> None:
        self.tick = 0
        self.asked_at = np.full(slots, -1, dtype=np.int64)
        self.decisions = np.zeros(slots, dtype=np.int64)
        """Decisions each slot's node asked for in its current option (the node counts)."""
        self.count = 0
        self._renewed = False
        self._slot_copy = slot_copy
        self._slots = np.zeros(slots, dtype=np.int64)
        self._row = np.zeros(slots, dtype=np.int64)
        self._masks = np.ones((slots, actions), dtype=bool)
        self._plan = np.zeros(slots, dtype=bool)
        self._cancelled = np.zeros(slots, dtype=bool)

    def new_control_step(self) -> None:
        self.tick += 1

    def add(self, slot: int, mask: np.ndarray | None = None, plan: bool = False) -> None:
        """Ask for a decision of ``slot`` in this control step (a repeat in the same step is
        ignored). ``mask`` (bool, True = allowed) limits the choices; ``plan`` asks for a
        whole order of the allowed choices."""
        if self.asked_at[slot] == self.tick:
            if not self._cancelled[slot]:
                return
            index = int(self._row[slot])  # re-asked after a halt: reuse its row
        else:
            index = self.count
            self.count = index + 1
            self._row[slot] = index
            self._slots[index] = slot
        self.asked_at[slot] = self.tick
        self._cancelled[slot] = False
        if mask is not None:
            self._masks[index] = mask
        self._plan[index] = plan

    def renew(self, slots: np.ndarray) -> None:
        """Ask again, as their ticks would, for ``slots`` (of copies in increasing order, none
        of which asked in this step): a decision each, counted in ``decisions``."""
        start = self.count
        end = self.count = start + len(slots)
        self._slots[start:end] = slots
        self._row[slots] = np.arange(start, end)
        self._plan[start:end] = False
        self.asked_at[slots] = self.tick
        self._cancelled[slots] = False
        self.decisions[slots] += 1
        self._renewed = True

    def in_copy_order(self) -> None:
        """After the first round of ticks: the renewed requests join the others in copy
        order (a stable sort, so that a tree's own requests keep their order)."""
        if not self._renewed:
            return
        self._renewed = False
        count = self.count
        slots = self._slots[:count]
        order = np.argsort(self._slot_copy[slots], kind="stable")
        if (order[1:] > order[:-1]).all():
            return
        self._slots[:count] = slots[order]
        self._masks[:count] = self._masks[:count][order]
        self._plan[:count] = self._plan[:count][order]
        self._row[self._slots[:count]] = np.arange(count)

    def cancel(self, slot: int) -> None:
        if self.asked_at[slot] == self.tick:
            self._cancelled[slot] = True

    @property
    def pending(self) -> bool:
        return self.count > 0

    def take(
        self, once_per_step: bool, with_masks: bool
    ) -> tuple[np.ndarray, np.ndarray | None, np.ndarray] | None:
        """Every request not cancelled, in the order asked: (slots, their masks when
        ``with_masks``, which ask for a plan); None when there is none. Cancelled rows are
        forgotten. With ``once_per_step`` the answered slots count as having asked in this
        step (an action node asks once per step); else they may ask again (an option whose
        next child ends at once)."""
        count = self.count
        self.count = 0
        self._renewed = False
        if count == 0:
            return None
        slots = self._slots[:count]
        keep = ~self._cancelled[slots]
        self.asked_at[slots] = -1
        if not keep.all():
            slots = slots[keep]
        masks = self._masks[:count][keep] if with_masks else None
        plan = self._plan[:count][keep]
        if once_per_step:
            self.asked_at[slots] = self.tick
        return slots, masks, plan


GoalsSettled = Callable[[npt.NDArray[np.intp]], npt.NDArray[np.bool_]]
"""Which of the goals in ``rows`` (their ``Goal.row``) are reached or impossible."""


class ParkedSlots:
    """The slots of one brain whose ``Learn`` nodes parked their trees, one per copy."""

    def __init__(
        self,
        requests: RequestQueue,
        n_copies: int,
        goal_rows: npt.NDArray[np.intp],
        limits: npt.NDArray[np.int64],
        settled: GoalsSettled,
    ) -> None:
        self.requests = requests
        self.goal_rows = goal_rows
        """Each slot's goal, as a row of ``settled``."""
        self.limits = limits
        """Each slot's ``max_steps`` (0: no limit of its own)."""
        self.settled = settled
        self.slot_of = np.full(n_copies, -1, dtype=np.int64)
        """The slot that parked each copy's tree (valid while the tree is parked)."""

    def park(self, copy: int, slot: int) -> None:
        self.slot_of[copy] = slot

    def wake(self, copies: npt.NDArray[np.intp]) -> npt.NDArray[np.bool_]:
        """Of ``copies``, whose trees are parked here, those whose ``Learn`` would end if
        ticked now (goal reached or impossible, or ``max_steps`` decisions made: the tests of
        ``Learn.tick``); the others ask again, as their ticks would."""
        slots = self.slot_of[copies]
        limits = self.limits[slots]
        woken = self.settled(self.goal_rows[slots]) | (
            (limits > 0) & (self.requests.decisions[slots] >= limits)
        )
        self.requests.renew(slots[~woken])
        return woken

    def ticked(self) -> None:
        """The woken trees were ticked: their requests and the renewed ones in copy order."""
        self.requests.in_copy_order()


class BrainWatch(Protocol):
    """Told what a brain decided, for the copies it watches (``mdrlbt.recording``)."""

    def answered(
        self,
        brain: Brain,
        slots: np.ndarray,
        obs: np.ndarray,
        masks: np.ndarray | None,
        decision: Decision,
    ) -> None: ...

    def option_ended(self, brain: Brain, slot: int, bonus: float) -> None: ...


class Brain:
    """What both kinds of brain share: slots, observations, the request queue, the open and
    the staged transitions, the learner."""

    kind: ClassVar[BrainKind]
    once_per_step: ClassVar[bool]
    """Whether a slot answered in a control step may not ask again in it."""
    observes_masks: ClassVar[bool]
    """Whether requests bring masks of the allowed actions, seen as part of the observation."""
    parking: ParkedSlots | None = None
    """Where its waiting nodes park their trees; None: they do not park."""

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
        self.watch: BrainWatch | None = None
        """Told of every answer and every option's end (a recorder); ``None``: nobody."""
        self._copies: list[int] = []
        self._observers: list[Observer] = []
        self._observer_ids: list[int] = []
        self._step_rewards: list[StepRewards] = []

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
        self.requests = RequestQueue(slots, self.space.size, self.slot_copy)
        self.transitions = OpenTransitions(
            slots, self.obs_size, self.space, self.slot_copy, self._step_rewards
        )
        self.staging = StagedTransitions(slots, self.obs_size, self.space)
        self._to_env = None if self.space.passes_through else self.space.to_env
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
        if self.watch is not None:
            self.watch.answered(self, slots, obs, masks, decision)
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
        if self.watch is not None:
            self.watch.option_ended(self, slot, bonus)
        transitions.add_reward(slot, bonus)
        self._earned(slot, bonus)
        one = np.array([slot], dtype=np.int64)
        if self.learning:
            next_obs, next_mask = self._last_observation(one, terminated)
            self.close(one, next_obs, next_mask, terminated=terminated, truncated=not terminated)
        else:  # nothing learns from the transition: observing the world for it is wasted
            transitions.close(one)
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
        self.learn_from(batch)

    def learn_from(self, batch: Transitions) -> None:
        """The learner records ``batch`` and updates when its buffer is ready (a rollout
        worker's transitions reach the driver's learner here too)."""
        assert self.learner is not None
        self.learner.record(batch)
        if not self.learner.ready():
            return
        if self.settings.overlap_updates:
            # one update at a time, each from the weights the last one left
            self.finish_update()
            self.learner.start_update()  # type: ignore[attr-defined]
        else:
            self.updates.append(self.learner.update())

    def finish_update(self) -> None:
        """Wait for the learner's update in flight (``overlap_updates``), if any, and keep its
        statistics: the next update, a checkpoint and the end of a run wait so."""
        if not self.settings.overlap_updates or self.learner is None:
            return
        statistics = self.learner.finish_update()  # type: ignore[attr-defined]
        if statistics is not None:
            self.updates.append(statistics)

    def take_mean_return(self) -> float | None:
        """Mean return of the node options that ended since the last call."""
        return self.transitions.take_mean_return()


class ActionBrain(Brain):
    kind = BrainKind.ACTION
    once_per_step = True
    observes_masks = False

    def __init__(
        self, spec: BrainSpec, ledger: RewardLedger, goals_settled: GoalsSettled | None = None
    ) -> None:
        super().__init__(spec, ledger)
        self.action_repeat = spec.settings.action_repeat
        self.action_out: np.ndarray | None = None
        self.goals_settled = goals_settled
        """Checks the slots' goals all at once (``Goal.row``); None: nodes do not park."""
        self._goal_rows: list[int] = []
        self._limits: list[int] = []

    def add_slot(
        self,
        copy: int,
        observer: Observer,
        rewards: StepRewards = NO_STEP_REWARDS,
        goal_row: int = -1,
        max_steps: int = 0,
    ) -> int:
        """Register one node instance of one copy, with what it earns per control step, its
        goal's row in ``goals_settled`` (-1: none) and its ``max_steps``."""
        slot = super().add_slot(copy, observer)
        self._step_rewards.append(rewards)
        self._goal_rows.append(goal_row)
        self._limits.append(max_steps)
        return slot

    def finalize(self, make_learner: LearnerFactory, action_out: np.ndarray | None) -> None:
        super().finalize(make_learner, action_out)
        self.action_out = action_out
        rows = np.asarray(self._goal_rows, dtype=np.int64)
        if self.goals_settled is not None and self.slot_count and (rows >= 0).all():
            copies = int(self.slot_copy.max()) + 1
            limits = np.asarray(self._limits, dtype=np.int64)
            self.parking = ParkedSlots(self.requests, copies, rows, limits, self.goals_settled)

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
            actions = transitions.actions[holding]
            self.action_out[self.slot_copy[holding]] = (
                actions if self._to_env is None else self._to_env(actions)
            )
        return slots[~held]

    def _decide(
        self, slots: np.ndarray, obs: np.ndarray, masks: np.ndarray | None, plan: np.ndarray
    ) -> None:
        if slots.shape[0] == 0:
            return
        actions = self._start(slots, obs, None).actions
        if self.action_out is not None:
            to_env = self._to_env
            self.action_out[self.slot_copy[slots]] = actions if to_env is None else to_env(actions)

    def _earned(self, slot: int, bonus: float) -> None:
        self.ledger.credit_one(self.slot_copy[slot], bonus)

    def _last_observation(
        self, one: np.ndarray, terminated: bool
    ) -> tuple[np.ndarray, np.ndarray | None]:
        if terminated:
            return self.transitions.obs[one], None
        return self._observe(one, None).copy(), None

    def after_world_step(self, onsets: np.ndarray) -> None:
        """One control step passed: the open transitions earn their nodes' per-step rewards
        for the events of their copies (``onsets``, one row per copy), and so do the copies'
        ledgers."""
        if self.slot_count == 0:
            return
        self.ledger.credit(self.slot_copy, self.transitions.earn(onsets))
