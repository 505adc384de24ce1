"""The paper's claims (``claims:`` of the table), checked greedy and stochastic on the rows'
paired episodes, each difference with its 95 % interval (``bootstrap``).

A claim *holds* only when every difference it makes is above zero beyond its interval; it
*does not hold* when one of them is below zero beyond its interval; otherwise it is *not
resolved* (the results cannot tell). ``beats`` compares scores (row minus other), ``faster``
times (other minus row: positive when the row is faster), ``only_positive`` each row's own
mean score against zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mdrlbt.experiment.bootstrap import Interval, hierarchical_interval
from mdrlbt.experiment.table import Claim

MODES = ("greedy", "stochastic")


@dataclass(frozen=True)
class RowValues:
    """One row's per-episode results in one mode, episodes 0..N-1 in order, and its number of
    seeds (seed number k played block k)."""

    scores: np.ndarray
    times: np.ndarray
    seeds: int


@dataclass(frozen=True)
class Comparison:
    row: str
    other: str | None
    """``None``: the row's own mean against zero."""
    metric: str
    interval: Interval

    def text(self) -> str:
        i = self.interval
        unit = " s" if self.metric == "time" else ""
        what = {"score": "score", "time": "time saved"}[self.metric]
        name = self.row if self.other is None else f"{self.row} vs {self.other}"
        return f"{name}: {what} {i.estimate:+.2f}{unit} [{i.low:+.2f}, {i.high:+.2f}]"


@dataclass(frozen=True)
class ModeCheck:
    mode: str
    holds: bool | None
    """``None``: not resolved."""
    comparisons: list[Comparison]

    @property
    def verdict(self) -> str:
        return {True: "holds", False: "does not hold", None: "not resolved"}[self.holds]


@dataclass(frozen=True)
class ClaimCheck:
    claim: Claim
    missing: list[str]
    """Rows without a complete result (every seed): the claim is not checked."""
    modes: dict[str, ModeCheck]

    @property
    def verdict(self) -> str:
        if self.missing:
            return "not checked"
        return "; ".join(f"{mode}: {check.verdict}" for mode, check in self.modes.items())

    @property
    def detail(self) -> str:
        if self.missing:
            return f"no result for {', '.join(self.missing)}"
        parts = []
        for mode, check in self.modes.items():
            parts.append(f"{mode}: " + ", ".join(c.text() for c in check.comparisons))
        return "; ".join(parts)


def _units(a: RowValues, b: RowValues) -> int:
    if a.seeds > 1 and b.seeds > 1 and a.seeds != b.seeds:
        raise ValueError(f"rows with {a.seeds} and {b.seeds} seeds cannot be paired")
    return max(a.seeds, b.seeds)


def compare(row: str, other: str, values: dict[str, RowValues], metric: str) -> Comparison:
    a, b = values[row], values[other]
    difference = a.scores - b.scores if metric == "score" else b.times - a.times
    return Comparison(row, other, metric, hierarchical_interval(difference, _units(a, b)))


def own_mean(row: str, values: dict[str, RowValues]) -> Comparison:
    a = values[row]
    return Comparison(row, None, "score", hierarchical_interval(a.scores, a.seeds))


def check_mode(claim: Claim, mode: str, values: dict[str, RowValues]) -> ModeCheck:
    if claim.kind == "only_positive":
        mine = [own_mean(row, values) for row in claim.rows]
        theirs = [own_mean(row, values) for row in claim.others]
        if all(c.interval.low > 0 for c in mine) and all(c.interval.high <= 0 for c in theirs):
            holds: bool | None = True
        elif any(c.interval.high <= 0 for c in mine) or any(c.interval.low > 0 for c in theirs):
            holds = False
        else:
            holds = None
        return ModeCheck(mode, holds, [*mine, *theirs])
    metric = "score" if claim.kind == "beats" else "time"
    pairs = [compare(r, o, values, metric) for r in claim.rows for o in claim.others]
    if all(c.interval.above_zero for c in pairs):
        holds = True
    elif any(c.interval.below_zero for c in pairs):
        holds = False
    else:
        holds = None
    return ModeCheck(mode, holds, pairs)


def check_claim(claim: Claim, values: dict[str, dict[str, RowValues]]) -> ClaimCheck:
    """``values``: mode -> row -> its episodes, for every row with a complete result."""
    named = list(dict.fromkeys([*claim.rows, *claim.others]))
    missing = [name for name in named if name not in values["greedy"]]
    if missing:
        return ClaimCheck(claim, missing, {})
    return ClaimCheck(claim, [], {mode: check_mode(claim, mode, values[mode]) for mode in MODES})


def check_claims(claims: list[Claim], values: dict[str, dict[str, RowValues]]) -> list[ClaimCheck]:
    return [check_claim(claim, values) for claim in claims]
