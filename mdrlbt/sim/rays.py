"""The agent's ray fan, cast for all copies in one ``Batch.ray`` call, in ML-Agents' encoding.

ML-Agents' ``RayPerceptionOutput.ToFloatArray`` writes, per ray, ``numDetectableTags + 2``
floats: a one-hot of the detectable tag hit (all zero for a miss or an untagged hit), then
1 if the ray hit nothing (0 if it hit anything, tagged or not), then the hit fraction
(distance / ray length, 1.0 for a miss). ``RayPerceptionSensorComponentBase.GetRayAngles``
puts ray ``i`` at ``90 + (i - raysPerDirection) * delta`` degrees in Unity, 90 being forward,
so ray 0 is the one furthest to the right; here ray ``i`` is at
``heading + (i - rays_per_direction) * delta`` counterclockwise (MuJoCo's z is up), which
again puts ray 0 on the right.
"""

from __future__ import annotations

import mujoco.batch
import numpy as np
import numpy.typing as npt

from mdrlbt.sim.scene import RAY_GROUPS, Scene
from mdrlbt.sim.task_config import RaySpec


def ray_offsets(spec: RaySpec) -> npt.NDArray[np.float64]:
    """Angle of each ray from the heading, radians, counterclockwise, right-most first."""
    per_side = spec.rays_per_direction
    delta = np.deg2rad(spec.max_ray_degrees) / per_side if per_side else 0.0
    return (np.arange(2 * per_side + 1) - per_side) * delta


def encode_hits(
    dist: npt.NDArray[np.float64],
    geom: npt.NDArray[np.intp],
    geom_tag: npt.NDArray[np.intp],
    length: float,
    tag_count: int,
    out: npt.NDArray[np.float32],
) -> npt.NDArray[np.float32]:
    """Write the ML-Agents encoding of hits (n, R) into ``out`` (n, R * (tag_count + 2))."""
    hit = (dist >= 0.0) & (dist <= length)
    tag = np.where(hit, geom_tag[geom], -1)
    per_ray = out.reshape(dist.shape[0], dist.shape[1], tag_count + 2)
    per_ray.fill(0.0)
    rows, rays = np.nonzero(tag >= 0)
    per_ray[rows, rays, tag[rows, rays]] = 1.0
    per_ray[..., tag_count] = ~hit
    per_ray[..., tag_count + 1] = np.where(hit, dist / length, 1.0)
    return out


class RayFan:
    """Casts the fans of every copy, or of some, in one call; buffers are allocated once.

    ``dist``, ``geom`` and ``encoded`` hold each copy's last cast. ``always`` are copies
    cast whenever any are (a recorder's): their rows then show the latest pose, as when
    every copy is cast."""

    def __init__(self, scene: Scene, spec: RaySpec, n_envs: int) -> None:
        self.scene = scene
        self.spec = spec
        self.offsets = ray_offsets(spec)
        self.count = len(self.offsets)
        self.tag_count = len(spec.detectable_tags)
        self.width = self.count * (self.tag_count + 2)
        self._origins = np.zeros((n_envs, self.count, 3))
        self._origins[..., 2] = spec.height
        self._directions = np.zeros((n_envs, self.count, 3))
        self._angles = np.zeros((n_envs, self.count))
        self.encoded = np.zeros((n_envs, self.width), dtype=np.float32)
        self.dist = np.zeros((n_envs, self.count))
        self.geom = np.full((n_envs, self.count), -1, dtype=np.intp)
        self.always = np.zeros(0, dtype=np.intp)
        self._encoding = np.zeros_like(self.encoded)
        """Scratch rows for the encoding of some copies' fans."""

    def cast(
        self,
        batch: mujoco.batch.Batch,
        xy: npt.NDArray[np.float64],
        yaw: npt.NDArray[np.float64],
        rows: npt.NDArray[np.intp] | None = None,
    ) -> npt.NDArray[np.float32]:
        """Cast from each copy's agent at ``xy`` (n, 2) facing ``yaw`` (n,), or only from
        those of ``rows`` (and ``always``); every copy's encoding (n, W), the rows not cast
        as they were last cast."""
        if rows is not None:
            rows = np.union1d(rows, self.always)  # sorted and unique, as Batch.ray wants
            if len(rows) == len(self.dist):
                rows = None
        tags, length = self.scene.geom_ray_tag, self.spec.length
        if rows is None:
            self._cast(batch, xy, yaw, None)
            return encode_hits(self.dist, self.geom, tags, length, self.tag_count, self.encoded)
        self._cast(batch, xy[rows], yaw[rows], rows)
        scratch = self._encoding[: len(rows)]
        self.encoded[rows] = encode_hits(
            self.dist[rows], self.geom[rows], tags, length, self.tag_count, scratch
        )
        return self.encoded

    def _cast(
        self,
        batch: mujoco.batch.Batch,
        xy: npt.NDArray[np.float64],
        yaw: npt.NDArray[np.float64],
        rows: npt.NDArray[np.intp] | None,
    ) -> None:
        """Cast the fans of the agents at ``xy``, ``yaw``: those of ``rows``, or of every copy.
        The first ``len(xy)`` rows of the buffers hold them: the same element-wise passes
        on contiguous arrays either way, so a copy's rays come out the same."""
        count = len(xy)
        origins, directions, angles = (
            self._origins[:count], self._directions[:count], self._angles[:count],
        )  # fmt: skip
        origins[..., :2] = xy[:, None, :]
        np.add(yaw[:, None], self.offsets, out=angles)
        np.cos(angles, out=directions[..., 0])
        np.sin(angles, out=directions[..., 1])
        dist, geom = batch.ray(
            origins,
            directions,
            geomgroup=RAY_GROUPS,
            bodyexclude=self.scene.agent_body,
            ids=rows,
        )
        if rows is None:
            self.dist[:] = dist
            self.geom[:] = geom
        else:
            self.dist[rows] = dist
            self.geom[rows] = geom
