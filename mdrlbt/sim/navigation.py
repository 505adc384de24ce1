"""Shortest paths over an arena's walls: an occupancy grid and a next-hop table.

The arena (the bounding box of its wall boxes and of the placement region) is cut into
square cells; a cell is free when its centre is farther than the agent's radius plus a
margin from every wall, i.e. the walls are inflated by the agent's footprint (configuration
space). Moves go to the 8 neighbours (cost 1, or sqrt 2 diagonally; a diagonal move needs
both orthogonal neighbours free, so paths never cut a wall's corner).

``NavGrid`` holds the all-pairs tables ``distance[target, cell]`` and
``next_cell[target, cell]``. A target's row is computed the first time it is asked for,
for all new targets of a call at once (a batched Bellman-Ford relaxation over the grid with
numpy slices), and kept: in a long evaluation every reachable cell becomes a target once,
and each later query is an array lookup. This plays the role of Unity's baked NavMesh used
by the MDRL-BT paper's plain-BT baseline (section 5).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from mdrlbt.sim.geometry import FloatArray, Walls

IntArray = npt.NDArray[np.intp]
UNREACHABLE = -1
DEFAULT_CELL = 0.5
DEFAULT_MARGIN = 0.15
"""Metres kept between the agent's rim and a wall at a free cell's centre."""
_MOVES = tuple(
    (dy, dx, math.sqrt(2.0) if dy and dx else 1.0)
    for dy in (-1, 0, 1)
    for dx in (-1, 0, 1)
    if dy or dx
)


def _window(offset: int, size: int) -> slice:
    """Cells whose neighbour at ``offset`` along an axis of ``size`` cells exists."""
    return slice(max(0, -offset), size - max(0, offset))


@dataclass
class NavGrid:
    origin: FloatArray
    """(x, y) of the grid's lower-left corner."""
    cell: float
    rows: int
    cols: int
    free: npt.NDArray[np.bool_]
    """(rows * cols,) whether the agent's centre may be in each cell."""
    nearest_free: IntArray
    """(cells,) the free cell nearest to each cell (itself when free)."""
    centres: FloatArray
    """(cells, 2) the centre of each cell."""
    distance: npt.NDArray[np.float32] = field(init=False)
    next_cell: npt.NDArray[np.int32] = field(init=False)
    known: npt.NDArray[np.bool_] = field(init=False)
    """(cells,) targets whose rows are computed."""
    _step_cost: list[npt.NDArray[np.float32]] = field(init=False)

    def __post_init__(self) -> None:
        cells = self.rows * self.cols
        self.distance = np.full((cells, cells), np.inf, dtype=np.float32)
        self.next_cell = np.full((cells, cells), UNREACHABLE, dtype=np.int32)
        self.known = np.zeros(cells, dtype=bool)
        self._step_cost = [self._move_cost(dy, dx, w) for dy, dx, w in _MOVES]

    @property
    def cells(self) -> int:
        return self.rows * self.cols

    def _move_cost(self, dy: int, dx: int, weight: float) -> npt.NDArray[np.float32]:
        """Cost of moving from each cell of the move's window to its neighbour (inf if not
        allowed), shape of the window."""
        free = self.free.reshape(self.rows, self.cols)
        ys, xs = _window(dy, self.rows), _window(dx, self.cols)
        here = free[ys, xs]
        there = free[_window(-dy, self.rows), _window(-dx, self.cols)]
        allowed = here & there
        if dy and dx:
            allowed &= free[_window(-dy, self.rows), xs] & free[ys, _window(-dx, self.cols)]
        return np.where(allowed, np.float32(weight), np.float32(np.inf)).astype(np.float32)

    def cell_of(self, xy: FloatArray) -> IntArray:
        """The cell containing each point (..., 2), clamped to the grid."""
        col = np.floor((xy[..., 0] - self.origin[0]) / self.cell).astype(np.intp)
        row = np.floor((xy[..., 1] - self.origin[1]) / self.cell).astype(np.intp)
        col = np.clip(col, 0, self.cols - 1)
        row = np.clip(row, 0, self.rows - 1)
        return row * self.cols + col

    def free_cell_at(self, x: float, y: float) -> int:
        """``free_cell_of`` for one point, without arrays."""
        col = min(max(math.floor((x - self.origin[0]) / self.cell), 0), self.cols - 1)
        row = min(max(math.floor((y - self.origin[1]) / self.cell), 0), self.rows - 1)
        return int(self.nearest_free[row * self.cols + col])

    def reachable_from(self, start: int, target: int) -> bool:
        """Whether free cell ``target`` can be reached from free cell ``start``."""
        if not self.known[target]:
            self.ensure(np.array([target]))
        return bool(np.isfinite(self.distance[target, start]))

    def free_cell_of(self, xy: FloatArray) -> IntArray:
        return self.nearest_free[self.cell_of(xy)]

    def ensure(self, targets: IntArray) -> None:
        """Compute the rows of the targets (cell indices) not known yet, all at once."""
        missing = np.unique(targets[~self.known[targets]])
        if len(missing) == 0:
            return
        field_ = np.full((len(missing), self.rows, self.cols), np.inf, dtype=np.float32)
        field_.reshape(len(missing), -1)[np.arange(len(missing)), missing] = 0.0
        while True:
            before = field_.copy()
            for (dy, dx, _), cost in zip(_MOVES, self._step_cost, strict=True):
                ys, xs = _window(dy, self.rows), _window(dx, self.cols)
                through = field_[:, _window(-dy, self.rows), _window(-dx, self.cols)] + cost
                np.minimum(field_[:, ys, xs], through, out=field_[:, ys, xs])
            if np.array_equal(before, field_):
                break
        self.distance[missing] = field_.reshape(len(missing), -1)
        self.next_cell[missing] = self._next_hops(field_, missing)
        self.known[missing] = True

    def _next_hops(self, field_: npt.NDArray[np.float32], targets: IntArray) -> np.ndarray:
        """For each target's field, the neighbour each cell should move to next."""
        count = len(targets)
        best = np.full((count, self.rows, self.cols), np.inf, dtype=np.float32)
        hop = np.full((count, self.rows, self.cols), UNREACHABLE, dtype=np.int32)
        index = np.arange(self.cells, dtype=np.int32).reshape(self.rows, self.cols)
        for (dy, dx, _), cost in zip(_MOVES, self._step_cost, strict=True):
            ys, xs = _window(dy, self.rows), _window(dx, self.cols)
            through = field_[:, _window(-dy, self.rows), _window(-dx, self.cols)] + cost
            better = through < best[:, ys, xs]
            best[:, ys, xs] = np.where(better, through, best[:, ys, xs])
            neighbour = index[_window(-dy, self.rows), _window(-dx, self.cols)]
            hop[:, ys, xs] = np.where(better, neighbour, hop[:, ys, xs])
        flat = hop.reshape(count, -1)
        flat[np.arange(count), targets] = targets  # at the target: stay
        flat[~np.isfinite(field_.reshape(count, -1))] = UNREACHABLE
        return flat

    def reachable(self, start: IntArray, target: IntArray) -> npt.NDArray[np.bool_]:
        self.ensure(target)
        return np.isfinite(self.distance[target, start])

    def path(self, start: int, target: int) -> list[int]:
        """The cells from ``start`` to ``target`` (both free cells), [] if unreachable."""
        self.ensure(np.array([target]))
        if not np.isfinite(self.distance[target, start]):
            return []
        cells = [start]
        while cells[-1] != target:
            cells.append(int(self.next_cell[target, cells[-1]]))
        return cells


def build_grid(
    walls: Walls,
    radius: float,
    cell: float = DEFAULT_CELL,
    margin: float = DEFAULT_MARGIN,
    region: tuple[FloatArray, FloatArray] | None = None,
) -> NavGrid:
    """The grid for an agent of ``radius`` over the box holding the walls and ``region``
    (the placement region's corners: the whole arena of a scene without walls)."""
    boxes = [walls.bounds()] if walls.count else []
    if region is not None:
        boxes.append((np.asarray(region[0], dtype=float), np.asarray(region[1], dtype=float)))
    if not boxes:
        raise ValueError("a navigation grid needs walls or a region to cover")
    low = np.min([box[0] for box in boxes], axis=0)
    high = np.max([box[1] for box in boxes], axis=0)
    cols = int(math.ceil((high[0] - low[0]) / cell))
    rows = int(math.ceil((high[1] - low[1]) / cell))
    ys, xs = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    centres = np.stack([low[0] + (xs + 0.5) * cell, low[1] + (ys + 0.5) * cell], axis=-1)
    centres = centres.reshape(-1, 2)
    free = walls.clear_of(centres, radius + margin)
    free_index = np.flatnonzero(free)
    if len(free_index) == 0:
        raise ValueError(f"no free cell: walls leave no room for an agent of radius {radius} m")
    gaps = np.linalg.norm(centres[:, None, :] - centres[None, free_index, :], axis=-1)
    nearest = free_index[np.argmin(gaps, axis=1)]
    return NavGrid(low, cell, rows, cols, free, nearest.astype(np.intp), centres)


def segments_clear(
    walls: Walls, start: FloatArray, end: FloatArray, radius: float
) -> npt.NDArray[np.bool_]:
    """Whether a disc of ``radius`` sliding from each ``start`` to ``end`` (..., 2) stays
    clear of every wall. Each wall box is grown by ``radius`` on every side (square corners,
    so a way passing diagonally close to a corner counts as blocked: safe for navigation)
    and the segment is clipped against it in the wall's frame (slab test)."""
    shape = np.broadcast_shapes(start.shape, end.shape)[:-1]
    if walls.count == 0:
        return np.ones(shape, dtype=bool)
    # Walls on a leading axis: each numpy pass covers every wall, and the final reduction
    # runs over whole rows rather than along a short last axis.
    lead = (walls.count,) + (1,) * len(shape)
    centre_x, centre_y = walls.centre[:, 0].reshape(lead), walls.centre[:, 1].reshape(lead)
    cos, sin = walls.cos.reshape(lead), walls.sin.reshape(lead)
    entry = np.zeros((walls.count, *shape))
    leave = np.ones((walls.count, *shape))
    from_x, from_y = start[..., 0] - centre_x, start[..., 1] - centre_y
    to_x, to_y = end[..., 0] - centre_x, end[..., 1] - centre_y
    local_from = (from_x * cos + from_y * sin, -from_x * sin + from_y * cos)
    local_to = (to_x * cos + to_y * sin, -to_x * sin + to_y * cos)
    for axis in (0, 1):
        a = local_from[axis]
        along = local_to[axis] - a
        grown = walls.half[:, axis].reshape(lead) + radius
        flat = np.abs(along) < 1e-12
        with np.errstate(divide="ignore", invalid="ignore"):
            inverse = 1.0 / np.where(flat, 1.0, along)
            t1 = (-grown - a) * inverse
            t2 = (grown - a) * inverse
        inside_slab = np.abs(a) < grown
        t_low = np.where(flat, np.where(inside_slab, -np.inf, np.inf), np.minimum(t1, t2))
        t_high = np.where(flat, np.where(inside_slab, np.inf, -np.inf), np.maximum(t1, t2))
        np.maximum(entry, t_low, out=entry)
        np.minimum(leave, t_high, out=leave)
    return np.all(entry > leave, axis=0)
