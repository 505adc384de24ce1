"""Parked learning nodes: a running ``Learn`` whose next tick would only ask for a decision.

While its goal neither holds nor has become impossible and its ``max_steps`` are not used
up, a RUNNING ``Learn`` node's tick only counts a decision and asks its brain for one. Below
nodes that only pass RUNNING up (``TreeNode.passes_running``) it parks its tree
(``Tree.park``) on its brain's ``ParkedSlots``, which checks the goals of every parked copy
at once (``GoalsSettled``) and renews the requests of those that keep waiting, so the
episode loop ticks only the trees whose tick would change something. Renewed requests are
put back in copy order before they are answered (``RequestQueue.in_copy_order``): the
learner sees the same batches as when every tree is ticked.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from mdrlbt.learning.brains import RequestQueue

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
