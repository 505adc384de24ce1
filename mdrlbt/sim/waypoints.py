"""The ``waypoint`` and ``waypoints`` observation groups: where the path planner goes next.

``target`` and ``targets`` give the straight-line offset of objects; behind an interior wall
that offset points into the wall. These groups give instead the aim ``MoveTo`` steers to
(``navigator.path_aim``: the object itself when the straight way is clear, else a cell a few
hops along the shortest path around the walls), and the length of the way left.

Per object seen, 5 values: the aim's body-frame offset forward, left and its distance (scaled
as ``target``'s), the path length from the agent to the object (the straight distance when
the way is clear; scaled as a distance), and 1. An object not shown (``target``: none set, or
hidden; ``targets``: hidden) is all zeros, as in ``target``. An object the grid cannot reach
from the agent's cell gets the straight-line values, as ``target`` gives them.

The grid of the scene (``navigator.grid_for``, shared with ``MoveTo``) takes seconds to build
for fire_rescue_3: a world builds it the first time one of these groups is observed.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from mdrlbt.sim.navigator import PATH_MARGIN, grid_for, path_aim
from mdrlbt.sim.observations import FloatArray, body_frame

if TYPE_CHECKING:
    from mdrlbt.sim.world import World


class Waypoints:
    """The path planner's aims for every copy of one world."""

    def __init__(self, world: World) -> None:
        self.grid = grid_for(world)
        self.walls = world.scene.walls
        self.radius = world.config.agent.radius + PATH_MARGIN

    def observe(
        self,
        goal_xy: FloatArray,
        shown: npt.NDArray[np.bool_],
        agent_xy: FloatArray,
        cos_yaw: FloatArray,
        sin_yaw: FloatArray,
        scale: float,
        out: npt.NDArray[np.float32],
    ) -> npt.NDArray[np.float32]:
        """Fill ``out`` (N, K, ``WAYPOINT_SIZE``) for goals (N, K, 2) of agents (N, 2)."""
        n, k = goal_xy.shape[:2]
        start = np.repeat(agent_xy, k, axis=0)
        aim, rest, _ = path_aim(self.grid, self.walls, start, goal_xy.reshape(-1, 2), self.radius)
        offset = (aim - start).reshape(n, k, 2)
        leg = np.hypot(offset[..., 0], offset[..., 1])
        forward, left = body_frame(offset, cos_yaw, sin_yaw)
        seen = shown.astype(np.float32)
        out[..., 0] = forward / scale * seen
        out[..., 1] = left / scale * seen
        out[..., 2] = leg / (2.0 * scale) * seen
        out[..., 3] = (leg + rest.reshape(n, k)) / (2.0 * scale) * seen
        out[..., 4] = seen
        return out
