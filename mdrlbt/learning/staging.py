"""Closed transitions of a brain waiting to be handed to its learner as one batch.

Transitions are staged column-wise in preallocated arrays and given to the learner as one
``Transitions`` batch per answer round, where each slot appears at most once (the learner's
GAE follows each slot's transitions in batch order).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mdrlbt.rl.buffers import TransitionStore
from mdrlbt.rl.transitions import ActionSpace, Transitions

if TYPE_CHECKING:
    from mdrlbt.learning.brain import Brain


class Staging(TransitionStore):
    """A batch being staged: :class:`TransitionStore`'s columns, filled from a brain's
    pending transitions (``add``) and handed over as views (``take``)."""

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
        brain: Brain,
        slots: np.ndarray,
        next_obs: np.ndarray,
        next_masks: np.ndarray | None,
        terminated: bool,
        truncated: bool,
    ) -> None:
        start, end = self.count, self.count + slots.shape[0]
        rows = slice(start, end)
        self.slots[rows] = slots
        self.obs[rows] = brain.pending_obs[slots]
        self.next_obs[rows] = next_obs
        self.actions[rows] = brain.pending_action[slots]
        self.rewards[rows] = brain.pending_reward[slots]
        # A child that finishes at once spans zero steps; the learner counts at least one.
        np.maximum(brain.pending_steps[slots], 1, out=self.steps[rows], casting="unsafe")
        self.terminated[rows] = terminated
        self.truncated[rows] = truncated
        self.log_probs[rows] = brain.pending_log_prob[slots]
        if next_masks is not None:
            self._with_masks = True
            self.masks[rows] = brain.pending_mask[slots]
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
