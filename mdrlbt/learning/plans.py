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

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from mdrlbt.learning.brain import Brain


class Plans:
    def __init__(self, slots: int, obs_size: int, actions: int) -> None:
        self.obs = np.zeros((slots, actions, obs_size), dtype=np.float32)
        self.actions = np.zeros((slots, actions), dtype=np.int64)
        self.log_probs = np.zeros((slots, actions), dtype=np.float32)
        self.masks = np.ones((slots, actions, actions), dtype=bool)
        self.length = np.zeros(slots, dtype=np.int64)
        self.cursor = np.zeros(slots, dtype=np.int64)

    def decide(
        self, brain: Brain, slots: np.ndarray, obs: np.ndarray, masks: np.ndarray
    ) -> np.ndarray:
        """Choose the whole order of every slot (one batched ``act`` per position); opens the
        first choice's transition and returns the first child of each slot."""
        assert brain.learner is not None
        world = brain.world_obs_size
        rows = obs.copy()
        mask = masks.copy()
        lengths = mask.sum(axis=1)
        for position in range(int(lengths.max(initial=0))):
            live = np.flatnonzero(lengths > position)
            rows[live, world:] = mask[live]
            decision = brain.act(slots[live], rows[live], mask[live])
            owners = slots[live]
            self.obs[owners, position] = rows[live]
            self.masks[owners, position] = mask[live]
            self.actions[owners, position] = decision.actions
            self.log_probs[owners, position] = decision.log_probs
            mask[live, decision.actions] = False
        self.length[slots] = lengths
        self.cursor[slots] = 0
        brain.open(
            slots,
            self.obs[slots, 0],
            self.actions[slots, 0],
            self.log_probs[slots, 0],
            self.masks[slots, 0],
        )
        return self.actions[slots, 0]

    def advance(self, brain: Brain, slot: int) -> int:
        """The current child finished: close its transition and open the next choice of the
        order; returns the next child, or -1 when the order is exhausted."""
        position = int(self.cursor[slot]) + 1
        if position >= self.length[slot]:
            return -1
        one = np.array([slot], dtype=np.int64)
        brain.close(one, self.obs[one, position], self.masks[one, position], False, False)
        brain.open(
            one,
            self.obs[one, position],
            self.actions[one, position],
            self.log_probs[one, position],
            self.masks[one, position],
        )
        self.cursor[slot] = position
        return int(self.actions[slot, position])

    def clear(self, slot: int) -> None:
        self.length[slot] = 0
        self.cursor[slot] = 0
