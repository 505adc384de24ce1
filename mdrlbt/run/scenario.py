"""The scenario as learning nodes see it: the world adapter, goals, observers, rewards.

- ``SimWorld`` adapts a ``World`` to the ``EpisodeLoop``'s ``ScenarioWorld`` (arrays over
  copies).
- A copy's tree gets the scenario's ``TreeContext`` (scenario nodes, ``MoveTo`` with its
  ``Navigator``) whose ``learning`` is the copy's link to the brains.
- Goals: ``reach`` an object (the task that reaches it), ``task`` by name, ``hold`` an item
  (pick it up), or ``complete`` (every required task of the episode: the flat baseline's
  goal). They read the world's episode state at their copy's row.
- Observers gather rows of ``World.observe(groups)``, computed once per world change
  (``World.version``), not once per request; the ray fan only of the copies that ask (one
  ``Batch.ray`` call).
- ``ScenarioRewards``: the task file's reward scale as defaults of ``Learn`` reward constants.
- ``action_space``: a brain's ``actions:`` as its learner's ``ActionSpace``
  (the table of spaces is ``sim.scenario_catalog.ACTION_SPACES``).
"""

from __future__ import annotations

import numpy as np

from mdrlbt.bt.node import TreeNode
from mdrlbt.learning.attachment import Goal
from mdrlbt.learning.brains import Brain
from mdrlbt.learning.defaults import PROGRESS_PER_HALF_EXTENT
from mdrlbt.learning.transitions import SIGNALS
from mdrlbt.rl.transitions import ActionSpace
from mdrlbt.sim.scenario_catalog import ACTION_SPACES, GOAL_PREDICATES
from mdrlbt.sim.task_rules import EpisodeState
from mdrlbt.sim.world import World


def action_space(name: str) -> ActionSpace | None:
    """The learners' ``ActionSpace`` of the action space ``name`` (None: no such space)."""
    shape = ACTION_SPACES.get(name)
    if shape is None:
        return None
    if shape.discrete:
        return ActionSpace(discrete=True, size=shape.size)
    low = np.full(shape.size, -shape.bound, dtype=np.float32)
    high = np.full(shape.size, shape.bound, dtype=np.float32)
    return ActionSpace(discrete=False, size=shape.size, low=low, high=high)


class SimWorld:
    """``ScenarioWorld`` over a ``World``. It measures each copy's progress toward its
    current target: the straight-line distance before a step minus the distance after it, to
    the target set when the step began."""

    def __init__(self, world: World) -> None:
        self.world = world
        self.measures_progress = True
        """Whether steps measure the progress of ``signal_totals`` (it stays 0 without):
        ``prepare`` turns it off unless a learning brain is rewarded for it, since nothing
        else reads it (evaluations and recordings count the events alone)."""
        self.n_envs = world.n_envs
        self.decision_seconds = float(world.scene.decision_seconds)
        self.time_limit = float(world.config.time_limit)
        self._totals = np.zeros((world.n_envs, len(SIGNALS)))
        self._progress = np.zeros(world.n_envs)
        """Metres each copy moved toward its targets in its episode so far."""
        self._copies = np.arange(world.n_envs)

    def _target_distance(self) -> np.ndarray:
        """Each copy's distance to its target (0 without one)."""
        world = self.world
        target = world.target
        aimed = target >= 0
        xy = world.state.object_xy[self._copies, np.where(aimed, target, 0)]
        return np.where(aimed, np.hypot(*(xy - world.agent_xy).T), 0.0)

    def set_actions(self, actions: np.ndarray) -> None:
        self.world.set_actions(actions)

    @property
    def state(self):  # noqa: ANN201 - the world's EpisodeState
        return self.world.state

    def step(self) -> None:
        if not self.measures_progress:
            self.world.step()
            return
        before = self._target_distance()
        self.world.step()
        self._progress += before - self._target_distance()

    def reset(self, copies: np.ndarray | None = None, first_episode: int | None = None) -> None:
        self.world.reset(copies, first_episode)
        self._progress[slice(None) if copies is None else copies] = 0.0

    @property
    def episode(self) -> np.ndarray:
        """The index of every copy's current episode (``World.episode``)."""
        return self.world.episode

    @property
    def next_episode(self) -> int:
        return self.world.next_episode

    def mark_finished(self, mask: np.ndarray) -> None:
        self.world.mark_finished(mask)

    def times(self) -> np.ndarray:
        return self.world.state.time

    def scores(self) -> np.ndarray:
        return self.world.scores()

    def signal_totals(self) -> np.ndarray:
        """Columns in ``SIGNALS`` order: wall contacts, broken rules, tasks done, items held,
        metres of progress toward the targets."""
        state = self.world.state
        totals = self._totals
        totals[:, 0] = state.wall_contacts
        totals[:, 1] = state.violations.sum(axis=1)
        totals[:, 2] = (state.done & state.required).sum(axis=1)
        totals[:, 3] = state.holding.sum(axis=1)
        totals[:, 4] = self._progress
        return totals

    def timed_out(self) -> np.ndarray:
        return self.world.state.timed_out

    def max_episode_steps(self) -> int:
        """Control steps in a time limit, plus slack for trees that outlive a finished world."""
        return int(np.ceil(self.time_limit / self.decision_seconds)) + 10

    def observation_size(self, groups: list[str]) -> int:
        return sum(self.world.sizes[g] for g in groups)


SPANNING_GOALS = ("complete", "")
"""Goals that span several tasks: their nodes earn the scenario's task and item rewards."""


class ScenarioRewards:
    """Defaults of ``Learn`` reward constants from the task file's ``reward:`` block (the
    shaped reward a flat agent of the gym env gets), so every node speaks the scene's scale:
    the per-decision cost, the wall and rule costs, and for nodes whose goal spans the
    episode (``complete``, or none) the reward per task done and item picked, with
    ``all_completed`` as the success reward of ``complete``. Nodes with a target (``reach``,
    ``hold``, ``task``) earn the task file's ``progress`` per metre moved toward it, by
    default ``PROGRESS_PER_HALF_EXTENT`` over the placement area's half-width."""

    def __init__(self, world: World) -> None:
        self.spec = world.config.reward
        given = self.spec.progress
        self.progress = PROGRESS_PER_HALF_EXTENT / world.scale if given is None else given

    def __call__(self, goal: str) -> dict[str, float]:
        spec = self.spec
        defaults = {
            "step_penalty": spec.per_decision,
            "wall_penalty": spec.wall_contact,
            "violation_penalty": spec.violation,
        }
        if goal in SPANNING_GOALS:
            defaults["task_reward"] = spec.task_completed
            defaults["item_reward"] = spec.item_picked
        else:
            defaults["progress_reward"] = self.progress
        if goal == "complete":
            defaults["success_reward"] = spec.all_completed
        return defaults


class GroupsObserver:
    """Rows of ``World.observe(groups)``, computed once per world change. The groups other
    than ``rays`` are computed for every copy at the first request after a change; the ray
    fan of a copy is cast when that copy first asks (a copy holding its decision does not)."""

    def __init__(self, sim: SimWorld, groups: tuple[str, ...]) -> None:
        self.sim = sim
        self.groups = groups
        self.size = sim.observation_size(list(groups))
        self._seen = -1
        self._rows = np.zeros((sim.n_envs, self.size), dtype=np.float32)
        self._rays: tuple[int, int] | None = None
        """The columns of ``rays`` in a row, if observed."""
        if "rays" in groups:
            start = sim.observation_size(list(groups[: groups.index("rays")]))
            self._rays = (start, start + sim.observation_size(["rays"]))
        self._cast = np.zeros(sim.n_envs, dtype=bool)
        """Copies whose fan was cast since the world last changed."""

    def gather(self, copies: np.ndarray, out: np.ndarray) -> None:
        version = self.sim.world.version
        if self._seen != version:
            if self.groups:
                self._rows[:] = self.sim.world.observe(self.groups, copies)
            self._seen = version
            self._cast[:] = False
            self._cast[copies] = True
        elif self._rays is not None:
            missing = copies[~self._cast[copies]]
            if len(missing):
                start, stop = self._rays
                self._rows[missing, start:stop] = self.sim.world.observe_rays(missing)[missing]
                self._cast[missing] = True
        np.take(self._rows, copies, axis=0, out=out)


class ObserverCache:
    """One observer per group list (nodes of one brain share it)."""

    def __init__(self, sim: SimWorld) -> None:
        self.sim = sim
        self._made: dict[tuple[str, ...], GroupsObserver] = {}

    def __call__(self, brain: Brain, node: TreeNode) -> GroupsObserver:
        key = tuple(brain.settings.observations)
        if key not in self._made:
            self._made[key] = GroupsObserver(self.sim, key)
        return self._made[key]


class ReachGoal:
    """Done when the task is done; impossible when the episode does not require it (its
    object is absent). Starting aims the copy's ``target`` observation at the object."""

    __slots__ = ("world", "copy", "task", "obj", "row")

    def __init__(self, world: World, copy: int, task: int, obj: int) -> None:
        self.world, self.copy, self.task, self.obj = world, copy, task, obj
        self.row = -1

    def start(self) -> None:
        if self.obj >= 0:
            self.world.set_target(self.copy, self.obj)

    def reached(self) -> bool:
        return bool(self.world.state.done[self.copy, self.task])

    def impossible(self) -> bool:
        return not self.world.state.required[self.copy, self.task]

    def indices(self) -> tuple[int, int]:
        return self.task, 0

    @staticmethod
    def settled(
        state: EpisodeState, copies: np.ndarray, a: np.ndarray, b: np.ndarray
    ) -> np.ndarray:
        """``reached() or impossible()`` of many goals of this kind (``indices`` as ``a, b``)."""
        return state.done[copies, a] | ~state.required[copies, a]


class HoldGoal:
    """Done when the copy holds the item; impossible when the item is not there to pick up
    (absent from this episode, or gone) and not held. Starting aims the copy's ``target``
    observation at the item."""

    __slots__ = ("world", "copy", "item", "obj", "row")

    def __init__(self, world: World, copy: int, item: int, obj: int) -> None:
        self.world, self.copy, self.item, self.obj = world, copy, item, obj
        self.row = -1

    def start(self) -> None:
        self.world.set_target(self.copy, self.obj)

    def reached(self) -> bool:
        return bool(self.world.state.holding[self.copy, self.item])

    def impossible(self) -> bool:
        state = self.world.state
        return not state.visible[self.copy, self.obj] and not state.holding[self.copy, self.item]

    def indices(self) -> tuple[int, int]:
        return self.item, self.obj

    @staticmethod
    def settled(
        state: EpisodeState, copies: np.ndarray, a: np.ndarray, b: np.ndarray
    ) -> np.ndarray:
        return state.holding[copies, a] | ~state.visible[copies, b]


class _Untargeted:
    """What a goal without a target does: aims at nothing, is never impossible, and has no
    indices in the factory's table."""

    __slots__ = ("row",)

    def __init__(self) -> None:
        self.row = -1

    def start(self) -> None:
        return

    def impossible(self) -> bool:
        return False

    def indices(self) -> tuple[int, int]:
        return 0, 0


class CompleteGoal(_Untargeted):
    """Done when every task the episode requires is done (the whole scenario)."""

    __slots__ = ("world", "index")

    def __init__(self, world: World, index: int) -> None:
        super().__init__()
        self.world, self.index = world, index

    def reached(self) -> bool:
        return bool(self.world.state.succeeded[self.index])

    @staticmethod
    def settled(
        state: EpisodeState, copies: np.ndarray, a: np.ndarray, b: np.ndarray
    ) -> np.ndarray:
        return state.succeeded[copies]


class NoGoal(_Untargeted):
    """Never reached: the node runs until the episode ends or its ``max_steps``."""

    __slots__ = ()

    def reached(self) -> bool:
        return False

    @staticmethod
    def settled(
        state: EpisodeState, copies: np.ndarray, a: np.ndarray, b: np.ndarray
    ) -> np.ndarray:
        return np.zeros(len(copies), dtype=bool)


class GoalFactory:
    """Makes each copy's goals, and checks many of them at once (``settled``): every goal it
    makes gets a ``row`` of its table, (kind, copy, a, b) with the goal's ``indices``, and
    each kind's ``settled`` checks its rows."""

    def __init__(self, sim: SimWorld) -> None:
        self.sim = sim
        config = sim.world.config
        self.task_names = list(sim.world.rules.task_names)
        self.reach = {spec.reach: name for name, spec in config.tasks.items()}
        self.item_names = list(sim.world.rules.item_names)
        self._rows: list[tuple[int, int, int, int]] = []
        self._table = np.zeros((0, 4), dtype=np.int64)

    def __call__(self, predicate: str, target: str, copy: int) -> Goal:
        goal = self._make(predicate, target, copy)
        goal.row = len(self._rows)
        self._rows.append((_KINDS.index(type(goal)), copy, *goal.indices()))  # type: ignore[attr-defined]
        return goal

    def settled(self, rows: np.ndarray) -> np.ndarray:
        """Whether the goals of ``rows`` are reached or impossible (``reached() or
        impossible()`` of each, from the same state)."""
        if len(self._table) != len(self._rows):
            self._table = np.array(self._rows, dtype=np.int64).reshape(-1, 4)
        kind, copy, a, b = self._table[rows].T
        state = self.sim.world.state
        out = np.zeros(len(rows), dtype=bool)
        for code in np.unique(kind).tolist():
            mine = kind == code
            out[mine] = _KINDS[code].settled(state, copy[mine], a[mine], b[mine])
        return out

    def _make(self, predicate: str, target: str, copy: int) -> Goal:
        world = self.sim.world
        if predicate == "":
            return NoGoal()
        if predicate == "complete":
            return CompleteGoal(world, copy)
        if predicate == "reach":
            task = self.reach.get(target)
            if task is None:
                valid = ", ".join(sorted(self.reach))
                raise ValueError(f"goal 'reach': no task reaches {target!r} (valid: {valid})")
            obj = world.object_index(target)
        elif predicate == "hold":
            if target not in self.item_names:
                valid = ", ".join(self.item_names) or "none in this scenario"
                raise ValueError(f"goal 'hold': {target!r} is not an item (valid: {valid})")
            obj = world.object_index(target)
            return HoldGoal(world, copy, world.item_index(target), obj)
        elif predicate == "task":
            if target not in self.task_names:
                valid = ", ".join(self.task_names)
                raise ValueError(f"goal 'task': {target!r} is not a task (valid: {valid})")
            task, obj = target, world.object_index(world.config.tasks[target].reach)
        else:
            valid = ", ".join(GOAL_PREDICATES)
            raise ValueError(f"unknown goal {predicate!r} (valid: {valid})")
        return ReachGoal(world, copy, world.task_index(task), obj)


_KINDS = (NoGoal, ReachGoal, HoldGoal, CompleteGoal)
"""The kinds of goal in ``GoalFactory``'s table, by code."""
