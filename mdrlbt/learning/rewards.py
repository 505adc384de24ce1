"""What learning action nodes earn while they act, and the per-copy ledger of it.

``StepRewards`` are a ``Learn`` node's rewards after every control step it acted in; an
action brain adds them to its slots' open transitions in one numpy pass per step. The
``RewardLedger`` keeps, per copy, everything the learning action nodes of the copy earned
since its episode began: an option node reads from it the learned reward of a child that
learns (equation 11 of the paper). It is written only through its methods: action brains
credit what their nodes earn, the episode loop clears a copy whose episode begins.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

EVENTS = ("wall_contact", "rule_break", "task_completed", "item_picked")
"""Events of a copy's episode that earn learning action nodes a reward, in the column order
of the world's ``event_counts``."""


@dataclass(frozen=True, slots=True)
class StepRewards:
    """Reward a learning action node gets after every control step it acted in (negative
    values are costs): ``per_step`` always, and per event of its copy in that step:
    ``wall_contact`` per new wall contact, ``rule_break`` per broken rule of the scenario,
    ``task_completed`` per task done and ``item_picked`` per item picked up."""

    per_step: float = 0.0
    wall_contact: float = 0.0
    rule_break: float = 0.0
    task_completed: float = 0.0
    item_picked: float = 0.0

    def per_event(self) -> tuple[float, ...]:
        return tuple(getattr(self, name) for name in EVENTS)


NO_STEP_REWARDS = StepRewards()


class RewardLedger:
    """Reward earned by the learning action nodes of each copy since its episode began
    (``earned``, read by option nodes)."""

    def __init__(self, n_envs: int) -> None:
        self.earned = np.zeros(n_envs, dtype=np.float64)

    def credit(self, copies: np.ndarray, rewards: np.ndarray) -> None:
        """Add ``rewards[i]`` to copy ``copies[i]`` (a copy may appear more than once)."""
        np.add.at(self.earned, copies, rewards)

    def credit_one(self, copy: int, reward: float) -> None:
        self.earned[copy] += reward

    def clear(self, copies: np.ndarray) -> None:
        """The episodes of ``copies`` begin: nothing earned yet."""
        self.earned[copies] = 0.0
