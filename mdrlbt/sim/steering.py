"""Following an aim point with the four discrete actions, for many copies at once.

The agent slides on a frictionless floor: thrust acts along its heading and only the joint
damping slows it, so steering by heading alone drifts wide of every turn. The controller
steers the *velocity* instead: it wants ``v_d`` (top speed toward the aim point) and the
force that gets there, ``f = v_d + gain (v_d - v)``, and then

- moves forward when the heading (extrapolated by the current yaw rate over the turning
  lag) is within ``align`` of ``f``,
- moves backward when ``f`` points behind it within ``align`` (this is the brake),
- otherwise turns toward ``f``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mdrlbt.sim.geometry import FloatArray

FORWARD, BACKWARD, TURN_LEFT, TURN_RIGHT = range(4)
"""Indices of ``mdrlbt.sim.world.MOVE4``."""


@dataclass(frozen=True)
class SteeringGains:
    top_speed: float = 2.6
    """m/s wanted toward the aim (the agent's terminal speed is about 3 m/s)."""
    velocity_gain: float = 3.0
    approach_gain: float = 2.5
    """1/s: within ``top_speed / approach_gain`` metres the wanted speed falls with the
    distance (0: always top speed), so that a close goal is not orbited."""
    align: float = 0.3
    """Radians within which the agent thrusts rather than turns."""
    yaw_lag: float = 0.35
    """Seconds of yaw rate the heading is extrapolated by before comparing (turn damping)."""


def _wrap(angle: FloatArray) -> FloatArray:
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


def steer(
    xy: FloatArray,
    yaw: FloatArray,
    velocity: FloatArray,
    aim: FloatArray,
    gains: SteeringGains,
) -> np.ndarray:
    """The move4 action (R,) of each agent: positions (R, 2), yaws (R,), world-frame
    velocities (R, 3: vx, vy, yaw rate), aim points (R, 2)."""
    to_aim = aim - xy
    distance = np.maximum(np.hypot(to_aim[:, 0], to_aim[:, 1]), 1e-9)
    speed = gains.top_speed
    if gains.approach_gain > 0.0:
        speed = np.minimum(speed, gains.approach_gain * distance)
    wanted = to_aim * (speed / distance)[:, None]
    force = wanted + gains.velocity_gain * (wanted - velocity[:, :2])
    force_heading = np.arctan2(force[:, 1], force[:, 0])
    error = _wrap(force_heading - yaw - velocity[:, 2] * gains.yaw_lag)
    actions = np.where(error > 0.0, TURN_LEFT, TURN_RIGHT)
    actions[np.abs(error) <= gains.align] = FORWARD
    actions[np.abs(_wrap(error + np.pi)) <= gains.align] = BACKWARD
    return actions
