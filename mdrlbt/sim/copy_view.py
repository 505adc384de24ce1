"""``CopyView``: one copy of a ``World`` as the context of that copy's tree instance.

Scenario leaves of copy ``i`` read and act through it; its ``time`` is the copy's simulated
time, which is the clock a tree runtime of that copy should read. Names are resolved to
indices once (``world.object_index`` ...) by nodes at build time; the ``*_at`` accessors
take those indices so ticking does no name lookups.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from mdrlbt.sim.world import World


class CopyView:
    __slots__ = ("world", "index")

    def __init__(self, world: World, index: int) -> None:
        self.world = world
        self.index = index

    @property
    def time(self) -> float:
        """Simulated seconds since this copy's episode began (stops when it finishes)."""
        return float(self.world.state.time[self.index])

    @property
    def finished(self) -> bool:
        return bool(self.world.state.finished[self.index])

    @property
    def position(self) -> tuple[float, float]:
        x, y = self.world.agent_xy[self.index]
        return float(x), float(y)

    @property
    def heading(self) -> float:
        return float(self.world.agent_yaw[self.index])

    def task_done_at(self, task: int) -> bool:
        return bool(self.world.state.done[self.index, task])

    def task_required_at(self, task: int) -> bool:
        return bool(self.world.state.required[self.index, task])

    def holding_at(self, item: int) -> bool:
        return bool(self.world.state.holding[self.index, item])

    def visible_at(self, obj: int) -> bool:
        return bool(self.world.state.visible[self.index, obj])

    def present_at(self, obj: int) -> bool:
        return bool(self.world.state.present[self.index, obj])

    def object_position_at(self, obj: int) -> tuple[float, float]:
        x, y = self.world.state.object_xy[self.index, obj]
        return float(x), float(y)

    def distance_at(self, obj: int) -> float:
        offset = self.world.state.object_xy[self.index, obj] - self.world.agent_xy[self.index]
        return float(np.hypot(offset[0], offset[1]))

    def set_target_at(self, obj: int) -> None:
        self.world.set_target(self.index, obj)

    def finish(self) -> None:
        """Stop this copy's clock: its tree has returned Success or Failure."""
        self.world.state.finished[self.index] = True

    # name-based conveniences, for scripts and tests
    def task_done(self, name: str) -> bool:
        return self.task_done_at(self.world.task_index(name))

    def holding(self, name: str) -> bool:
        return self.holding_at(self.world.item_index(name))

    def visible(self, name: str) -> bool:
        return self.visible_at(self.world.object_index(name))

    def set_target(self, name: str) -> None:
        self.set_target_at(self.world.object_index(name))
