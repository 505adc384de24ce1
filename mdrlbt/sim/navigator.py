"""Scripted navigation of every copy: ``MoveTo`` nodes request, one numpy pass answers.

A ``MoveTo`` node ticked in copy ``i`` calls ``request(i, object)`` and returns RUNNING;
between the trees' tick and the world's step the episode loop calls ``answer()``, which
chooses the move4 action of every requesting copy at once and writes it into the shared
action array (the same place learning brains write theirs). Per requesting copy:

1. the path: the agent's and the goal's grid cells, and the next few hops of the shortest
   path between them (``NavGrid``); the aim is the goal itself when the straight way to it
   is clear of the (inflated) walls, else the farthest of those hops that is;
2. the rules: objects the agent must not come near now (a fire while holding no fitting
   extinguisher: ``hazard``; a task object whose stage is not open: ``order``; a fire while
   holding only unfitting extinguishers: ``wrong_item``)
   are discs to go around: when the way to the aim crosses one, the aim becomes the
   tangent of that disc on the side the way passes;
3. the move: ``steering.steer`` toward the aim.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from mdrlbt.sim.geometry import FloatArray, Walls
from mdrlbt.sim.navigation import UNREACHABLE, NavGrid, build_grid, segments_clear
from mdrlbt.sim.steering import SteeringGains, steer
from mdrlbt.sim.task_rules import open_tasks

if TYPE_CHECKING:
    from mdrlbt.sim.world import World

LOOKAHEAD_HOPS = 4
PATH_MARGIN = 0.08
"""Metres between the agent's rim and a wall along a straight way it takes."""
AVOID_MARGIN = 0.5
"""Metres added to a rule's radius around an object to keep away from."""
SIDE_TOLERANCE = 0.1
"""Sine of the angle below which a way heads straight at a zone's centre."""
_GRIDS: dict[tuple[str, float], NavGrid] = {}


def grid_for(world: World) -> NavGrid:
    """The navigation grid of ``world``'s scene with every free cell's row computed, shared
    by every world of that scene."""
    key = (str(world.task.path), float(world.config.agent.radius))
    grid = _GRIDS.get(key)
    if grid is None:
        placement = world.config.placement
        region = (
            np.array([placement.x[0], placement.y[0]]),
            np.array([placement.x[1], placement.y[1]]),
        )
        grid = _GRIDS[key] = build_grid(world.scene.walls, world.config.agent.radius, region=region)
        grid.ensure(np.flatnonzero(grid.free))
    return grid


def path_aim(
    grid: NavGrid, walls: Walls, xy: FloatArray, goal_xy: FloatArray, radius: float
) -> tuple[FloatArray, FloatArray, npt.NDArray[np.bool_]]:
    """Where agents at ``xy`` (M, 2) head next on their way to ``goal_xy`` (M, 2): the goal
    itself when a disc of ``radius`` slides straight to it clear of the walls, else the
    farthest of the next ``LOOKAHEAD_HOPS`` cells of the shortest path that it slides
    straight to. Returns the aims (M, 2); the metres left from each aim to its goal along
    the path (0 when the aim is the goal); and whether the goal is unreachable from the
    agent's cell (then the aim is the goal and the rest 0, as if the way were straight)."""
    aim = goal_xy.copy()
    rest = np.zeros(len(xy))
    direct = segments_clear(walls, xy, goal_xy, radius)
    stuck = np.zeros(len(xy), dtype=bool)
    if direct.all():
        return aim, rest, stuck
    detour = np.flatnonzero(~direct)
    start = grid.free_cell_of(xy[detour])
    target = grid.free_cell_of(goal_xy[detour])
    grid.ensure(target)
    hops = np.empty((len(detour), LOOKAHEAD_HOPS), dtype=np.intp)
    cell = start
    for hop in range(LOOKAHEAD_HOPS):
        cell = np.where(cell == UNREACHABLE, UNREACHABLE, grid.next_cell[target, cell])
        hops[:, hop] = cell
    lost = hops[:, 0] == UNREACHABLE
    stuck[detour] = lost
    centres = grid.centres[np.maximum(hops, 0)]
    visible = segments_clear(walls, xy[detour, None, :], centres, radius)
    visible[:, 0] = True  # the next hop is a neighbour: always take at least that one
    farthest = LOOKAHEAD_HOPS - 1 - np.argmax(visible[:, ::-1], axis=1)
    chosen = np.arange(len(detour))
    aim_cell = hops[chosen, farthest]
    path_left = grid.cell * grid.distance[target, np.maximum(aim_cell, 0)]
    last_leg = np.hypot(*(goal_xy[detour] - grid.centres[target]).T)
    aim[detour] = np.where(lost[:, None], goal_xy[detour], centres[chosen, farthest])
    rest[detour] = np.where(lost, 0.0, path_left + last_leg)
    return aim, rest, stuck


class Navigator:
    def __init__(
        self, world: World, actions: npt.NDArray[np.int64], gains: SteeringGains | None = None
    ) -> None:
        self.world = world
        self.actions = actions
        self.gains = gains if gains is not None else SteeringGains()
        self.grid = grid_for(world)
        n = world.n_envs
        self.requested = np.zeros(n, dtype=bool)
        self.goal = np.zeros(n, dtype=np.intp)
        self.unreachable = np.zeros(n, dtype=bool)
        self.detour_side = np.ones(n)
        """+1: pass zones keeping them on the right (counterclockwise), -1: on the left."""
        self._episode = np.full(n, -1, dtype=np.int64)
        """The episode each copy's steering state belongs to: a new one starts afresh, so an
        episode steers the same whichever episodes its copy played before."""
        self.path_radius = world.config.agent.radius + PATH_MARGIN
        self._reach2 = np.array([float(r) ** 2 for r in world.rules.reach_radius])
        """Each object's squared reach radius, as ``MoveTo`` computes it."""
        self._task_radius = self._rule_radii()

    def _rule_radii(self) -> npt.NDArray[np.float64]:
        """(3, T): the radius to keep from each task's object while each rule would break:
        hazard, wrong item, order. Every rule the scenario has is kept, even one whose
        penalty is 0 (it is still counted as broken)."""
        config, rules = self.world.config, self.world.rules
        reach = rules.reach_radius[rules.task_object]
        radii = np.zeros((3, len(rules.task_names)))
        radii[0] = config.rules.hazard_radius + AVOID_MARGIN
        radii[1] = reach + AVOID_MARGIN
        radii[2] = reach + AVOID_MARGIN
        return radii

    # ---- what MoveTo nodes call
    def request(self, copy: int, obj: int) -> None:
        self.requested[copy] = True
        self.goal[copy] = obj

    def cancel(self, copy: int) -> None:
        self.requested[copy] = False

    def wake(self, copies: npt.NDArray[np.intp]) -> npt.NDArray[np.bool_]:
        """Of ``copies``, whose trees a RUNNING ``MoveTo`` parked, those whose MoveTo would not
        return RUNNING if ticked now (its object gone, unreachable, or within reach: the
        same tests, in the same arithmetic, as ``MoveTo.tick``); the others' requests are
        renewed, as their ticks would."""
        world = self.world
        goal = self.goal[copies]
        goal_xy = world.state.object_xy[copies, goal]
        agent_xy = world.agent_xy[copies]
        dx = goal_xy[:, 0] - agent_xy[:, 0]
        dy = goal_xy[:, 1] - agent_xy[:, 1]
        woken = (
            ~world.state.visible[copies, goal]
            | self.unreachable[copies]
            | (dx * dx + dy * dy <= self._reach2[goal])
        )
        self.requested[copies[~woken]] = True
        return woken

    def ticked(self) -> None:
        """Nothing to do: the navigator answers its requests in any order."""

    def can_reach(self, copy: int, obj: int) -> bool:
        world = self.world
        grid = self.grid
        ax, ay = world.agent_xy[copy]
        ox, oy = world.state.object_xy[copy, obj]
        return grid.reachable_from(grid.free_cell_at(ax, ay), grid.free_cell_at(ox, oy))

    # ---- what the episode loop calls between tick and step
    def answer(self) -> None:
        """Write the action of every copy that requested one since the last answer."""
        rows = np.flatnonzero(self.requested)
        if len(rows) == 0:
            return
        self.requested[rows] = False
        world = self.world
        fresh = rows[world.episode[rows] != self._episode[rows]]
        if len(fresh):
            self.detour_side[fresh] = 1.0
            self._episode[fresh] = world.episode[fresh]
        xy = world.agent_xy[rows]
        goal_xy = world.state.object_xy[rows, self.goal[rows]]
        aim, _, stuck = path_aim(self.grid, world.scene.walls, xy, goal_xy, self.path_radius)
        self.unreachable[rows] = stuck
        aim = self._around_rule_zones(rows, xy, aim)
        self.actions[rows] = steer(
            xy, world.agent_yaw[rows], world.agent_velocity[rows], aim, self.gains
        )

    def _around_rule_zones(self, rows: np.ndarray, xy: np.ndarray, aim: np.ndarray) -> np.ndarray:
        world = self.world
        state, rules = world.state, world.rules
        if not (world.context.needs_items or world.context.staged):  # no zone to go around
            return aim
        fitting = (state.holding[rows].astype(np.float64) @ rules.fits) > 0
        holding_any = state.holding[rows].any(axis=1)[:, None]
        pending = state.required[rows] & ~state.done[rows]
        lacks_item = rules.task_needs_item & ~fitting & ~state.done[rows]
        closed = pending & ~open_tasks(rules, state)[rows]
        radius = np.maximum.reduce(
            [
                np.where(lacks_item, self._task_radius[0], 0.0),
                np.where(lacks_item & holding_any & pending, self._task_radius[1], 0.0),
                np.where(closed, self._task_radius[2], 0.0),
            ]
        )
        objects = rules.task_object
        radius *= state.visible[rows][:, objects]
        radius[objects[None, :] == self.goal[rows][:, None]] = 0.0
        centre = state.object_xy[rows][:, objects]  # (R, T, 2)
        from_centre = xy[:, None, :] - centre
        agent_gap = np.hypot(from_centre[..., 0], from_centre[..., 1])
        way = aim - xy
        length2 = np.maximum((way * way).sum(axis=1), 1e-12)[:, None]
        t = np.clip(((centre - xy[:, None, :]) * way[:, None, :]).sum(axis=-1) / length2, 0, 1)
        closest = xy[:, None, :] + t[..., None] * way[:, None, :]
        gap = np.hypot(*(closest - centre).transpose(2, 0, 1))
        crossing = (radius > 0) & (gap < radius) & (agent_gap > radius)
        if not crossing.any():
            return aim
        first = np.argmin(np.where(crossing, t, np.inf), axis=1)
        hit = np.flatnonzero(crossing.any(axis=1))
        zone = first[hit]
        r = radius[hit, zone]
        d = agent_gap[hit, zone]
        to_centre = -from_centre[hit, zone] / d[:, None]
        ahead = way[hit]
        cross = to_centre[:, 0] * ahead[:, 1] - to_centre[:, 1] * ahead[:, 0]
        # nearly head-on, keep the side chosen before (else noise flips it every step)
        decided = np.abs(cross) > SIDE_TOLERANCE * np.hypot(ahead[:, 0], ahead[:, 1])
        copies = rows[hit]
        side = np.where(decided, np.sign(cross), self.detour_side[copies])
        self.detour_side[copies] = side
        spread = np.arcsin(np.clip(r / d, 0.0, 1.0)) * side
        cos, sin = np.cos(spread), np.sin(spread)
        x, y = to_centre[:, 0], to_centre[:, 1]
        tangent = np.stack([cos * x - sin * y, sin * x + cos * y], axis=1)
        reach = np.sqrt(np.maximum(d * d - r * r, 0.0)) + 1.0
        out = aim.copy()
        out[hit] = xy[hit] + tangent * reach[:, None]
        return out
