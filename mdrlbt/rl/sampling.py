"""Action distributions as plain tensor functions (no ``torch.distributions`` in hot paths).

Masks follow ML-Agents: ``True`` marks an allowed action. A masked logit is replaced by
``MASKED_LOGIT`` so its probability underflows to exactly zero in float32 and it is never
sampled (Gumbel-max adds at most ~17 to a logit, far less than the gap). The numpy forms
(and the constants, ``ActionNoise``, ``check_mask``) live in ``numpy_sampling``, which
imports no torch, and are re-exported here.
"""

from __future__ import annotations

import math

import numpy as np
import torch

from mdrlbt.rl.numpy_sampling import (  # noqa: F401  (re-exported: one home, two imports)
    HALF_LOG_2PI,
    LOG_STD_MAX,
    LOG_STD_MIN,
    MASKED_LOGIT,
    ActionNoise,
    check_mask,
    numpy_gaussian_log_prob,
    numpy_gumbel_max,
    numpy_masked_log_softmax,
    numpy_squashed_gaussian,
)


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
    return (-0.5 * z * z - log_std - HALF_LOG_2PI).sum(-1)


def gaussian_entropy(log_std: torch.Tensor) -> torch.Tensor:
    return (log_std + 0.5 + HALF_LOG_2PI).sum(-1)


def squashed_gaussian_sample(
    mean: torch.Tensor, log_std: torch.Tensor, generator: torch.Generator
) -> tuple[torch.Tensor, torch.Tensor]:
    """Reparameterized tanh-Gaussian sample in [-1, 1] and its log-density (Haarnoja 2018, C)."""
    log_std = log_std.clamp(LOG_STD_MIN, LOG_STD_MAX)
    noise = torch.randn(mean.shape, generator=generator)
    pre_tanh = mean + noise * log_std.exp()
    action = torch.tanh(pre_tanh)
    log_prob = (-0.5 * noise * noise - log_std - HALF_LOG_2PI).sum(-1)
    # log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)), the numerically stable form.
    correction = 2.0 * (math.log(2.0) - pre_tanh - torch.nn.functional.softplus(-2.0 * pre_tanh))
    return action, log_prob - correction.sum(-1)
