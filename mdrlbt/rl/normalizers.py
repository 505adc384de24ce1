"""Running observation normalization (Welford/Chan parallel algorithm), mergeable and savable.

Chan, Golub, LeVeque (1979), "Updating formulae and a pairwise algorithm for computing sample
variances": two summaries (count, mean, M2) merge exactly, so batches of any size update the
statistics in one numpy pass and several collectors can pool theirs.
"""

from __future__ import annotations

import numpy as np
import torch


class RunningNormalizer:
    """Per-feature running mean and variance; ``normalize`` maps to roughly zero mean, unit std."""

    def __init__(self, size: int, clip: float = 5.0, epsilon: float = 1e-8) -> None:
        self.count = 0.0
        self.mean = np.zeros(size, dtype=np.float64)
        self.m2 = np.zeros(size, dtype=np.float64)
        self.clip = clip
        self.epsilon = epsilon
        self._scale = np.ones(size, dtype=np.float32)
        self._shift = np.zeros(size, dtype=np.float32)

    @property
    def var(self) -> np.ndarray:
        return self.m2 / self.count if self.count > 0 else np.ones_like(self.m2)

    def update(self, batch: np.ndarray) -> None:
        """Add a batch of rows ``[B, size]``."""
        batch = np.asarray(batch, dtype=np.float64).reshape(-1, self.mean.shape[0])
        if batch.shape[0] == 0:
            return
        self.merge(float(batch.shape[0]), batch.mean(axis=0), batch.var(axis=0) * batch.shape[0])

    def merge(self, count: float, mean: np.ndarray, m2: np.ndarray) -> None:
        """Merge another summary (count, mean, sum of squared deviations)."""
        if count <= 0:
            return
        total = self.count + count
        delta = mean - self.mean
        self.mean = self.mean + delta * (count / total)
        self.m2 = self.m2 + m2 + delta**2 * (self.count * count / total)
        self.count = total
        self._shift = self.mean.astype(np.float32)
        self._scale = (1.0 / np.sqrt(self.var + self.epsilon)).astype(np.float32)

    @property
    def shift(self) -> np.ndarray:
        """What ``normalize`` subtracts (float32, the mean)."""
        return self._shift

    @property
    def scale(self) -> np.ndarray:
        """What ``normalize`` multiplies by after (float32, ``1 / sqrt(var + epsilon)``)."""
        return self._scale

    def merge_from(self, other: RunningNormalizer) -> None:
        self.merge(other.count, other.mean, other.m2)

    def normalize(self, batch: np.ndarray) -> np.ndarray:
        out = (np.asarray(batch, dtype=np.float32) - self._shift) * self._scale
        return np.clip(out, -self.clip, self.clip, out=out)

    def state_dict(self) -> dict[str, torch.Tensor]:
        return {
            "count": torch.tensor(self.count, dtype=torch.float64),
            "mean": torch.from_numpy(self.mean.copy()),
            "m2": torch.from_numpy(self.m2.copy()),
        }

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        mean = state["mean"].numpy().astype(np.float64)
        if mean.shape != self.mean.shape:
            raise ValueError(
                f"normalizer has {mean.shape[0]} features, this brain expects {self.mean.shape[0]}"
            )
        self.count = 0.0
        self.mean = np.zeros_like(mean)
        self.m2 = np.zeros_like(mean)
        self.merge(float(state["count"]), mean, state["m2"].numpy().astype(np.float64))


class IdentityNormalizer(RunningNormalizer):
    """Used when ``network_settings.normalize`` is off: keeps the interface, changes nothing."""

    def update(self, batch: np.ndarray) -> None:
        return

    def normalize(self, batch: np.ndarray) -> np.ndarray:
        return np.asarray(batch, dtype=np.float32)


class RunningScalarStd:
    """Running std of a scalar stream (RND's intrinsic reward scale, Burda et al. 2018)."""

    def __init__(self) -> None:
        self.stats = RunningNormalizer(1)

    def update(self, values: np.ndarray) -> None:
        self.stats.update(np.asarray(values).reshape(-1, 1))

    @property
    def std(self) -> float:
        return float(np.sqrt(self.stats.var[0] + 1e-8))
