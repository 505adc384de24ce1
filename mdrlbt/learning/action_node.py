"""``Learn``: a learning action node (Definition 2, Algorithm 2 of the MDRL-BT paper).

The node is an option ``<I = S, mu, beta>``: its episode starts on the first tick, and on each
tick while its goal neither holds nor has become impossible it asks its brain for an action
(the copy's control for this step) and returns RUNNING. It ends with

- SUCCESS when the goal holds (terminal transition, ``success_reward`` added),
- FAILURE when the goal became impossible (terminal, ``failure_reward`` added),
- FAILURE after ``max_steps`` decisions (truncated: the learner bootstraps, a time limit is
  not a property of the state),
- a halt by its parent (a reactive parent or a Timeout preempting it): truncated too.

Per-step rewards (``step_penalty``, ``wall_penalty`` per new wall contact,
``violation_penalty`` per broken rule, ``task_reward`` per task completed, ``item_reward``
per item picked up while the node runs and ``progress_reward`` per metre moved toward the
node's target; rewards, so costs are negative) are added by the brain after every physics
step (``ActionBrain.after_world_step``). Left out, they take the scenario's shaped reward for
the node's goal: a ``complete`` node (the flat baseline) earns the task file's
``task_completed`` and ``item_picked`` on the way, as a flat agent of the gym env does, and a
node with a target earns progress toward it (``ScenarioRewards``). ``goal``/``target`` name
a scenario predicate and its object (``reach`` ``victim``); the world resolves them to a
``Goal``.
"""

from __future__ import annotations

from dataclasses import dataclass

from mdrlbt.bt.node import ActionNode
from mdrlbt.bt.status import FAILURE, IDLE, RUNNING, SUCCESS, Status
from mdrlbt.learning.attachment import (
    NO_REWARD_DEFAULTS,
    CopyLearning,
    Goal,
    LearningNode,
    RewardDefaults,
    constant_ports,
)
from mdrlbt.learning.brains import ActionBrain, ParkedSlots, RequestQueue
from mdrlbt.learning.node_types import REWARD_PORTS
from mdrlbt.learning.transitions import StepRewards
from mdrlbt.rl.config import NodeRewards


@dataclass(frozen=True, slots=True)
class LearnSettings:
    """A ``Learn`` node's constants, read from its ports once. A reward constant the node
    leaves out comes from its brain's ``rewards:``, else from the scenario's defaults for
    the node's goal, else from the node type's default."""

    brain: str
    success_reward: float
    failure_reward: float
    step_penalty: float
    wall_penalty: float
    violation_penalty: float
    task_reward: float
    item_reward: float
    progress_reward: float
    goal: str = ""
    target: str = ""
    max_steps: int = 0
    """Decisions before the option gives up (0: no limit of its own)."""

    @classmethod
    def from_ports(
        cls,
        node: ActionNode,
        brain_rewards: NodeRewards | None = None,
        scenario_rewards: RewardDefaults = NO_REWARD_DEFAULTS,
    ) -> LearnSettings:
        values = constant_ports(node, cls.__dataclass_fields__)
        scenario = scenario_rewards(values.get("goal") or "")
        for name, _, default in REWARD_PORTS:
            if values.get(name) is None:
                shared = None if brain_rewards is None else getattr(brain_rewards, name)
                values[name] = scenario.get(name, default) if shared is None else shared
        return cls(**values)

    def step_rewards(self) -> StepRewards:
        return StepRewards(
            per_step=self.step_penalty,
            wall_contact=self.wall_penalty,
            rule_break=self.violation_penalty,
            task_completed=self.task_reward,
            item_picked=self.item_reward,
            progress=self.progress_reward,
        )


class Learn(LearningNode, ActionNode):
    """While it keeps RUNNING, its tick only counts a decision and asks its brain for one,
    so a Learn under nodes that pass RUNNING up parks its tree on its brain's
    ``ParkedSlots`` (``learning.brains``), which says when the tree must be ticked again."""

    __slots__ = ("settings", "brain_ref", "requests", "slot", "goal_ref", "may_park", "parking")
    learns_actions = True
    can_park = True

    def setup(self) -> None:
        self.settings = LearnSettings.from_ports(self)
        self.brain_ref: ActionBrain | None = None
        self.requests: RequestQueue | None = None
        self.goal_ref: Goal | None = None
        self.slot = -1
        self.may_park = False
        self.parking: ParkedSlots | None = None

    def attach(self, learning: CopyLearning) -> None:
        brain = learning.runtime.brain(self.settings.brain, self)
        if not isinstance(brain, ActionBrain):
            raise ValueError(
                f"{self.label}: brain {self.settings.brain!r} has no actions (it drives "
                "learning composite nodes); give a Learn node a brain with 'actions:'"
            )
        runtime = learning.runtime
        self.settings = settings = LearnSettings.from_ports(
            self, brain.settings.rewards, runtime.reward_defaults
        )
        observer = runtime.observer(brain, self)
        self.brain_ref = brain
        self.goal_ref = goal = runtime.goal(settings.goal, settings.target, learning.index)
        row = goal.row if runtime.goals_settled is not None else -1
        self.slot = brain.add_slot(
            learning.index, observer, settings.step_rewards(), row, settings.max_steps
        )

    def tick(self) -> Status:
        brain, goal, slot = self.brain_ref, self.goal_ref, self.slot
        if brain is None or goal is None:
            raise RuntimeError(f"{self.label} was ticked before its tree was attached")
        requests = self.requests
        if requests is None:  # the brain's queue exists once its learner is built
            requests = self.requests = brain.requests
            self.parking = brain.parking if self.may_park else None
        if self.status is not RUNNING:  # a new option episode
            requests.decisions[slot] = 0
            goal.start()
        if goal.reached():
            brain.end(slot, terminated=True, bonus=self.settings.success_reward)
            return SUCCESS
        if goal.impossible():
            brain.end(slot, terminated=True, bonus=self.settings.failure_reward)
            return FAILURE
        if requests.asked_at[slot] != requests.tick:  # the first tick of this control step
            limit = self.settings.max_steps
            if limit and requests.decisions[slot] >= limit:
                brain.end(slot, terminated=False)
                return FAILURE
            requests.decisions[slot] += 1
        requests.add(slot)
        parking = self.parking
        if parking is not None:  # its next ticks only ask again: ParkedSlots.wake does that
            parking.park(brain.slot_copy[slot], slot)
            self.tree.park(parking)
        return RUNNING

    def halt(self) -> None:
        if self.status is RUNNING and self.brain_ref is not None:
            self.brain_ref.end(self.slot, terminated=False)
        self.status = IDLE
