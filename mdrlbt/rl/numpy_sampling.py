"""Action distributions in numpy: what acting needs without torch (``sampling`` re-exports
every name here beside its torch functions, so learners and exported brains sample alike).

Masks follow ML-Agents: ``True`` marks an allowed action. A masked logit is replaced by
``MASKED_LOGIT`` so its probability underflows to exactly zero in float32 and it is never
sampled (Gumbel-max adds at most ~17 to a logit, far less than the gap).
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np

MASKED_LOGIT = -1.0e8
LOG_STD_MIN = -20.0
LOG_STD_MAX = 2.0
HALF_LOG_2PI = 0.5 * math.log(2.0 * math.pi)


class ActionNoise(Protocol):
    """Noise for sampling one batch of actions, one row per request, when it must not come
    from the learner's own generator (a stochastic evaluation draws each row from its
    episode's stream, so an episode's actions do not depend on the other copies)."""

    def uniform(self, shape: tuple[int, ...]) -> np.ndarray:
        """Uniform draws in [0, 1), ``shape`` (rows, width)."""
        ...

    def normal(self, shape: tuple[int, ...]) -> np.ndarray:
        """Standard normal draws, ``shape`` (rows, width)."""
        ...


def check_mask(mask: np.ndarray) -> None:
    """Every row of a mask must allow at least one action."""
    allowed = mask.any(axis=1)
    if not allowed.all():
        rows = np.flatnonzero(~allowed).tolist()
        raise ValueError(f"action mask rows {rows} allow no action; each row needs one True")


def numpy_masked_log_softmax(logits: np.ndarray, mask: np.ndarray | None) -> np.ndarray:
    if mask is not None:
        logits = np.where(mask, logits, np.float32(MASKED_LOGIT))
    shifted = logits - logits.max(axis=-1, keepdims=True)
    return shifted - np.log(np.exp(shifted).sum(axis=-1, keepdims=True))


def numpy_gumbel_max(log_probs: np.ndarray, uniform: np.ndarray) -> np.ndarray:
    """Gumbel-max on numpy rows, given uniform noise of the same shape."""
    uniform = uniform.clip(1e-12, 1.0 - 1e-7)
    return np.argmax(log_probs - np.log(-np.log(uniform)), axis=-1)


def numpy_gaussian_log_prob(
    mean: np.ndarray, log_std: np.ndarray, actions: np.ndarray
) -> np.ndarray:
    z = (actions - mean) * np.exp(-log_std)
    return (-0.5 * z * z - log_std - np.float32(HALF_LOG_2PI)).sum(-1)


_NUMPY_HALF_LOG_2PI = np.float32(HALF_LOG_2PI)
_NUMPY_LOG_2 = np.float32(math.log(2.0))


def numpy_squashed_gaussian(
    mean: np.ndarray, log_std: np.ndarray, noise: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``sampling.squashed_gaussian_sample`` in numpy, given its standard normal ``noise``."""
    log_std = np.clip(log_std, LOG_STD_MIN, LOG_STD_MAX)
    pre_tanh = mean + noise * np.exp(log_std)
    log_prob = (-0.5 * noise * noise - log_std - _NUMPY_HALF_LOG_2PI).sum(-1)
    correction = 2.0 * (_NUMPY_LOG_2 - pre_tanh - np.logaddexp(0.0, -2.0 * pre_tanh))
    return np.tanh(pre_tanh), log_prob - correction.sum(-1)
