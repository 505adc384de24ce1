"""One control step of every copy's tree, with all decisions answered in batches.

1. every brain starts a new control step; every given copy's tree is ticked once (learning
   nodes register decision requests and return RUNNING);
2. option brains answer their requests (one batched ``act`` each) and the trees of the copies
   whose option node just received its choice are ticked again, at the same simulated time,
   so that choosing a child never costs the copy a step; this repeats while new option
   requests appear, at most ``max_rounds`` times (nested options need one round per level,
   and a child that finishes at once needs another; requests left after the last round are
   answered too, and the tree takes its choice on the next control step);
3. every brain answers what is left (action brains: the copies' controls for this step).

A tree ticked again in step 2 re-runs, at the same simulated time, whatever its parents tick
before the option node: conditions, reactive re-checks and decorators see an unchanged world
and give the same answers; learning action nodes ask only once per control step. A node
with a side effect per tick (a script incrementing a counter) placed before an option node
would see it twice in such a step.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mdrlbt.bt.status import Status
from mdrlbt.bt.tree import Tree
from mdrlbt.learning.brain import Brain, BrainKind

DEFAULT_MAX_ROUNDS = 8


class ControlLoop:
    def __init__(
        self, trees: Sequence[Tree], brains: Sequence[Brain], max_rounds: int = DEFAULT_MAX_ROUNDS
    ) -> None:
        self.trees = list(trees)
        self.brains = list(brains)
        self.option_brains = [b for b in brains if b.kind is BrainKind.OPTION]
        self.max_rounds = max_rounds
        self.statuses = np.zeros(len(self.trees), dtype=np.int8)
        self.rounds_used = 0

    def tick(self, copies: np.ndarray) -> np.ndarray:
        """Tick the trees of ``copies`` (indices) for one control step; returns every copy's
        last root status (``Status`` values) after the step's rounds."""
        for brain in self.brains:
            brain.new_control_step()
        trees, statuses = self.trees, self.statuses
        for copy in copies.tolist():
            statuses[copy] = trees[copy].tick_once()
        self.rounds_used = 0
        for _ in range(self.max_rounds):
            again = self._answer_options()
            if again is None:
                break
            self.rounds_used += 1
            for copy in again.tolist():
                statuses[copy] = trees[copy].tick_once()
        for brain in self.brains:
            brain.answer()
        return statuses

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


def finished(statuses: np.ndarray) -> np.ndarray:
    """Mask of copies whose root returned SUCCESS or FAILURE."""
    return (statuses == Status.SUCCESS) | (statuses == Status.FAILURE)
