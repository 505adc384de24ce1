"""Objects that move by themselves (experiment 3's criminal), for all copies at once.

The paper: "the active criminal is moving all the time with a slow velocity and will stay
away from the agent within a certain distance". Each decision a mover's heading turns by a
random normal angle (``turn_std``) and it moves at ``wander_speed``; while the agent is
within ``flee_distance`` it heads straight away from the agent at ``flee_speed``. A move
that would hit a wall or leave the placement region is tried along x alone, then along y
alone (sliding along the wall); if both are blocked the mover stays and turns around.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from mdrlbt.sim.geometry import Walls
from mdrlbt.sim.task_config import TaskConfig
from mdrlbt.sim.task_rules import EpisodeState

FloatArray = npt.NDArray[np.float64]


class Movers:
    """The moving objects of a scenario and their headings (N, M)."""

    def __init__(self, config: TaskConfig, walls: Walls, n_envs: int, decision_seconds: float):
        names = list(config.objects)
        moving = [(i, s) for i, s in enumerate(config.objects.values()) if s.motion is not None]
        self.index = np.array([i for i, _ in moving], dtype=np.intp)
        motions = [s.motion for _, s in moving if s.motion is not None]
        self.wander_step = np.array([m.wander_speed for m in motions]) * decision_seconds
        self.flee_step = np.array([m.flee_speed for m in motions]) * decision_seconds
        self.flee_distance = np.array([m.flee_distance for m in motions])
        self.turn_std = np.array([m.turn_std for m in motions])
        clearance = config.placement.wall_clearance
        self.clearance = np.array([s.radius for _, s in moving]) + clearance
        self.low = np.array([config.placement.x[0], config.placement.y[0]])
        self.high = np.array([config.placement.x[1], config.placement.y[1]])
        self.walls = walls
        self.heading = np.zeros((n_envs, len(moving)))
        self.names = tuple(names[i] for i in self.index)

    @property
    def any(self) -> bool:
        return len(self.index) > 0

    def reset(self, rows: npt.NDArray[np.intp], draws: Sequence[np.random.Generator]) -> None:
        """Random headings for the movers of ``rows``, one generator (episode) per row."""
        if self.any:
            count = len(self.index)
            self.heading[rows] = [draw.uniform(-np.pi, np.pi, size=count) for draw in draws]

    def _free(self, xy: FloatArray) -> npt.NDArray[np.bool_]:
        radius = self.clearance[:, None]
        inside = np.all((xy - radius >= self.low) & (xy + radius <= self.high), axis=-1)
        return inside & self.walls.clear_of(xy, self.clearance)

    def step(self, state: EpisodeState, agent_xy: FloatArray, turns: FloatArray) -> None:
        """Move every visible mover of every unfinished copy by one decision; ``turns``
        (N, M) are standard normal draws, each copy's from its episode's stream."""
        if not self.any:
            return
        xy = state.object_xy[:, self.index]
        away = xy - agent_xy[:, None, :]
        fleeing = np.hypot(away[..., 0], away[..., 1]) < self.flee_distance
        turn = turns * self.turn_std
        self.heading = np.where(
            fleeing, np.arctan2(away[..., 1], away[..., 0]), self.heading + turn
        )
        length = np.where(fleeing, self.flee_step, self.wander_step)
        delta = np.stack([np.cos(self.heading), np.sin(self.heading)], axis=-1) * length[..., None]
        movable = (state.visible[:, self.index] & ~state.finished[:, None])[..., None]
        full, along_x, along_y = xy + delta, xy.copy(), xy.copy()
        along_x[..., 0] += delta[..., 0]
        along_y[..., 1] += delta[..., 1]
        moved = xy
        blocked = np.ones(xy.shape[:-1], dtype=bool)
        for candidate in (full, along_x, along_y):
            take = blocked & self._free(candidate)
            moved = np.where(take[..., None], candidate, moved)
            blocked &= ~take
        self.heading = np.where(blocked, self.heading + np.pi, self.heading)
        state.object_xy[:, self.index] = np.where(movable, moved, xy)
