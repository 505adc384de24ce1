"""Hints from the diagnostics: when a brain has not improved after a share of the budget, say
which diagnostic looks wrong and which setting usually helps.

``HintWatch`` reads the metrics rows as ``train`` writes them. When the run passes each share
of its budget in ``SHARES`` it asks, per learning brain, whether the episodes' score and the
brain's reward have moved (``has_moved``: a rising trend through the rows so far, beyond 10 %
and beyond its noise). A brain where neither moved (and at
least one could be judged) gets one line per rule in ``RULES`` that fires on the means of the
last third of its diagnostics' values. Each rule is a small function with its message.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

SHARES = (0.25, 0.5)
"""Shares of the run's budget at which stalled brains get hints."""
RELATIVE_MOVE = 0.1
MIN_VALUES = 4
TREND_T = 2.0
"""A series moved when its late mean beats its early mean by this share of their size."""
NEAR_UNIFORM = 0.9
NEAR_ZERO_EXPLAINED = 0.2
KL_FAR_ABOVE = 0.05
"""2.5 times 0.02, the approx-KL a PPO update usually stays below (SB3's target_kl range)."""
ALL_TIMED_OUT = 0.95


@dataclass(frozen=True)
class Diagnosis:
    """What the rules look at: a brain's algorithm, whether it normalizes its observations,
    its diagnostics' recent means (absent or NaN when not reported) and the share of recent
    episodes that ran out of time."""

    algorithm: str
    values: Mapping[str, float]
    timeout_rate: float = math.nan
    normalize: bool = False

    def get(self, name: str) -> float:
        return self.values.get(name, math.nan)


def entropy_near_uniform(diagnosis: Diagnosis) -> str | None:
    fraction = diagnosis.get("entropy_fraction")
    if not fraction >= NEAR_UNIFORM:
        return None
    setting = "beta (the entropy bonus)" if diagnosis.algorithm == "ppo" else "target_entropy_scale"
    return (
        f"its policy entropy is {fraction:.2f} of uniform: it still acts almost at random; "
        f"lower {setting}, or train more steps"
    )


def critic_explains_nothing(diagnosis: Diagnosis) -> str | None:
    explained = diagnosis.get("explained_variance")
    if not explained < NEAR_ZERO_EXPLAINED:
        return None
    normalize = "" if diagnosis.normalize else "set network_settings.normalize: true, "
    return (
        f"its explained variance is {explained:.2f}: the critic predicts the returns no better "
        f"than their mean; {normalize}raise num_epoch, or change learning_rate"
    )


def policy_moves_too_far(diagnosis: Diagnosis) -> str | None:
    kl = diagnosis.get("approx_kl")
    if not kl > KL_FAR_ABOVE:
        return None
    return (
        f"its approx-KL is {kl:.3f} per update, far above 0.02: each update moves the policy "
        "too far; lower learning_rate"
    )


def episodes_time_out(diagnosis: Diagnosis) -> str | None:
    rate = diagnosis.timeout_rate
    if not rate >= ALL_TIMED_OUT:
        return None
    return (
        f"{rate:.0%} of the episodes ended at the time limit: nothing in the reward makes "
        "finishing worth it; raise success_reward, or set a step_penalty so that time costs"
    )


Rule = Callable[[Diagnosis], "str | None"]
RULES: tuple[Rule, ...] = (
    entropy_near_uniform,
    critic_explains_nothing,
    policy_moves_too_far,
    episodes_time_out,
)


def hints_for(diagnosis: Diagnosis) -> list[str]:
    return [message for rule in RULES if (message := rule(diagnosis)) is not None]


def has_moved(series: Sequence[float]) -> bool | None:
    """Whether the series improved: the least-squares line through its values rises, over
    their span, by more than ``RELATIVE_MOVE`` of its size, and its slope is more than
    ``TREND_T`` standard errors above 0 (so that noise around a flat line rarely counts).
    NaN values (rows without episodes) are left out; ``None`` with fewer than ``MIN_VALUES``
    values (too few to tell a trend from noise)."""
    values = np.asarray([v for v in series if math.isfinite(v)], dtype=np.float64)
    if values.size < MIN_VALUES:
        return None
    x = np.arange(values.size, dtype=np.float64) - (values.size - 1) / 2.0
    slope = float((x * values).sum() / (x * x).sum())
    mean = float(values.mean())
    rise = slope * (values.size - 1)
    first, last = mean - rise / 2.0, mean + rise / 2.0
    if rise <= RELATIVE_MOVE * max(abs(first), abs(last)):
        return False
    residuals = values - (mean + slope * x)
    error = math.sqrt(float((residuals**2).sum()) / (values.size - 2) / float((x * x).sum()))
    return slope > TREND_T * error


@dataclass(frozen=True)
class BrainColumns:
    """One brain as the metrics rows name it."""

    name: str
    algorithm: str
    diagnostics: tuple[str, ...]
    normalize: bool = False


class HintWatch:
    """Collects the rows of a run and returns the hints due at each share of ``budget``.
    A resumed run passes its ``start_steps`` (shares passed by then are not given again) and
    its earlier rows as ``history``."""

    def __init__(
        self,
        brains: Sequence[BrainColumns],
        budget: int,
        start_steps: int = 0,
        history: Sequence[Mapping[str, float]] = (),
    ) -> None:
        self.brains = list(brains)
        self.budget = budget
        self.rows: list[Mapping[str, float]] = list(history)
        self.pending = [share for share in SHARES if share * budget > start_steps]

    def observe(self, row: Mapping[str, float]) -> list[str]:
        self.rows.append(row)
        due = [share for share in self.pending if row["steps"] >= share * self.budget]
        if not due:
            return []
        self.pending = [share for share in self.pending if share not in due]
        share = due[-1]
        return [
            f"hint: brain '{brain.name}' has not improved after {share:.0%} of the budget "
            f"({int(row['steps'])} steps): {message}"
            for brain in self.brains
            for message in self._stalled_hints(brain)
        ]

    def _stalled_hints(self, brain: BrainColumns) -> list[str]:
        if not any(row.get(f"updates_{brain.name}", 0) for row in self.rows[-1:]):
            return []  # frozen, or not updated yet: nothing to judge
        moved = (
            has_moved([row.get("score_mean", math.nan) for row in self.rows]),
            has_moved([row.get(f"reward_{brain.name}", math.nan) for row in self.rows]),
        )
        if True in moved or moved == (None, None):
            return []
        values = {
            name: _recent_mean([row.get(f"{name}_{brain.name}", math.nan) for row in self.rows])
            for name in brain.diagnostics
        }
        timeouts = _recent_mean([row.get("timeout_rate", math.nan) for row in self.rows])
        return hints_for(Diagnosis(brain.algorithm, values, timeouts, brain.normalize))


def _recent_mean(series: Sequence[float]) -> float:
    """Mean of the last third of the values a series has (rows without updates or episodes
    have none); NaN when it has none."""
    finite = [v for v in series if math.isfinite(v)]
    return float(np.mean(finite[-max(1, len(finite) // 3) :])) if finite else math.nan
