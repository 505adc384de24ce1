"""``World``: every copy of a scenario on one ``mujoco.batch.Batch``, stepped as arrays.

One decision (``step``) is: the controls set by ``set_actions`` act for ``substeps`` physics
steps, then moving objects move, then the rules (task_rules) update every copy's episode
state, then mocap bodies follow the task state (used objects are hidden below the floor, so
horizontal rays never see them). Nothing here loops over copies in Python.

Finished copies (all required tasks done, time limit, or ``mark_finished`` by a tree) keep
their state and clock until ``reset`` re-randomizes them; the physics of every row steps
anyway (the batch steps all rows at once).

Determinism: the world numbers the episodes it starts (``next_episode``; copies reset
together take the next numbers in copy order) and draws everything random in an episode from
generators of (seed, episode index) (``episode_seeds``): the same episode is the same
whichever copy plays it and however many copies there are; ``mujoco.batch`` is bit-identical
at any thread count. The episode count is the only random state (``random_state``).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import mujoco
import mujoco.batch
import numpy as np
import numpy.typing as npt

from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError
from mdrlbt.sim.contact_gate import ContactGate
from mdrlbt.sim.copy_view import CopyView
from mdrlbt.sim.episode_seeds import MOTION, CopyStreams, episode_rng
from mdrlbt.sim.episode_starts import EpisodeStarts
from mdrlbt.sim.motion import Movers
from mdrlbt.sim.observations import (
    NO_TARGET,
    group_sizes,
    relative_objects,
    self_observation,
    unknown_groups,
)
from mdrlbt.sim.placement import Footprints, PlacementError, Region
from mdrlbt.sim.rays import RayFan
from mdrlbt.sim.scenario_catalog import SCENARIOS_DIR as SCENARIOS_DIR
from mdrlbt.sim.scenario_catalog import WAYPOINT_SIZE, task_path
from mdrlbt.sim.scenario_catalog import scenario_names as scenario_names
from mdrlbt.sim.scene import build_scene
from mdrlbt.sim.task_loader import load_task
from mdrlbt.sim.task_rules import (
    EpisodeState,
    RuleContext,
    TaskRules,
    apply_rules,
    required_tasks,
    score,
)
from mdrlbt.sim.waypoints import Waypoints

HIDDEN_Z = -50.0
"""Height of hidden objects: far below the floor, out of every ray's plane."""
MOVE4 = ("forward", "backward", "turn_left", "turn_right")
SIM_THREADS_VARIABLE = "MDRLBT_SIM_THREADS"
"""Threads of every world's ``mujoco.batch.Batch`` when set (a cluster task runs one per CPU
it was given); else ``DEFAULT_SIM_THREADS``. Copies are independent, so results are the same
at any thread count."""
DEFAULT_SIM_THREADS = 2


def reset_state(model: mujoco.MjModel) -> npt.NDArray[np.float64] | None:
    """A simulation's integration state (``mjSTATE_INTEGRATION``: all a step reads, one row
    of ``Batch.state``) just after ``mj_resetData``; None for a model with plugins, whose
    reset only MuJoCo can do."""
    if model.nplugin:
        return None
    integration = mujoco.mjtState.mjSTATE_INTEGRATION
    state = np.empty(mujoco.mj_stateSize(model, integration))
    mujoco.mj_getState(model, mujoco.MjData(model), state, integration)
    return state


def sim_threads() -> int:
    value = os.environ.get(SIM_THREADS_VARIABLE, "")
    return int(value) if value.isdigit() and int(value) > 0 else DEFAULT_SIM_THREADS


class World:
    """``n_envs`` copies of a scenario; per-copy state lives in ``self.state`` (one row each)."""

    def __init__(
        self, scenario: str | Path, n_envs: int, seed: int = 0, nthread: int | None = None
    ):
        if n_envs < 1:
            raise ValueError(f"n_envs must be at least 1, got {n_envs}")
        self.task = load_task(task_path(scenario))
        self.config = config = self.task.config
        self.scene = scene = build_scene(self.task)
        self.rules = rules = TaskRules.from_config(config)
        self.n_envs = n_envs
        threads = sim_threads() if nthread is None else nthread
        self.batch = mujoco.batch.Batch(scene.model, n_envs, threads)
        self.initial_state = reset_state(scene.model)
        """A copy's integration state after a reset, written by ``reset``; None: ``Batch.reset``
        resets."""
        self._qpos = self.batch.bind("qpos")
        self._qvel = self.batch.bind("qvel")
        self._ctrl = self.batch.bind("ctrl")
        self._mocap = self.batch.bind("mocap_pos")
        adr = scene.agent_qpos
        self.agent_xy = self._qpos[:, adr : adr + 2]
        self.agent_yaw = self._qpos[:, adr + 2]
        self.agent_velocity = self._qvel[:, scene.agent_dof : scene.agent_dof + 3]
        self.state = EpisodeState(
            n_envs, len(rules.object_names), len(rules.task_names), len(rules.item_names)
        )
        self.rays = RayFan(scene, config.rays, n_envs)
        self.contact_gate = ContactGate(
            scene.model, self.batch, scene.agent_body, scene.wall_geoms, scene.walls,
            scene.decision_seconds,
        )  # fmt: skip
        self.movers = Movers(config, scene.walls, n_envs, scene.decision_seconds)
        self.context = RuleContext(config, rules, scene.walls, scene.decision_seconds)
        self.target = np.full(n_envs, NO_TARGET, dtype=np.intp)
        """Each copy's target object (``NO_TARGET``: none); write it with ``set_target``."""
        self.version = 0
        """Counts the changes of what an observation reads (steps, resets, targets, scripted
        poses), so that an observer computed at one version is valid until the next."""
        self._copies = np.arange(n_envs)
        self.seed = seed
        self.next_episode = 0
        """The index the next episode started gets."""
        self.episode = np.full(n_envs, -1, dtype=np.int64)
        """The index of every copy's current episode."""
        self._motion_noise = CopyStreams(n_envs)
        self._footprints = self._make_footprints()
        placement = config.placement
        self._region = Region(
            low=np.array([placement.x[0], placement.y[0]]),
            high=np.array([placement.x[1], placement.y[1]]),
            wall_clearance=placement.wall_clearance,
            min_agent_distance=placement.min_agent_distance,
            max_tries=placement.max_tries,
        )
        self._starts = EpisodeStarts(
            self._footprints, scene.walls, self._region, rules.presence, block=n_envs
        )
        self.scale = float(np.max(np.abs([*placement.x, *placement.y])))
        self._object_z = scene.object_home[:, 2]
        agent = config.agent
        self._move4 = np.zeros((len(MOVE4), scene.model.nu))
        self._move4[:, scene.thrust_actuator] = [agent.thrust, -agent.thrust, 0.0, 0.0]
        self._move4[:, scene.turn_actuator] = [0.0, 0.0, agent.turn, -agent.turn]
        self._continuous_gain = np.array([agent.thrust, agent.turn])
        self.sizes = group_sizes(
            self.rays.width, len(rules.item_names), len(rules.task_names), len(rules.object_names)
        )
        self._cos = np.zeros(n_envs)
        self._sin = np.zeros(n_envs)
        self._groups: dict[str, npt.NDArray[np.float32]] = {
            name: np.zeros((n_envs, size), dtype=np.float32) for name, size in self.sizes.items()
        }
        self._flat: dict[tuple[str, ...], npt.NDArray[np.float32]] = {}
        self._waypoints: Waypoints | None = None
        """Built by the first observation of a waypoint group: the grid takes seconds."""
        try:
            self.reset()
        except PlacementError as error:  # the region cannot hold the footprints it must
            pos = self.task.pos(("placement",), key=True)
            raise DiagnosticError([Diagnostic(pos, str(error), code="placement")]) from None

    # ---- names to indices (resolve once, then index: hot loops never look names up)
    def object_index(self, name: str) -> int:
        return self.rules.object_names.index(name)

    def task_index(self, name: str) -> int:
        return self.rules.task_names.index(name)

    def item_index(self, name: str) -> int:
        return self.rules.item_names.index(name)

    def view(self, index: int) -> CopyView:
        """The per-copy context a tree instance of copy ``index`` reads and acts through."""
        if not 0 <= index < self.n_envs:
            raise IndexError(f"copy {index} out of range: the world has {self.n_envs} copies")
        return CopyView(self, index)

    def _make_footprints(self) -> Footprints:
        objects = self.config.objects.values()
        return Footprints(
            names=("agent", *self.rules.object_names),
            radius=np.array([self.config.agent.radius, *(o.radius for o in objects)]),
            fixed=np.array([False, *(o.placement == "fixed" for o in objects)]),
            home=np.vstack([np.zeros((1, 2)), self.scene.object_home[:, :2]]),
        )

    # ---- episode control
    def reseed(self, seed: int) -> None:
        """Number episodes from 0 again, drawn from ``seed`` (takes effect at the next reset)."""
        self.seed = seed
        self.next_episode = 0

    def random_state(self) -> dict[str, int]:
        """What a checkpoint must keep to go on exactly (see ``set_random_state``)."""
        return {"seed": self.seed, "next_episode": self.next_episode}

    def set_random_state(self, state: dict[str, int]) -> None:
        self.seed = int(state["seed"])
        self.next_episode = int(state["next_episode"])

    def reset(self, mask: npt.ArrayLike | None = None, first_episode: int | None = None) -> None:
        """Start the next episodes in the copies of ``mask`` (bool (N,) or indices; all when
        None), in copy order; from episode ``first_episode`` on when it is given."""
        if mask is None:
            rows = np.arange(self.n_envs)
        else:
            given = np.asarray(mask)
            rows = np.flatnonzero(given) if given.dtype == bool else given.astype(np.intp)
        if len(rows) == 0:
            return
        if self.initial_state is None:
            self.batch.reset(rows, stage=mujoco.mjtStage.mjSTAGE_NONE)
        else:
            # Batch.reset hands even one copy to the batch's threads (about 0.1 ms quiet, up
            # to a scheduler quantum on a busy machine); a batch that is not persistent keeps
            # each copy's whole integration state in its state rows, so writing mj_resetData's
            # values there is the same reset (tests/sim/test_world_reset.py)
            self.batch.state[rows] = self.initial_state
        state, rules = self.state, self.rules
        state.clear(rows)
        if first_episode is not None:
            self.next_episode = first_episode
        episodes = self.next_episode + np.arange(len(rows))
        self.next_episode += len(rows)
        self.episode[rows] = episodes
        starts = self._starts.take(self.seed, episodes.tolist())
        positions = np.stack([start.positions for start in starts])
        present = np.stack([start.present for start in starts])
        state.present[rows] = present
        state.visible[rows] = present
        state.object_xy[rows] = positions[:, 1:]
        state.required[rows] = required_tasks(rules, present)
        self.agent_xy[rows] = positions[:, 0]
        self.agent_yaw[rows] = [start.yaw for start in starts]
        self.movers.reset(rows, [start.draws for start in starts])
        if self.movers.any:
            motion = [episode_rng(self.seed, int(e), MOTION) for e in episodes]
            self._motion_noise.restart(rows.tolist(), motion)
        self.target[rows] = NO_TARGET
        self._sync_mocap(rows)
        self.version += 1

    def mark_finished(self, mask: npt.ArrayLike) -> None:
        """Stop the clock of copies whose tree has finished (Success or Failure)."""
        self.state.finished |= np.asarray(mask, dtype=bool)

    def pose_agent(self, index: int, xy: tuple[float, float], yaw: float = 0.0) -> None:
        """Put copy ``index``'s agent at rest at ``xy`` facing ``yaw`` (scripted set-ups)."""
        self.agent_xy[index] = xy
        self.agent_yaw[index] = yaw
        self.agent_velocity[index] = 0.0
        self.version += 1

    def move_object(self, index: int, object_index: int, xy: tuple[float, float]) -> None:
        """Put an object of copy ``index`` at ``xy`` (scripted set-ups)."""
        self.state.object_xy[index, object_index] = xy
        self._sync_mocap()
        self.version += 1

    def set_target(self, index: int, object_index: int) -> None:
        if self.target[index] != object_index:
            self.target[index] = object_index
            self.version += 1

    def set_actions(self, actions: npt.ArrayLike) -> None:
        """Discrete move4 actions (N,) ints, or continuous [thrust, turn] (N, 2) in [-1, 1]."""
        given = np.asarray(actions)
        if given.shape == (self.n_envs,) and np.issubdtype(given.dtype, np.integer):
            if given.min(initial=0) < 0 or given.max(initial=0) >= len(MOVE4):
                raise ValueError(f"move4 actions must be in 0..{len(MOVE4) - 1}: {MOVE4}")
            self._ctrl[:] = self._move4[given]
        elif given.shape == (self.n_envs, 2):
            controls = np.clip(given, -1.0, 1.0) * self._continuous_gain
            self._ctrl[:, self.scene.thrust_actuator] = controls[:, 0]
            self._ctrl[:, self.scene.turn_actuator] = controls[:, 1]
        else:
            raise ValueError(
                f"actions must be ints of shape ({self.n_envs},) or floats of shape "
                f"({self.n_envs}, 2), got {given.dtype} {given.shape}"
            )

    def step(self) -> None:
        """Advance every copy by one decision (physics substeps, movers, rules, mocap)."""
        self.contact_gate.update(self.agent_xy, self.agent_velocity)
        self.batch.step(nstep=self.config.substeps)
        if self.movers.any:
            turns = self._motion_noise.normal(self._copies, len(self.movers.index))
            self.movers.step(self.state, self.agent_xy, turns)
        near_walls = self.contact_gate.may_come_within(self.context.touch_distance)
        apply_rules(self.context, self.state, self.agent_xy, near_walls)
        self._sync_mocap()
        self.version += 1

    def _sync_mocap(self, rows: npt.NDArray[np.intp] | None = None) -> None:
        """The objects' mocap bodies where the state puts them, in every copy or in ``rows``
        (the others already are)."""
        mocap = self.scene.object_mocap
        state = self.state
        if rows is None:
            self._mocap[:, mocap, :2] = state.object_xy
            self._mocap[:, mocap, 2] = np.where(state.visible, self._object_z, HIDDEN_Z)
            return
        grid = np.ix_(rows, mocap)
        self._mocap[grid + (slice(0, 2),)] = state.object_xy[rows]
        self._mocap[grid + (2,)] = np.where(state.visible[rows], self._object_z, HIDDEN_Z)

    def object_colours(self) -> list[tuple[float, float, float]]:
        """Every object's RGB (0-1) as its scene paints it, in ``rules.object_names`` order."""
        model = self.scene.model
        colours = []
        for mocap in self.scene.object_mocap:
            body = int(np.flatnonzero(model.body_mocapid == mocap)[0])
            rgb = model.geom_rgba[model.body_geomadr[body], :3]
            colours.append((float(rgb[0]), float(rgb[1]), float(rgb[2])))
        return colours

    # ---- results
    def scores(self) -> npt.NDArray[np.float64]:
        return score(self.config, self.rules, self.state)

    # ---- observations
    def observe_rays(self, rows: npt.NDArray[np.intp] | None = None) -> npt.NDArray[np.float32]:
        """The ray encoding of every copy, (N, R * (tags + 2)), from one ``Batch.ray`` call;
        with ``rows`` only those copies' fans are cast now (``RayFan.cast``)."""
        return self.rays.cast(self.batch, self.agent_xy, self.agent_yaw, rows)

    def observe_group(
        self, name: str, rows: npt.NDArray[np.intp] | None = None
    ) -> npt.NDArray[np.float32]:
        """One observation group for every copy, (N, size); see ``observations``. With
        ``rows``, only those rows are sure to be current (rays are cast for them alone)."""
        if name == "rays":
            return self.observe_rays(rows)
        np.cos(self.agent_yaw, out=self._cos)
        np.sin(self.agent_yaw, out=self._sin)
        out = self._groups[name]
        state = self.state
        if name == "self":
            args = (self.agent_velocity, self.agent_xy, self._cos, self._sin, state.holding)
            return self_observation(*args, self.scale, out)
        if name == "tasks":
            tasks = len(self.rules.task_names)
            out[:, :tasks] = state.done
            out[:, tasks:] = state.required
            return out
        if name in ("target", "waypoint"):  # the object the tree set as the copy's target
            rows = np.arange(self.n_envs)
            chosen = np.maximum(self.target, 0)
            goal_xy = state.object_xy[rows, chosen][:, None, :]
            shown = (state.visible[rows, chosen] & (self.target != NO_TARGET))[:, None]
        else:  # every object
            goal_xy, shown = state.object_xy, state.visible
        if name in ("target", "targets"):
            per_object = out.reshape(self.n_envs, -1, 4)
            args = (goal_xy, shown, self.agent_xy, self._cos, self._sin, self.scale, per_object)
            relative_objects(*args)
            return out
        if name in ("waypoint", "waypoints"):
            if self._waypoints is None:
                self._waypoints = Waypoints(self)
            per_object = out.reshape(self.n_envs, -1, WAYPOINT_SIZE)
            args = (goal_xy, shown, self.agent_xy, self._cos, self._sin, self.scale, per_object)
            self._waypoints.observe(*args)
            return out
        raise KeyError(f"unknown observation group {name!r}; valid: {', '.join(self.sizes)}")

    def observe(
        self, groups: Sequence[str], rows: npt.NDArray[np.intp] | None = None
    ) -> npt.NDArray[np.float32]:
        """The named groups of every copy, concatenated in order, (N, sum of sizes); with
        ``rows``, only those rows are sure to be current."""
        key = tuple(groups)
        out = self._flat.get(key)
        if out is None:
            unknown = unknown_groups(key)
            if unknown:
                raise KeyError(f"unknown observation groups {unknown}; valid: {list(self.sizes)}")
            out = np.zeros((self.n_envs, sum(self.sizes[g] for g in key)), dtype=np.float32)
            self._flat[key] = out
        start = 0
        for name in key:
            size = self.sizes[name]
            out[:, start : start + size] = self.observe_group(name, rows)
            start += size
        return out
