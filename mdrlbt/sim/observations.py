"""Named observation groups of fixed sizes, computed for all copies at once.

Brains list groups in their ``observations:``; a flat agent concatenates them. Positions
are in the agent's body frame (x forward, y left) and divided by the placement region's
largest half extent, so the arena spans about [-1, 1]; distances by twice that.

=========  =====================================================================  ==========
group      contents, per copy                                                     size
=========  =====================================================================  ==========
rays       ML-Agents ray encoding (see ``rays``)                                  R (tags+2)
self       body-frame velocity x, y (m/s), yaw rate (rad/s), heading sin, cos,    7 + I
           position x, y (scaled), then 1 per item held
target     the copy's current target object (set by the tree, ``set_target``):    4
           body-frame offset x, y, distance, 1 if a target is set and visible
tasks      1 per task done, then 1 per task required in this episode              2 T
targets    every object, as ``target``: offset x, y, distance, visible            4 O
waypoint   the path planner's aim toward the copy's target (``waypoints``):       5
           body-frame offset x, y, distance, path length left, 1 if shown
waypoints  every object, as ``waypoint``                                          5 O
=========  =====================================================================  ==========

Where ``target`` is all zeros (no target set, or hidden), so is ``waypoint``; an object the
path grid cannot reach gets the straight-line values. The waypoint groups are computed on the
scene's path grid, built by the first observation of one of them (seconds in fire_rescue_3).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from mdrlbt.sim.scenario_catalog import group_sizes as group_sizes
from mdrlbt.sim.task_loader import OBSERVATION_GROUPS

FloatArray = npt.NDArray[np.float64]
NO_TARGET = -1


def unknown_groups(groups: Sequence[str]) -> list[str]:
    return [g for g in groups if g not in OBSERVATION_GROUPS]


def body_frame(
    offset: FloatArray, cos_yaw: FloatArray, sin_yaw: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """World offsets (N, ..., 2) seen from agents heading ``yaw`` (N,): forward, left."""
    shape = (-1,) + (1,) * (offset.ndim - 2)
    c, s = cos_yaw.reshape(shape), sin_yaw.reshape(shape)
    return c * offset[..., 0] + s * offset[..., 1], -s * offset[..., 0] + c * offset[..., 1]


def relative_objects(
    object_xy: FloatArray,
    visible: npt.NDArray[np.bool_],
    agent_xy: FloatArray,
    cos_yaw: FloatArray,
    sin_yaw: FloatArray,
    scale: float,
    out: npt.NDArray[np.float32],
) -> npt.NDArray[np.float32]:
    """(N, K, 4): forward, left, distance (scaled), visible; zero for hidden objects."""
    offset = object_xy - agent_xy[:, None, :]
    forward, left = body_frame(offset, cos_yaw, sin_yaw)
    shown = visible.astype(np.float32)
    out[..., 0] = forward / scale * shown
    out[..., 1] = left / scale * shown
    out[..., 2] = np.hypot(offset[..., 0], offset[..., 1]) / (2.0 * scale) * shown
    out[..., 3] = shown
    return out


def self_observation(
    agent_velocity: FloatArray,
    agent_xy: FloatArray,
    cos_yaw: FloatArray,
    sin_yaw: FloatArray,
    holding: npt.NDArray[np.bool_],
    scale: float,
    out: npt.NDArray[np.float32],
) -> npt.NDArray[np.float32]:
    forward, left = body_frame(agent_velocity[:, None, :2], cos_yaw, sin_yaw)
    out[:, 0] = forward[:, 0]
    out[:, 1] = left[:, 0]
    out[:, 2] = agent_velocity[:, 2]
    out[:, 3] = sin_yaw
    out[:, 4] = cos_yaw
    out[:, 5:7] = agent_xy / scale
    out[:, 7:] = holding
    return out
