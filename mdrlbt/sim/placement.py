"""Random placement at reset: vectorized rejection sampling over all reset copies at once.

Footprints are circles. Each thing is placed in turn (fixed ones first, then the agent, then
the random objects); for every copy being reset a round draws ``CANDIDATES`` positions at
once, keeps those clear of the walls and of everything placed before (and, for objects, far
enough from the agent), and takes the first; copies with no valid candidate draw again.
Every copy draws from its own generator (its episode's: ``episode_seeds``), so a copy's
placement does not depend on the others reset with it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from mdrlbt.sim.geometry import FloatArray, Walls

CANDIDATES = 16


class PlacementError(RuntimeError):
    """No free position was found: the region is too small for the footprints asked."""


@dataclass(frozen=True)
class Footprints:
    """Things to place: index 0 is the agent, then the objects in task.yaml order."""

    names: tuple[str, ...]
    radius: FloatArray
    fixed: npt.NDArray[np.bool_]
    home: FloatArray
    """(K, 2) positions of fixed things (ignored for random ones)."""


@dataclass(frozen=True)
class Region:
    low: FloatArray
    high: FloatArray
    wall_clearance: float
    min_agent_distance: float
    max_tries: int


def _valid(
    candidates: FloatArray,
    index: int,
    placed: list[int],
    positions: FloatArray,
    footprints: Footprints,
    walls: Walls,
    region: Region,
) -> npt.NDArray[np.bool_]:
    radius = footprints.radius[index]
    valid = walls.clear_of(candidates, radius + region.wall_clearance)
    if placed:
        others = np.array(placed)
        gap = np.linalg.norm(candidates[:, :, None, :] - positions[:, None, others], axis=-1)
        needed = radius + footprints.radius[others]
        with_agent = (others == 0) | (index == 0)
        needed[with_agent] = np.maximum(needed[with_agent], region.min_agent_distance)
        valid &= (gap > needed).all(axis=-1)
    return valid


def place(
    generators: Sequence[np.random.Generator],
    footprints: Footprints,
    walls: Walls,
    region: Region,
) -> FloatArray:
    """Positions (count, K, 2) of every thing for one copy per generator, without
    overlaps."""
    count = len(generators)
    things = len(footprints.names)
    positions = np.zeros((count, things, 2))
    order = [k for k in range(things) if footprints.fixed[k]]
    order += [k for k in range(things) if not footprints.fixed[k]]
    placed: list[int] = []
    for index in order:
        if footprints.fixed[index]:
            positions[:, index] = footprints.home[index]
            placed.append(index)
            continue
        radius = footprints.radius[index]
        low, high = region.low + radius, region.high - radius
        pending = np.arange(count)
        for _ in range(region.max_tries):
            candidates = np.stack(
                [generators[row].uniform(low, high, size=(CANDIDATES, 2)) for row in pending]
            )
            valid = _valid(candidates, index, placed, positions[pending], footprints, walls, region)
            found = valid.any(axis=1)
            first = valid.argmax(axis=1)
            rows = pending[found]
            positions[rows, index] = candidates[found, first[found]]
            pending = pending[~found]
            if len(pending) == 0:
                break
        if len(pending):
            raise PlacementError(
                f"cannot place {footprints.names[index]!r} clear of the walls and of the "
                f"other objects in {region.max_tries * CANDIDATES} tries: enlarge the "
                "placement region or reduce radii and distances"
            )
        placed.append(index)
    return positions
