"""The decision requests of one brain's slots in one control step.

While the trees tick, learning nodes only register requests (``add``), each slot at most
once per control step; the brain then takes them all (``take``) and answers them in one
batch. A node halted after asking cancels its request (``cancel``); asked again in the same
step, it reuses its row. ``tick`` counts control steps; ``asked_at[slot]`` is the step a
slot last asked in (nodes read it to count their decisions).
"""

from __future__ import annotations

import numpy as np


class RequestQueue:
    def __init__(self, slots: int, actions: int) -> None:
        self.tick = 0
        self.asked_at = np.full(slots, -1, dtype=np.int64)
        self.count = 0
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
