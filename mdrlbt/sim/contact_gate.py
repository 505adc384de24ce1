"""Skip the constraint pipeline for copies whose agent cannot touch a wall this decision.

In these scenes the only collidable pair is the agent against the static walls (objects
are contype 0 mocap bodies, the floor does not collide). Collision detection and the
constraint solver are a third of a physics step, yet almost every copy is far from every
wall almost all the time. Before each decision the gate sets, per simulation
(``Batch.expand("opt.disableflags")``), ``mjDSBL_CONTACT`` (and ``mjDSBL_CONSTRAINT`` when
contacts are the only constraints the model can have) for the copies whose agent cannot
reach a wall within the decision. With no contact there is no constraint, and MuJoCo then
takes ``qacc = qacc_smooth`` either way, so the trajectories are bit-identical to stepping
with contacts on (tests/sim/test_contact_gate.py checks this against walls).

Reach in one decision of ``T`` seconds: the agent's centre moves at most
``|v| T + a T^2 / 2``; ``ACCELERATION_MARGIN`` covers ``a`` up to 50 m/s^2 over a 0.1 s
decision (the scenes' thrust gives about 3 m/s^2). The agent's collision reach is the
largest bounding radius of its collidable geoms about the body's origin.
"""

from __future__ import annotations

import mujoco
import mujoco.batch
import numpy as np
import numpy.typing as npt

from mdrlbt.sim.geometry import Walls

ACCELERATION_MARGIN = 0.25
"""Metres added to the distance the agent can travel in one decision at its current speed."""


def _collidable(model: mujoco.MjModel) -> npt.NDArray[np.bool_]:
    return (model.geom_contype != 0) | (model.geom_conaffinity != 0)


def contacts_are_only_constraints(model: mujoco.MjModel) -> bool:
    """Whether contacts are the model's only source of constraints (no equalities, joint
    or tendon limits, friction loss)."""
    return (
        model.neq == 0
        and model.ntendon == 0
        and not model.jnt_limited.any()
        and not (model.dof_frictionloss > 0).any()
    )


def agent_reach(model: mujoco.MjModel, agent_body: int) -> float:
    """Largest distance from the agent body's origin to a point of its collidable geoms."""
    mine = (model.geom_bodyid == agent_body) & _collidable(model)
    if not mine.any():
        return 0.0
    offsets = np.linalg.norm(model.geom_pos[mine], axis=1)
    return float((offsets + model.geom_rbound[mine]).max())


class ContactGate:
    """Writes the per-simulation disable flags of ``batch`` before each decision."""

    def __init__(
        self,
        model: mujoco.MjModel,
        batch: mujoco.batch.Batch,
        agent_body: int,
        wall_geoms: npt.NDArray[np.intp],
        walls: Walls,
        decision_seconds: float,
    ) -> None:
        collidable = _collidable(model)
        collidable[model.geom_bodyid == agent_body] = False
        collidable[wall_geoms] = False
        self.enabled = not collidable.any() and walls.count > 0
        """False when something besides the walls can collide: then contacts stay on."""
        self.walls = walls
        self.decision_seconds = decision_seconds
        self.reach = agent_reach(model, agent_body) + ACCELERATION_MARGIN
        self._flags: npt.NDArray[np.int32] | None = None
        self._all_on = np.ones(batch.nsim, dtype=bool)
        self._gap: npt.NDArray[np.float64] | None = None
        """Each agent's distance to the nearest wall when the decision began (None: unknown,
        the gate is off)."""
        self._travel = np.zeros(batch.nsim)
        if self.enabled:
            base = int(model.opt.disableflags)
            skip = int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
            if contacts_are_only_constraints(model):
                skip |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
            self._on = np.int32(base)
            self._off = np.int32(base | skip)
            self._flags = batch.expand("opt.disableflags")

    def update(self, agent_xy: npt.NDArray[np.float64], velocity: npt.NDArray[np.float64]) -> None:
        """Contacts on exactly for the copies whose agent may touch a wall this decision."""
        flags = self._flags
        if flags is None:
            return
        self._gap = gap = self.walls.distance(agent_xy).min(axis=1)
        travel = self._travel
        np.hypot(velocity[:, 0], velocity[:, 1], out=travel)
        travel *= self.decision_seconds
        np.copyto(flags, np.where(gap <= travel + self.reach, self._on, self._off))

    def may_come_within(self, distance: float) -> npt.NDArray[np.bool_] | None:
        """Which copies' agents may be within ``distance`` of a wall when this decision ends
        (a superset, by the same bound on travel as the flags); None when unknown (the gate
        is off: every copy may)."""
        if self._gap is None:
            return None
        return self._gap <= self._travel + (distance + ACCELERATION_MARGIN)

    def keep_on(self) -> None:
        """Step every copy with contacts from now on (as without the gate)."""
        if self._flags is not None:
            self._flags[:] = self._on
            self._flags = None
            self._gap = None

    def contacts_on(self) -> npt.NDArray[np.bool_]:
        """Which copies step with contacts in the coming decision (all when disabled)."""
        if self._flags is None:
            return self._all_on
        return self._flags == self._on
