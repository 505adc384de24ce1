"""95 % intervals for a table's means and paired differences: a stratified (hierarchical)
bootstrap over training seeds and, within each seed, over its evaluation episodes.

The design. The N evaluation episodes 0..N-1 are the same placements for every row (one
evaluation seed). A row with S seeds cuts them into S blocks (``plan.episode_block``): seed
number k plays block k. A row that trains nothing plays all N. So for two rows A and B, block
k holds, episode by episode, A's and B's results on identical placements: ``d = x_A - x_B``
per episode. A block with its seed(s) is one *unit*: one independent draw of the training
randomness (A's seed k and B's seed k are independent runs) together with its own set of
placements.

The estimate is the mean over units of the unit's mean (for one row: the mean over seeds of
each seed's mean). One bootstrap replicate draws K units with replacement (the seed level:
how much the result would change with other training seeds) and, inside each unit drawn,
its episodes with replacement (the placement level), the same episodes for A and B (paired);
the replicate is the mean over the drawn units of their resampled means. The interval is the
2.5 % and 97.5 % percentiles of ``REPLICATES`` replicates, with a fixed bootstrap seed, so a
verdict never changes between two runs of the same results. This is the stratified bootstrap
that rliable (Agarwal et al., 2021) uses for few-run deep RL results, applied to seeds and
episodes; with K = 1 (two rows that each have one seed) only the episode level remains.

With 3 seeds the seed level has few distinct resamples; the interval is then a lower bound
of the true uncertainty rather than a guarantee, which is one more reason a claim counts only
when its whole interval is on one side of zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from mdrlbt.experiment.plan import episode_block

REPLICATES = 2000
BOOTSTRAP_SEED = 20210801
"""Fixed: the same results always give the same intervals (rliable's paper date)."""
CHUNK = 64
"""Replicates computed at once (bounds memory: CHUNK x block episodes indices)."""


@dataclass(frozen=True)
class Interval:
    estimate: float
    low: float
    high: float

    @property
    def above_zero(self) -> bool:
        return self.low > 0.0

    @property
    def below_zero(self) -> bool:
        return self.high < 0.0


def unit_means(values: npt.NDArray[np.float64], units: int) -> npt.NDArray[np.float64]:
    """The mean of each of the ``units`` blocks of ``values``."""
    bounds = [episode_block(len(values), k, units) for k in range(units)]
    return np.array([values[first : first + count].mean() for first, count in bounds])


def hierarchical_interval(
    values: npt.ArrayLike,
    units: int,
    replicates: int = REPLICATES,
    seed: int = BOOTSTRAP_SEED,
) -> Interval:
    """The estimate and 95 % percentile interval of the mean of ``values`` (per episode, in
    episode order; a paired difference or one row's values) cut into ``units`` blocks."""
    data = np.asarray(values, dtype=np.float64)
    if units < 1 or len(data) < units:
        raise ValueError(f"{len(data)} values cannot form {units} blocks")
    bounds = [episode_block(len(data), k, units) for k in range(units)]
    blocks = [data[first : first + count] for first, count in bounds]
    estimate = float(np.mean([block.mean() for block in blocks]))
    rng = np.random.default_rng(seed)
    drawn_units = rng.integers(0, units, size=(replicates, units))
    means = np.empty((replicates, units))
    for k, block in enumerate(blocks):
        slots = np.argwhere(drawn_units == k)  # (replicate, position) pairs that drew unit k
        for start in range(0, len(slots), CHUNK):
            part = slots[start : start + CHUNK]
            picks = rng.integers(0, len(block), size=(len(part), len(block)))
            means[part[:, 0], part[:, 1]] = block[picks].mean(axis=1)
    replicate = means.mean(axis=1)
    low, high = np.percentile(replicate, [2.5, 97.5])
    return Interval(estimate, float(low), float(high))
