"""A learner's acting function as plain arrays: what an exported brain computes.

Every learner answers ``inference_policy()`` with one ``InferencePolicy``: the observation
normalization it applies (``RunningNormalizer.normalize``: ``(x - shift) * scale``, clipped
to ±``clip``), its policy network as dense layers (``x @ weight + bias``, the activation
between them, none after the last), and the head that turns the last layer's output into
actions:

- ``categorical`` (PPO and discrete SAC): the output is one logit per action; a masked
  action's logit becomes ``MASKED_LOGIT``; greedy is the largest logit;
- ``gaussian`` (PPO, continuous): the output is the mean, ``log_std`` a learned vector;
  greedy is the mean, a sample ``mean + ε exp(log_std)``, clipped to [-1, 1] on the way to
  the world (``ActionSpace.to_env``);
- ``squashed_gaussian`` (SAC, continuous): the output is ``[mean | log_std]``, ``log_std``
  clipped to [``LOG_STD_MIN``, ``LOG_STD_MAX``]; greedy is ``tanh(mean)``, a sample
  ``tanh(mean + ε exp(log_std))``.

The arrays are copies: an export does not change when the learner trains on. This module
imports no torch (``Head`` names an exported brain's head where torch is not installed).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from mdrlbt.rl.networks import NumpyMLP
    from mdrlbt.rl.normalizers import RunningNormalizer


class Head(StrEnum):
    CATEGORICAL = "categorical"
    GAUSSIAN = "gaussian"
    SQUASHED_GAUSSIAN = "squashed_gaussian"


@dataclass(frozen=True)
class Normalization:
    shift: np.ndarray
    """float32, one per observation feature (the running mean)."""
    scale: np.ndarray
    """float32, ``1 / sqrt(var + epsilon)``."""
    clip: float
    epsilon: float


@dataclass(frozen=True)
class InferencePolicy:
    obs_size: int
    action_size: int
    head: Head
    layers: tuple[tuple[np.ndarray, np.ndarray], ...]
    """``(weight [in, out], bias [out])`` float32, first layer first; the last one's output
    is the head's input (``action_size`` wide, twice that for ``squashed_gaussian``)."""
    activation: str
    """``relu`` or ``tanh``, between the layers."""
    normalization: Normalization | None
    log_std: np.ndarray | None = None
    """The ``gaussian`` head's state-independent log standard deviation."""

    @property
    def discrete(self) -> bool:
        return self.head is Head.CATEGORICAL


def dense_layers(
    layers: list[tuple[np.ndarray, np.ndarray]], out_size: int
) -> tuple[tuple[np.ndarray, np.ndarray], ...]:
    """Copies of ``NumpyMLP`` layers, the last one cut to ``out_size`` outputs (PPO's policy
    member is padded to the value member's width)."""
    copied = [(np.array(w, dtype=np.float32), np.array(b, dtype=np.float32)) for w, b in layers]
    last_weight, last_bias = copied[-1]
    copied[-1] = (last_weight[:, :out_size].copy(), last_bias[:out_size].copy())
    return tuple(copied)


def normalization_of(normalizer: RunningNormalizer) -> Normalization | None:
    """The normalization ``normalizer`` applies; None for the identity."""
    from mdrlbt.rl.normalizers import IdentityNormalizer

    if isinstance(normalizer, IdentityNormalizer):
        return None
    return Normalization(
        normalizer.shift.copy(), normalizer.scale.copy(), normalizer.clip, normalizer.epsilon
    )


def policy_of(
    learner: Any, head: Head, body: NumpyMLP, log_std: np.ndarray | None = None
) -> InferencePolicy:
    """The ``InferencePolicy`` of a learner (its ``obs_size``, ``space`` and ``normalizer``)
    that acts through ``body``, whose output the head reads (twice the action size wide for
    ``squashed_gaussian``)."""
    size = learner.space.size
    width = 2 * size if head is Head.SQUASHED_GAUSSIAN else size
    return InferencePolicy(
        learner.obs_size,
        size,
        head,
        dense_layers(body.layers, width),
        "relu" if body.relu else "tanh",
        normalization_of(learner.normalizer),
        None if log_std is None else np.array(log_std, dtype=np.float32),
    )
