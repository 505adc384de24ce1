"""A scenario's rules as index arrays, and the per-copy episode state they act on.

``TaskRules`` turns ``TaskConfig`` into arrays (object of each task, stages, which items fit
which tasks); ``EpisodeState`` holds one row per copy; ``apply_rules`` advances every copy's
episode by one decision with numpy over all copies at once (no Python loop over copies).

The rules (MDRL-BT paper, section 5.1), all constants from task.yaml:
- reaching an item picks it up (it vanishes and is held);
- a task completes when the agent reaches its object, the task is required, its stage is
  open (every required task of a lower stage is done) and, if it needs an item, the agent
  holds one that fits; the object then vanishes;
- a task is required when its object is present and, if it needs an item, a fitting item is
  present (experiment 3: a fire with no compatible extinguisher is not required);
- violations are counted at their onset (entering the zone, not every decision in it):
  ``hazard`` near an item-needing object holding no fitting item, ``wrong_item`` reaching it
  holding only items that do not fit, ``order`` reaching a task's object before its stage;
- a wall contact is counted at its onset too.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from mdrlbt.sim.geometry import Walls
from mdrlbt.sim.task_config import TaskConfig

BoolArray = npt.NDArray[np.bool_]
VIOLATIONS = ("hazard", "wrong_item", "order")
HAZARD, WRONG_ITEM, ORDER = range(3)
CLOSED_STAGE = np.iinfo(np.int64).max


@dataclass(frozen=True)
class TaskRules:
    object_names: tuple[str, ...]
    task_names: tuple[str, ...]
    item_names: tuple[str, ...]
    task_object: npt.NDArray[np.intp]
    task_needs_item: BoolArray
    task_stage: npt.NDArray[np.int64]
    item_object: npt.NDArray[np.intp]
    fits: npt.NDArray[np.float64]
    """(I, T) 1 where item i fits task t's object."""
    reach_radius: npt.NDArray[np.float64]
    presence: npt.NDArray[np.float64]
    violation_penalty: npt.NDArray[np.float64]

    @classmethod
    def from_config(cls, config: TaskConfig) -> TaskRules:
        objects = tuple(config.objects)
        items = tuple(config.item_names())
        tasks = tuple(config.tasks)
        task_object = np.array([objects.index(t.reach) for t in config.tasks.values()])
        fits = np.array(
            [[config.tasks[t].reach in config.objects[item].fits for t in tasks] for item in items],
            dtype=np.float64,
        ).reshape(len(items), len(tasks))
        penalties = config.penalties
        return cls(
            object_names=objects,
            task_names=tasks,
            item_names=items,
            task_object=task_object.astype(np.intp),
            task_needs_item=np.array([t.needs_item for t in config.tasks.values()]),
            task_stage=np.array([t.stage for t in config.tasks.values()], dtype=np.int64),
            item_object=np.array([objects.index(i) for i in items], dtype=np.intp),
            fits=fits,
            reach_radius=np.array([o.reach_radius for o in config.objects.values()]),
            presence=np.array([o.presence for o in config.objects.values()]),
            violation_penalty=np.array(
                [penalties.hazard, penalties.wrong_item, penalties.order], dtype=np.float64
            ),
        )


def _zeros(shape: tuple[int, ...], dtype: type = bool) -> np.ndarray:
    return np.zeros(shape, dtype=dtype)


@dataclass
class EpisodeState:
    """One row per copy. ``present`` is fixed at reset; ``visible`` drops when an object is
    used (item picked up, victim saved, fire out, criminal caught)."""

    n: int
    objects: int
    tasks: int
    items: int
    object_xy: np.ndarray = field(init=False)
    present: np.ndarray = field(init=False)
    visible: np.ndarray = field(init=False)
    holding: np.ndarray = field(init=False)
    done: np.ndarray = field(init=False)
    required: np.ndarray = field(init=False)
    time: np.ndarray = field(init=False)
    decisions: np.ndarray = field(init=False)
    wall_touching: np.ndarray = field(init=False)
    wall_contacts: np.ndarray = field(init=False)
    violations: np.ndarray = field(init=False)
    in_zone: np.ndarray = field(init=False)
    """(N, 3, T): whether each violation's zone held last decision, for onsets."""
    finished: np.ndarray = field(init=False)
    succeeded: np.ndarray = field(init=False)
    timed_out: np.ndarray = field(init=False)
    reward: np.ndarray = field(init=False)
    episode_return: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        n, o, t, i = self.n, self.objects, self.tasks, self.items
        self.object_xy = _zeros((n, o, 2), np.float64)
        self.present = _zeros((n, o))
        self.visible = _zeros((n, o))
        self.holding = _zeros((n, i))
        self.done = _zeros((n, t))
        self.required = _zeros((n, t))
        self.time = _zeros((n,), np.float64)
        self.decisions = _zeros((n,), np.int64)
        self.wall_touching = _zeros((n,))
        self.wall_contacts = _zeros((n,), np.int64)
        self.violations = _zeros((n, len(VIOLATIONS)), np.int64)
        self.in_zone = _zeros((n, len(VIOLATIONS), t))
        self.finished = _zeros((n,))
        self.succeeded = _zeros((n,))
        self.timed_out = _zeros((n,))
        self.reward = _zeros((n,), np.float64)
        self.episode_return = _zeros((n,), np.float64)

    def clear(self, rows: npt.NDArray[np.intp]) -> None:
        """Zero every per-episode counter of ``rows`` (positions and presence are set apart)."""
        for name in (
            "holding", "done", "time", "decisions", "wall_touching", "wall_contacts",
            "violations", "in_zone", "finished", "succeeded", "timed_out", "reward",
            "episode_return",
        ):  # fmt: skip
            getattr(self, name)[rows] = 0


def required_tasks(rules: TaskRules, present: BoolArray) -> BoolArray:
    """(N, T): which tasks an episode asks for, given which objects are present (N, O)."""
    object_present = present[:, rules.task_object]
    fitting_present = (present[:, rules.item_object].astype(np.float64) @ rules.fits) > 0
    return object_present & (~rules.task_needs_item | fitting_present)


def open_tasks(rules: TaskRules, state: EpisodeState) -> BoolArray:
    """(N, T): tasks whose stage is open: no required task of a lower stage is pending."""
    pending = state.required & ~state.done
    lowest = np.where(pending, rules.task_stage, CLOSED_STAGE).min(axis=1, initial=CLOSED_STAGE)
    return rules.task_stage <= lowest[:, None]


def score(config: TaskConfig, rules: TaskRules, state: EpisodeState) -> npt.NDArray[np.float64]:
    """Points x completed / required - wall-contact and violation penalties (may be < 0)."""
    required = state.required.sum(axis=1)
    completed = (state.done & state.required).sum(axis=1)
    fraction = np.divide(completed, required, out=np.ones(state.n), where=required > 0)
    wall_cost = config.penalties.wall_contact * state.wall_contacts
    return config.points * fraction - wall_cost - state.violations @ rules.violation_penalty


@dataclass
class RuleContext:
    """What ``apply_rules`` needs besides the state, built once per world."""

    config: TaskConfig
    rules: TaskRules
    walls: Walls
    decision_seconds: float
    touch_distance: float = field(init=False)
    violation_reward: npt.NDArray[np.float64] = field(init=False)
    items: bool = field(init=False)
    """The scenario has items to pick up."""
    needs_items: bool = field(init=False)
    """Some task needs an item (so hazard and wrong-item zones exist)."""
    staged: bool = field(init=False)
    """The tasks have more than one stage (so stages close and order zones exist)."""

    def __post_init__(self) -> None:
        rules = self.rules
        self.touch_distance = self.config.agent.radius + self.config.rules.wall_contact_margin
        self.violation_reward = rules.violation_penalty * self.config.reward.violation
        self.items = len(rules.item_object) > 0
        self.needs_items = bool(rules.task_needs_item.any())
        self.staged = len(set(rules.task_stage.tolist())) > 1


def _onsets(state: EpisodeState, kind: int, now: BoolArray) -> npt.NDArray[np.int64]:
    new = (now & ~state.in_zone[:, kind]).sum(axis=1)
    state.in_zone[:, kind] = now
    state.violations[:, kind] += new
    return new


def apply_rules(
    context: RuleContext,
    state: EpisodeState,
    agent_xy: np.ndarray,
    near_walls: BoolArray | None = None,
) -> None:
    """Advance every unfinished copy by one decision: pick-ups, tasks, violations, walls,
    termination; writes ``state.reward`` for this decision. ``near_walls``: the copies that
    may touch a wall (the others are not measured), None: every copy may."""
    rules, config = context.rules, context.config
    reward_spec = config.reward
    active = ~state.finished
    state.time[active] += context.decision_seconds
    state.decisions[active] += 1

    offset = state.object_xy - agent_xy[:, None, :]
    distance = np.hypot(offset[..., 0], offset[..., 1])
    within = state.visible & (distance <= rules.reach_radius) & active[:, None]

    # What a scenario cannot have is not computed: without items nothing is picked up; with
    # one stage every task is open; with no task needing an item no hazard or wrong-item zone
    # exists. The state and the reward come out the same (the skipped terms are all zero).
    picked = 0
    if context.items:
        picked_now = within[:, rules.item_object]
        state.holding |= picked_now
        state.visible[:, rules.item_object] &= ~picked_now
        picked = picked_now.sum(axis=1)

    reached = within[:, rules.task_object]
    pending = state.required & ~state.done
    completed = reached & pending
    if context.staged:
        is_open = open_tasks(rules, state)
        completed &= is_open
    if context.needs_items:
        fitting_held = (state.holding.astype(np.float64) @ rules.fits) > 0
        completed &= ~rules.task_needs_item | fitting_held
    state.done |= completed
    state.visible[:, rules.task_object] &= ~completed

    violation_onsets = np.zeros((state.n, len(VIOLATIONS)), dtype=np.int64)
    if context.needs_items:
        needs_missing = rules.task_needs_item & ~fitting_held & ~state.done
        near = state.visible[:, rules.task_object] & active[:, None]
        near &= distance[:, rules.task_object] <= config.rules.hazard_radius
        holding_any = state.holding.any(axis=1)[:, None]
        violation_onsets[:, HAZARD] = _onsets(state, HAZARD, near & needs_missing)
        wrong = reached & needs_missing & holding_any
        violation_onsets[:, WRONG_ITEM] = _onsets(state, WRONG_ITEM, wrong)
    if context.staged:
        violation_onsets[:, ORDER] = _onsets(state, ORDER, reached & ~is_open & pending)

    touching = active.copy() if near_walls is None else near_walls & active
    near = np.flatnonzero(touching)
    gap = context.walls.distance(agent_xy[near]).min(axis=1, initial=np.inf)
    touching[near] = gap <= context.touch_distance
    wall_onsets = touching & ~state.wall_touching
    state.wall_touching[:] = touching
    state.wall_contacts += wall_onsets

    all_done = ~(state.required & ~state.done).any(axis=1)
    newly_succeeded = all_done & active
    timed_out = active & ~all_done & (state.time >= config.time_limit - 1e-9)
    state.succeeded |= newly_succeeded
    state.timed_out |= timed_out
    state.finished |= newly_succeeded | timed_out

    reward = state.reward
    reward[:] = reward_spec.per_decision * active
    reward += reward_spec.task_completed * completed.sum(axis=1)
    reward += reward_spec.all_completed * newly_succeeded
    reward += reward_spec.item_picked * picked
    reward += reward_spec.wall_contact * wall_onsets
    reward += violation_onsets @ context.violation_reward
    state.episode_return += reward


def worth_visiting(rules: TaskRules, state: EpisodeState, rows: npt.ArrayLike) -> BoolArray:
    """(R, O): objects whose visit makes progress now in each of ``rows``, by the rules above.

    A task's object is worth it while its task is pending, its stage is open and, if it
    needs an item, a fitting one is held; an item while it fits a pending task that needs an
    item and has none fitting held; any other object always (visibility is checked apart)."""
    pending = state.required[rows] & ~state.done[rows]
    fitting = (state.holding[rows].astype(np.float64) @ rules.fits) > 0
    lowest = np.where(pending, rules.task_stage, CLOSED_STAGE).min(axis=1, initial=CLOSED_STAGE)
    is_open = rules.task_stage <= lowest[:, None]
    doable = pending & is_open & (~rules.task_needs_item | fitting)
    lacking = pending & rules.task_needs_item & ~fitting
    objects = len(rules.object_names)
    reaches = np.zeros((len(rules.task_names), objects))
    reaches[np.arange(len(rules.task_names)), rules.task_object] = 1.0
    worth = np.ones((len(pending), objects), dtype=bool)
    task_objects = reaches.any(axis=0)
    worth[:, task_objects] = ((doable.astype(np.float64) @ reaches) > 0)[:, task_objects]
    if len(rules.item_names):
        item_worth = (lacking.astype(np.float64) @ rules.fits.T) > 0
        worth[:, rules.item_object] &= item_worth
    return worth
