"""``OptionBrain``: the brain of learning composite nodes, and the child orders it chooses.

Its actions choose children; its observation ends with the mask of the children left. In
``mode="order"`` (the literal reading of Algorithm 1 and equation (9)) it chooses a whole
order at the start of an option node: its policy gives an index order ``(i_1, ..., i_N)``
from the global state ``s_0``, a sequence of masked choices, each one among the children not
yet placed (the observation carries that mask, so position j sees which children are still
unplaced). This samples the order by the chain rule (Plackett-Luce), and each choice is one
transition: ``(s_0, mask_j) -> i_j``, its reward the reward of child ``i_j``'s run (equation
11), its next state ``(s_0, mask_{j+1})``; summed over the order these give equation (12)'s
reward of the whole order. ``ChildOrders`` keeps the orders; the brain opens and closes
their transitions.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from mdrlbt.learning.brain_specs import BrainKind, BrainSpec, LearnerFactory
from mdrlbt.learning.brains import Brain
from mdrlbt.learning.transitions import RewardLedger
from mdrlbt.rl.transitions import Decision

Act = Callable[[np.ndarray, np.ndarray, np.ndarray], Decision]
"""A brain's batched decision: (slots, observations, masks) -> actions and log-probs."""


class ChildOrders:
    """The chosen order of every option slot in ``mode="order"``: per position its
    observation, mask, choice and log-probability; ``cursor`` is the position running."""

    def __init__(self, slots: int, obs_size: int, actions: int) -> None:
        self.obs = np.zeros((slots, actions, obs_size), dtype=np.float32)
        self.actions = np.zeros((slots, actions), dtype=np.int64)
        self.log_probs = np.zeros((slots, actions), dtype=np.float32)
        self.masks = np.ones((slots, actions, actions), dtype=bool)
        self.length = np.zeros(slots, dtype=np.int64)
        self.cursor = np.zeros(slots, dtype=np.int64)

    def choose(
        self, act: Act, slots: np.ndarray, obs: np.ndarray, masks: np.ndarray, world_size: int
    ) -> None:
        """Choose the whole order of every slot (one batched ``act`` per position); the
        observations' first ``world_size`` values are the world's, the rest the mask."""
        rows = obs.copy()
        mask = masks.copy()
        lengths = mask.sum(axis=1)
        for position in range(int(lengths.max(initial=0))):
            live = np.flatnonzero(lengths > position)
            rows[live, world_size:] = mask[live]
            decision = act(slots[live], rows[live], mask[live])
            owners = slots[live]
            self.obs[owners, position] = rows[live]
            self.masks[owners, position] = mask[live]
            self.actions[owners, position] = decision.actions
            self.log_probs[owners, position] = decision.log_probs
            mask[live, decision.actions] = False
        self.length[slots] = lengths
        self.cursor[slots] = 0

    def next_position(self, slot: int) -> int:
        """The current child finished: the next position of the order, or -1 when the
        order is exhausted."""
        position = int(self.cursor[slot]) + 1
        if position >= self.length[slot]:
            return -1
        self.cursor[slot] = position
        return position

    def clear(self, slot: int) -> None:
        self.length[slot] = 0
        self.cursor[slot] = 0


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
