"""Action distributions as plain tensor functions (no ``torch.distributions`` in hot paths).

Masks follow ML-Agents: ``True`` marks an allowed action. A masked logit is replaced by
``MASKED_LOGIT`` so its probability underflows to exactly zero in float32 and it is never
sampled (Gumbel-max adds at most ~17 to a logit, far less than the gap).
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np
import torch

MASKED_LOGIT = -1.0e8
LOG_STD_MIN = -20.0
LOG_STD_MAX = 2.0
_HALF_LOG_2PI = 0.5 * math.log(2.0 * math.pi)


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


def mask_tensor(mask: np.ndarray | None) -> torch.Tensor | None:
    """The mask as a tensor, checked."""
    if mask is None:
        return None
    check_mask(mask)
    return torch.from_numpy(mask)


def masked_logits(logits: torch.Tensor, mask: torch.Tensor | None) -> torch.Tensor:
    if mask is None:
        return logits
    return logits.masked_fill(~mask, MASKED_LOGIT)


def gumbel_max_sample(
    logits: torch.Tensor, generator: torch.Generator, noise: ActionNoise | None = None
) -> torch.Tensor:
    """Sample one action per row: ``argmax(logits - log(-log(U)))`` (Gumbel-max trick);
    ``U`` from ``noise`` when given, else from ``generator``."""
    if noise is None:
        uniform = torch.rand(logits.shape, generator=generator)
    else:
        uniform = torch.from_numpy(noise.uniform(tuple(logits.shape)).astype(np.float32))
    uniform = uniform.clamp_(1e-12, 1.0 - 1e-7)
    return torch.argmax(logits - torch.log(-torch.log(uniform)), dim=-1)


def categorical_log_prob(log_probs_all: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
    return log_probs_all.gather(-1, actions.unsqueeze(-1)).squeeze(-1)


def categorical_entropy(log_probs_all: torch.Tensor) -> torch.Tensor:
    """Entropy per row; masked actions have probability 0 and add nothing."""
    probs = log_probs_all.exp()
    return -(probs * log_probs_all).sum(-1)


def gaussian_log_prob(
    mean: torch.Tensor, log_std: torch.Tensor, actions: torch.Tensor
) -> torch.Tensor:
    z = (actions - mean) * torch.exp(-log_std)
    return (-0.5 * z * z - log_std - _HALF_LOG_2PI).sum(-1)


def gaussian_entropy(log_std: torch.Tensor) -> torch.Tensor:
    return (log_std + 0.5 + _HALF_LOG_2PI).sum(-1)


def squashed_gaussian_sample(
    mean: torch.Tensor, log_std: torch.Tensor, generator: torch.Generator
) -> tuple[torch.Tensor, torch.Tensor]:
    """Reparameterized tanh-Gaussian sample in [-1, 1] and its log-density (Haarnoja 2018, C)."""
    log_std = log_std.clamp(LOG_STD_MIN, LOG_STD_MAX)
    noise = torch.randn(mean.shape, generator=generator)
    pre_tanh = mean + noise * log_std.exp()
    action = torch.tanh(pre_tanh)
    log_prob = (-0.5 * noise * noise - log_std - _HALF_LOG_2PI).sum(-1)
    # log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)), the numerically stable form.
    correction = 2.0 * (math.log(2.0) - pre_tanh - torch.nn.functional.softplus(-2.0 * pre_tanh))
    return action, log_prob - correction.sum(-1)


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
    return (-0.5 * z * z - log_std - np.float32(_HALF_LOG_2PI)).sum(-1)


_NUMPY_HALF_LOG_2PI = np.float32(_HALF_LOG_2PI)
_NUMPY_LOG_2 = np.float32(math.log(2.0))


def numpy_squashed_gaussian(
    mean: np.ndarray, log_std: np.ndarray, noise: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``squashed_gaussian_sample`` in numpy, given its standard normal ``noise``."""
    log_std = np.clip(log_std, LOG_STD_MIN, LOG_STD_MAX)
    pre_tanh = mean + noise * np.exp(log_std)
    log_prob = (-0.5 * noise * noise - log_std - _NUMPY_HALF_LOG_2PI).sum(-1)
    correction = 2.0 * (_NUMPY_LOG_2 - pre_tanh - np.logaddexp(0.0, -2.0 * pre_tanh))
    return np.tanh(pre_tanh), log_prob - correction.sum(-1)
