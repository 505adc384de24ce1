"""``SetNearest``: choose the nearest listed object worth visiting, by path around the walls.

The MDRL-BT paper's hand-written baseline visits its objects in a fixed order; a designer
writing a plain BT would rather go to the nearest one next. ``SetNearest`` writes into
``output_key`` the name of the nearest of its ``objects`` (for a ``MoveTo: {object:
"{key}"}`` after it) among those that are

- visible (present, not used up) and reachable,
- worth visiting now (``task_rules.worth_visiting``: a task open by its stage and doable
  with the items held, or an item some pending task still needs),
- not within reach already (the coming step uses those).

It returns RUNNING when the only objects worth visiting are within reach (the coming step
uses them, and may open the next stage), FAILURE when none is worth visiting or reachable.
Distances are shortest paths on the navigation grid (``navigation.NavGrid``), the table
``MoveTo`` steers by, so a victim behind a wall counts as far. Ties go to the first listed.

A loop over it visits everything in a greedy order::

    ForceSuccess:
      child:
        Repeat:
          num_cycles: -1
          child:
            Sequence:
              children:
                - SetNearest: {objects: "victim1,victim2,fire1,extinguisher1", output_key: "{next}"}
                - MoveTo: {object: "{next}"}
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from mdrlbt.bt.node import ActionNode
from mdrlbt.bt.ports import Constant
from mdrlbt.bt.status import FAILURE, RUNNING, SUCCESS, Status
from mdrlbt.sim.copy_view import CopyView
from mdrlbt.sim.navigator import grid_for
from mdrlbt.sim.scenario_catalog import split_names
from mdrlbt.sim.task_rules import worth_visiting

if TYPE_CHECKING:
    from mdrlbt.sim.world import World


def object_indices(text: str, world: World, label: str) -> npt.NDArray[np.intp]:
    """Indices of the listed objects; ``ValueError`` naming the valid ones."""
    names = world.rules.object_names
    indices = []
    for _, name in split_names(text):
        if name not in names:
            valid = ", ".join(names)
            raise ValueError(
                f"{label}: object {name!r} is not in scenario {world.config.scenario} "
                f"(valid: {valid})"
            )
        indices.append(names.index(name))
    return np.array(indices, dtype=np.intp)


class SetNearest(ActionNode):
    """See the module docstring; ports ``objects`` (names separated by commas) and
    ``output_key``."""

    __slots__ = ("objects", "output", "text", "indices", "world", "copy")

    def setup(self) -> None:
        self.objects = self.ports["objects"]
        self.output = self.ports["output_key"]
        self.text: str | None = None
        self.indices = np.zeros(0, dtype=np.intp)
        self.world: World | None = None
        self.copy = -1
        context = self.tree.context
        if isinstance(context, CopyView):
            self.world, self.copy = context.world, context.index
            if isinstance(self.objects, Constant):
                self._resolve()

    def _resolve(self) -> None:
        text = self.objects.get()
        if text != self.text and self.world is not None:
            self.indices = object_indices(text, self.world, self.label)
            self.text = text

    def tick(self) -> Status:
        world, copy = self.world, self.copy
        if world is None:
            raise RuntimeError(
                f"{self.label} needs a scenario: build its tree with a TreeContext "
                "(mdrlbt.run.prepare does) as the context"
            )
        self._resolve()
        chosen = nearest_worth_visiting(world, copy, self.indices)
        if chosen == WAIT:
            return RUNNING
        if chosen == NONE:
            return FAILURE
        self.output.set(world.rules.object_names[chosen])
        return SUCCESS


NONE = -1
"""No listed object is worth visiting."""
WAIT = -2
"""Only objects within reach already are: the coming step uses them."""


def nearest_worth_visiting(world: World, copy: int, candidates: npt.NDArray[np.intp]) -> int:
    """The object index among ``candidates`` that ``SetNearest`` chooses, or NONE or WAIT."""
    state = world.state
    rows = np.array([copy])
    worth = worth_visiting(world.rules, state, rows)[0, candidates]
    worth &= state.visible[copy, candidates]
    if not worth.any():
        return NONE
    # MoveTo's own test: a choice within reach would make MoveTo succeed at once, and a loop
    # of SetNearest and MoveTo would then go round within one tick
    offset = state.object_xy[copy, candidates] - world.agent_xy[copy]
    within_reach = (offset * offset).sum(axis=1) <= world.rules.reach_radius[candidates] ** 2
    to_go = worth & ~within_reach
    if not to_go.any():
        return WAIT
    grid = grid_for(world)
    ax, ay = world.agent_xy[copy]
    start = grid.free_cell_at(float(ax), float(ay))
    cells = grid.free_cell_of(state.object_xy[copy, candidates])
    grid.ensure(cells)
    distance = np.where(to_go, grid.distance[cells, start], np.inf)
    best = int(np.argmin(distance))
    return int(candidates[best]) if np.isfinite(distance[best]) else NONE
