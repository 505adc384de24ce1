"""Planar geometry over all copies at once: circles against the walls' oriented boxes.

Walls are static boxes seen from above: centre, half sizes and yaw. Contact is not bindable
in ``mujoco.batch`` (NOTES), so wall contact is decided here, by the distance from the
agent's centre to each wall rectangle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
_CORNER_SIGNS = np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]], dtype=np.float64)


@dataclass(frozen=True)
class Walls:
    """``W`` wall rectangles: centres (W, 2), half sizes (W, 2), yaw cos/sin (W,)."""

    centre: FloatArray
    half: FloatArray
    cos: FloatArray
    sin: FloatArray

    @property
    def count(self) -> int:
        return int(self.centre.shape[0])

    def distance(self, points: FloatArray) -> FloatArray:
        """Distance from each point (..., 2) to each wall rectangle: (..., W); 0 inside."""
        offset = points[..., None, :] - self.centre
        local_x = np.abs(offset[..., 0] * self.cos + offset[..., 1] * self.sin) - self.half[:, 0]
        local_y = np.abs(-offset[..., 0] * self.sin + offset[..., 1] * self.cos) - self.half[:, 1]
        np.maximum(local_x, 0.0, out=local_x)
        np.maximum(local_y, 0.0, out=local_y)
        return np.hypot(local_x, local_y)

    def bounds(self) -> tuple[FloatArray, FloatArray]:
        """The lower-left and upper-right corners (2,) of the box holding every wall."""
        corners = self.half[:, None, :] * _CORNER_SIGNS
        x = self.centre[:, None, 0] + corners[..., 0] * self.cos[:, None]
        x -= corners[..., 1] * self.sin[:, None]
        y = self.centre[:, None, 1] + corners[..., 0] * self.sin[:, None]
        y += corners[..., 1] * self.cos[:, None]
        return np.array([x.min(), y.min()]), np.array([x.max(), y.max()])

    def clear_of(self, points: FloatArray, radius: FloatArray | float) -> npt.NDArray[np.bool_]:
        """Whether a circle of ``radius`` at each point (..., 2) overlaps no wall: (...)."""
        if self.count == 0:
            return np.ones(points.shape[:-1], dtype=bool)
        return self.distance(points).min(axis=-1) > radius


def yaw_of_quaternion(quat: FloatArray) -> FloatArray:
    """Yaw (rotation about z) of unit quaternions (..., 4) given as w, x, y, z."""
    w, x, y, z = quat[..., 0], quat[..., 1], quat[..., 2], quat[..., 3]
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
