"""Whole child orders chosen at once: the literal reading of Algorithm 1 and equation (9).

At the start of an option node in ``mode="order"`` its policy gives an index order
``(i_1, ..., i_N)`` from the global state ``s_0``: a sequence of masked choices, each one
among the children not yet placed (the observation carries that mask, so position j sees
which children are still unplaced). This samples the order by the chain rule
(Plackett-Luce), and each choice is one transition: ``(s_0, mask_j) -> i_j``, its reward the
reward of child ``i_j``'s run (equation 11), its next state ``(s_0, mask_{j+1})``; summed over
the order these give equation (12)'s reward of the whole order.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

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
