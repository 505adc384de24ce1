"""``LearningSequence`` and ``LearningFallback``: learning composite nodes (Definition 1,
Algorithm 1, equations 9-12 of the MDRL-BT paper).

The node's policy chooses, from the global state, which child to run next among those not
yet finished (finished children are masked out, and the mask is part of the observation).
One decision's transition spans the whole run of the chosen child: an SMDP step of ``k``
control steps (the learner discounts by ``gamma**k``) whose reward is equation (11),

    r_i = f1(T_i) + f2(G_i)   for a normal child:   f1(T) = time_reward * T (seconds),
                                                     f2 = success_value or failure_value
    r_i = f1(T_i) + R_i       for a learning child: R_i its learning nodes' reward meanwhile,
                                                     less their progress reward

times ``reward_scale`` (equation 12's normalization, a constant so targets stay stationary).
With ``reward_mode="discounted"`` both terms are discounted step by step within the child's
run (Σ_j γ^j r_j) instead of summed; f2 of a normal child then counts undiscounted at its end.
A sequence ends with FAILURE on any child's failure and SUCCESS when all succeeded; a
fallback ends with SUCCESS on any success and FAILURE when all failed (Definition 1). The
episode ends with a terminal transition; a halt ends it truncated (bootstrapped).

``mode="step"`` (the default) decides child by child, each decision seeing the state at
that moment; ``mode="order"`` is Algorithm 1 read literally: the whole order is chosen when
the node starts (see ``plans``).

No decision costs the copy a control step: when the node needs a decision it registers a
request and returns RUNNING without ticking a child; the control loop answers all option
requests in one batch per brain and re-ticks those trees within the same control step
(``run.episodes``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from mdrlbt.bt.node import ControlNode
from mdrlbt.bt.status import FAILURE, RUNNING, SUCCESS, Status
from mdrlbt.learning.attachment import (
    CopyLearning,
    LearningNode,
    LearningRuntime,
    constant_ports,
    subtree_learns,
)
from mdrlbt.learning.node_types import LEARNING_MODES as MODES
from mdrlbt.learning.node_types import REWARD_MODES
from mdrlbt.learning.option_brain import OptionBrain


@dataclass(frozen=True, slots=True)
class OptionSettings:
    brain: str
    mode: str = "step"
    time_reward: float = 0.0
    """f1's slope: reward per simulated second a child runs (negative: a cost)."""
    success_value: float = 1.0
    failure_value: float = -1.0
    reward_scale: float = 1.0
    reward_mode: str = "sum"
    """``sum``: equation (12)'s plain sum over the child's run; ``discounted``: each control
    step's reward discounted within the run, Σ_j γ^j r_j (the SMDP return of Sutton, Precup
    and Singh 1999), so that a child's reward counts less the later it comes."""

    @classmethod
    def from_ports(cls, node: ControlNode) -> OptionSettings:
        values = constant_ports(node, cls.__dataclass_fields__)
        settings = cls(**values)
        for name, value, valid in (
            ("mode", settings.mode, MODES),
            ("reward_mode", settings.reward_mode, REWARD_MODES),
        ):
            if value not in valid:
                raise ValueError(f"{node.label}: {name} {value!r} is not one of {', '.join(valid)}")
        return settings


class LearningComposite(LearningNode, ControlNode):
    __slots__ = (
        "settings",
        "brain_ref",
        "runtime",
        "copy",
        "slot",
        "available",
        "child_learns",
        "current",
        "awaiting",
        "child_started",
        "ledger_at_start",
        "ledger_seen",
        "discounted",
        "gamma",
    )
    stop_on: ClassVar[Status]
    """The child status that ends the node at once (FAILURE for a sequence)."""
    all_done: ClassVar[Status]
    """The node's status when every child finished without ``stop_on``."""

    def setup(self) -> None:
        self.settings = OptionSettings.from_ports(self)
        self.brain_ref: OptionBrain | None = None
        self.runtime: LearningRuntime | None = None
        self.copy = -1
        self.slot = -1
        self.available = np.ones(len(self.children), dtype=bool)
        self.child_learns = [subtree_learns(child) for child in self.children]
        self.current = -1
        self.awaiting = False
        self.child_started = 0.0
        self.ledger_at_start = 0.0
        self.ledger_seen = 0.0
        self.discounted = 0.0
        self.gamma = 1.0

    def attach(self, learning: CopyLearning) -> None:
        brain = learning.runtime.brain(self.settings.brain, self)
        if not isinstance(brain, OptionBrain) or brain.space.size != len(self.children):
            raise ValueError(
                f"{self.label} has {len(self.children)} children, so its brain "
                f"{self.settings.brain!r} needs no 'actions:' and one choice per child"
            )
        self.brain_ref = brain
        self.runtime = learning.runtime
        self.gamma = brain.settings.reward_signals.extrinsic.gamma
        self.copy = learning.index
        self.slot = brain.add_slot(learning.index, learning.runtime.observer(brain, self))

    def execute_tick(self) -> Status:
        brain = self.brain_ref
        if brain is None:
            raise RuntimeError(f"{self.label} was ticked before its tree was attached")
        if self.status is not RUNNING:  # first tick, or ticked again after finishing
            self._begin(brain)
        self.status = RUNNING
        children = self.children
        while True:
            if self.current < 0:
                choice = int(brain.choice[self.slot]) if self.awaiting else -1
                if choice < 0:
                    brain.request(self.slot, self.available, plan=self._plans())
                    self.awaiting = True
                    return RUNNING
                brain.choice[self.slot] = -1
                self.awaiting = False
                self._start_child(choice)
            elif self.settings.reward_mode == "discounted":
                self._gather(brain)
            child_status = children[self.current].execute_tick()
            if child_status is RUNNING:
                return RUNNING
            finished = self._finish_child(brain, child_status)
            if finished is not None:
                return finished
            if self._plans():
                following = brain.advance_order(self.slot)
                if following >= 0:
                    self._start_child(following)

    def _plans(self) -> bool:
        return self.settings.mode == "order"

    def _begin(self, brain: OptionBrain) -> None:
        self.available[:] = True
        self.current = -1
        self.awaiting = False
        brain.choice[self.slot] = -1

    def _start_child(self, index: int) -> None:
        assert self.runtime is not None
        self.current = index
        self.child_started = float(self.runtime.time[self.copy])
        self.ledger_at_start = self.ledger_seen = float(self.runtime.ledger.earned[self.copy])
        self.discounted = 0.0

    def _gather(self, brain: OptionBrain) -> None:
        """``discounted``: add what the child earned since the last tick, discounted by the
        control steps before it was earned (the rewards of step j arrive at tick j + 1)."""
        assert self.runtime is not None
        ledger = float(self.runtime.ledger.earned[self.copy])
        if ledger != self.ledger_seen:
            earned_at = max(int(brain.transitions.steps[self.slot]) - 1, 0)
            self.discounted += self.gamma**earned_at * (ledger - self.ledger_seen)
            self.ledger_seen = ledger

    def _time_reward(self, brain: OptionBrain, seconds: float) -> float:
        """f1: the time reward of the child's run, summed or discounted per control step."""
        rate = self.settings.time_reward
        steps = int(brain.transitions.steps[self.slot])
        if self.settings.reward_mode == "sum" or steps == 0 or self.gamma == 1.0:
            return rate * seconds
        per_step = rate * seconds / steps
        return per_step * (1.0 - self.gamma**steps) / (1.0 - self.gamma)

    def _finish_child(self, brain: OptionBrain, child_status: Status) -> Status | None:
        """Reward the finished child's decision (eq. 11); return the node's status if it ends."""
        assert self.runtime is not None
        settings, index = self.settings, self.current
        seconds = float(self.runtime.time[self.copy]) - self.child_started
        reward = self._time_reward(brain, seconds)
        if self.child_learns[index] and settings.reward_mode == "discounted":
            self._gather(brain)
            reward += self.discounted
        elif self.child_learns[index]:
            reward += float(self.runtime.ledger.earned[self.copy]) - self.ledger_at_start
        elif child_status is SUCCESS:
            reward += settings.success_value
        elif child_status is FAILURE:
            reward += settings.failure_value
        brain.add_reward(self.slot, reward * settings.reward_scale)
        self.available[index] = False
        self.current = -1
        if child_status is self.stop_on:
            return self._end(brain, child_status)
        if not self.available.any():
            return self._end(brain, self.all_done)
        return None

    def _end(self, brain: OptionBrain, status: Status) -> Status:
        brain.end(self.slot, terminated=True)
        self.halt_children(0)
        self.status = status
        return status

    def halt(self) -> None:
        if self.status is RUNNING and self.brain_ref is not None:
            self.brain_ref.end(self.slot, terminated=False)
        self.current = -1
        self.awaiting = False
        ControlNode.halt(self)


class LearningSequence(LearningComposite):
    """Runs children in a learned order; FAILURE on any failure, SUCCESS when all succeed."""

    __slots__ = ()
    stop_on = FAILURE
    all_done = SUCCESS


class LearningFallback(LearningComposite):
    """Runs children in a learned order; SUCCESS on any success, FAILURE when all fail."""

    __slots__ = ()
    stop_on = SUCCESS
    all_done = FAILURE
