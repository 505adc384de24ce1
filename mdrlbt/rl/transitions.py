"""What a driver hands to a learner: one batch of transitions, one row per acting slot.

A *slot* is whoever owns a trajectory: one copy of an environment, or one learning node in one
copy of a tree. A transition may span ``steps`` control steps (an SMDP step of an option): its
reward is what the driver accumulated over them and the learner discounts it by ``gamma**steps``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mdrlbt.rl.errors import TransitionError


@dataclass(frozen=True)
class ActionSpace:
    """``discrete`` actions are ints in ``[0, size)``; continuous ones are float vectors.

    Continuous learners work in ``[-1, 1]`` (SAC squashes with tanh; PPO's Gaussian is clipped
    there by the driver); ``low``/``high`` are the environment's bounds the driver maps onto.
    """

    discrete: bool
    size: int
    low: np.ndarray | None = None
    high: np.ndarray | None = None

    @property
    def passes_through(self) -> bool:
        """Whether the environment takes the learner's actions as they are."""
        return self.discrete or self.low is None or self.high is None

    def to_env(self, actions: np.ndarray) -> np.ndarray:
        if self.passes_through:
            return actions
        unit = np.clip(actions, -1.0, 1.0)
        return self.low + (unit + 1.0) * (0.5 * (self.high - self.low))


@dataclass(frozen=True)
class Decision:
    """A learner's answer to a batch of requests: actions and their log-probabilities."""

    actions: np.ndarray
    log_probs: np.ndarray


@dataclass(frozen=True)
class Explanation:
    """What a learner would answer, for a viewer: every action's probability (``[B, A]``;
    NaN for continuous actions) and the critic's value estimate (``[B]``)."""

    probs: np.ndarray
    values: np.ndarray


@dataclass(frozen=True)
class Transitions:
    """A batch of ``B`` finished transitions; each slot appears at most once per batch.

    ``masks``/``next_masks`` (``bool [B, A]``, True = allowed) are given for masked discrete
    actions; ``log_probs`` are the ones ``act`` returned (PPO needs them, SAC ignores them).
    """

    slots: np.ndarray
    obs: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray
    steps: np.ndarray
    terminated: np.ndarray
    truncated: np.ndarray
    next_obs: np.ndarray
    log_probs: np.ndarray | None = None
    masks: np.ndarray | None = None
    next_masks: np.ndarray | None = None

    def __len__(self) -> int:
        return int(self.slots.shape[0])

    def check(self, obs_size: int, space: ActionSpace) -> None:
        """Raise ``TransitionError`` naming the first field whose shape does not fit."""
        size = len(self)
        expected_action = (size,) if space.discrete else (size, space.size)
        shapes = {
            "obs": (self.obs.shape, (size, obs_size)),
            "next_obs": (self.next_obs.shape, (size, obs_size)),
            "actions": (self.actions.shape, expected_action),
            "rewards": (self.rewards.shape, (size,)),
            "steps": (self.steps.shape, (size,)),
            "terminated": (self.terminated.shape, (size,)),
            "truncated": (self.truncated.shape, (size,)),
        }
        for optional in ("log_probs", "masks", "next_masks"):
            value = getattr(self, optional)
            if value is not None:
                want = (size,) if optional == "log_probs" else (size, space.size)
                shapes[optional] = (value.shape, want)
        for name, (got, want) in shapes.items():
            if tuple(got) != want:
                raise TransitionError(
                    f"transitions.{name} has shape {tuple(got)}, expected {want} "
                    f"({size} slots, {obs_size} observations, {space.size} actions)"
                )
        if np.any(self.steps < 1):
            raise TransitionError("transitions.steps must be >= 1 (control steps spanned)")


@dataclass(frozen=True)
class PackedTransitions:
    """Batches in one: every column concatenated, ``bounds[i]`` to ``bounds[i + 1]`` the rows
    of batch ``i`` (what a rollout worker sends: a few arrays, not one per batch)."""

    rows: Transitions
    bounds: np.ndarray

    @staticmethod
    def of(batches: list[Transitions], action_count: int) -> PackedTransitions:
        """``batches`` packed; masks missing from some batches read all allowed."""
        bounds = np.cumsum([0, *(len(batch) for batch in batches)])
        columns = {}
        for name in Transitions.__dataclass_fields__:
            values = [getattr(batch, name) for batch in batches]
            if all(value is None for value in values):
                columns[name] = None
                continue
            if any(value is None for value in values):  # only masks may be left out
                values = [
                    np.ones((len(batch), action_count), dtype=bool) if value is None else value
                    for batch, value in zip(batches, values, strict=True)
                ]
            columns[name] = np.concatenate(values)
        return PackedTransitions(Transitions(**columns), bounds)

    def batches(self, slot_offset: int = 0) -> list[Transitions]:
        """The batches again, in order, their slots moved by ``slot_offset``."""
        rows = self.rows
        found = []
        for start, end in zip(self.bounds[:-1].tolist(), self.bounds[1:].tolist(), strict=True):
            part = {
                name: None if value is None else value[start:end]
                for name, value in vars(rows).items()
            }
            part["slots"] = part["slots"] + slot_offset
            found.append(Transitions(**part))
        return found

    @property
    def nbytes(self) -> int:
        return sum(value.nbytes for value in vars(self.rows).values() if value is not None)
