"""The navigation grid: free cells, shortest-path next hops, exact segment clearance."""

from __future__ import annotations

import numpy as np
import pytest

from mdrlbt.sim.geometry import Walls
from mdrlbt.sim.navigation import UNREACHABLE, NavGrid, build_grid, segments_clear

RADIUS = 0.35


def _boxes(*boxes: tuple[float, float, float, float]) -> Walls:
    """Axis-aligned walls given as (centre x, centre y, half x, half y)."""
    table = np.array(boxes, dtype=np.float64)
    count = len(table)
    return Walls(table[:, :2], table[:, 2:], np.ones(count), np.zeros(count))


OUTER = (
    (0, 5.125, 5.25, 0.125),
    (0, -5.125, 5.25, 0.125),
    (5.125, 0, 0.125, 5),
    (-5.125, 0, 0.125, 5),
)
# A wall across the middle (x = 0) with one gap at y in [2.5, 5]
SPLIT = _boxes(*OUTER, (0.0, -1.25, 0.125, 3.75))
# The same arena with the gap closed except a sealed pocket in the north-east corner
SEALED = _boxes(*OUTER, (3.0, 3.0, 0.125, 2.0), (4.0, 1.125, 1.0, 0.125))


@pytest.fixture(scope="module")
def split_grid() -> NavGrid:
    grid = build_grid(SPLIT, RADIUS)
    grid.ensure(np.flatnonzero(grid.free))
    return grid


def test_free_cells_keep_the_agent_off_the_walls(split_grid: NavGrid) -> None:
    free = split_grid.centres[split_grid.free]
    assert SPLIT.distance(free).min() > RADIUS
    blocked = split_grid.centres[~split_grid.free]
    inside = (np.abs(blocked) < 5.0).all(axis=1)
    assert SPLIT.distance(blocked[inside]).min(axis=1).max() <= RADIUS + 0.15


def test_every_path_steps_between_free_neighbours_clear_of_walls(split_grid: NavGrid) -> None:
    rng = np.random.default_rng(0)
    free = np.flatnonzero(split_grid.free)
    for start, target in rng.choice(free, size=(40, 2)):
        path = split_grid.path(int(start), int(target))
        assert path[0] == start and path[-1] == target
        cells = np.array(path)
        assert split_grid.free[cells].all()
        rows, cols = np.divmod(cells, split_grid.cols)
        assert (np.maximum(np.abs(np.diff(rows)), np.abs(np.diff(cols))) == 1).all()
        centres = split_grid.centres[cells]
        assert segments_clear(SPLIT, centres[:-1], centres[1:], RADIUS).all()


def test_paths_across_the_split_go_through_the_gap(split_grid: NavGrid) -> None:
    start = split_grid.free_cell_at(-3.0, -3.0)
    target = split_grid.free_cell_at(3.0, -3.0)
    centres = split_grid.centres[split_grid.path(start, target)]
    crossing = centres[np.abs(centres[:, 0]) < 0.3]
    assert len(crossing) > 0 and crossing[:, 1].min() > 2.5


def test_next_hops_reach_every_reachable_cell(split_grid: NavGrid) -> None:
    free = np.flatnonzero(split_grid.free)
    targets, starts = np.meshgrid(free, free, indexing="ij")
    cells = starts.copy()
    for _ in range(len(free)):
        cells = split_grid.next_cell[targets, cells]
        if (cells == targets).all():
            break
    assert (cells == targets).all()
    assert np.isfinite(split_grid.distance[np.ix_(free, free)]).all()


def test_a_sealed_pocket_is_unreachable_from_outside() -> None:
    grid = build_grid(SEALED, RADIUS)
    inside, outside = grid.free_cell_at(4.2, 3.5), grid.free_cell_at(-3.0, -3.0)
    assert grid.reachable_from(outside, outside)
    assert not grid.reachable_from(outside, inside)
    assert grid.next_cell[inside, outside] == UNREACHABLE
    assert grid.path(outside, inside) == []


@pytest.mark.parametrize(
    ("start", "end", "clear"),
    [
        ((-3.0, -3.0), (3.0, -3.0), False),  # through the middle wall
        ((-3.0, 3.75), (3.0, 3.75), True),  # through the gap
        ((-0.4, -4.0), (-0.4, 2.0), False),  # alongside the wall, closer than the radius
        ((-0.6, -4.0), (-0.6, 2.0), True),  # alongside, farther than the radius
        ((-3.0, 2.3), (3.0, 2.9), False),  # clips the wall's end corner
        ((1.0, 1.0), (1.0, 1.0), True),  # a point in the open
    ],
)
def test_segments_clear_is_exact(
    start: tuple[float, float], end: tuple[float, float], clear: bool
) -> None:
    result = segments_clear(SPLIT, np.array([start]), np.array([end]), RADIUS)
    assert result.tolist() == [clear]
