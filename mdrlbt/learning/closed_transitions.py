"""Closed transitions of a brain waiting to be handed to its learner as one batch.

When a brain closes open transitions (``open_transitions``) it stages them here, copied
column-wise into preallocated arrays; they go to the learner as one ``Transitions`` batch
per answer round, where each slot appears at most once (the learner's GAE follows each
slot's transitions in batch order).
"""

from __future__ import annotations

import numpy as np

from mdrlbt.learning.open_transitions import OpenTransitions
from mdrlbt.rl.buffers import TransitionStore
from mdrlbt.rl.transitions import ActionSpace, Transitions


class Staging(TransitionStore):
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
