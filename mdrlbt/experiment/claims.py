"""The paper's claims (``claims:`` of the table), checked on the rows' mean scores."""

from __future__ import annotations

from dataclasses import dataclass

from mdrlbt.experiment.table import Claim


@dataclass(frozen=True)
class ClaimCheck:
    claim: Claim
    holds: bool | None
    """``None``: not checked, some of its rows have no result."""
    detail: str

    @property
    def verdict(self) -> str:
        return {True: "holds", False: "does not hold", None: "not checked"}[self.holds]


def _scores(names: list[str], scores: dict[str, float]) -> str:
    return ", ".join(f"{name} {scores[name]:.2f}" for name in names)


def check_claim(claim: Claim, scores: dict[str, float]) -> ClaimCheck:
    """``scores``: mean score of every row that has a result."""
    missing = [name for name in [*claim.rows, *claim.others] if name not in scores]
    if missing:
        return ClaimCheck(claim, None, f"no result for {', '.join(missing)}")
    mine = [scores[name] for name in claim.rows]
    theirs = [scores[name] for name in claim.others]
    if claim.kind == "beats":
        holds = min(mine) > max(theirs) if theirs else True
        detail = f"{_scores(claim.rows, scores)} vs {_scores(claim.others, scores)}"
    else:
        holds = all(score > 0 for score in mine) and all(score <= 0 for score in theirs)
        named = [*claim.rows, *claim.others]
        positive = ", ".join(name for name in named if scores[name] > 0) or "none"
        detail = f"{_scores(named, scores)} (positive: {positive})"
    return ClaimCheck(claim, holds, detail)


def check_claims(claims: list[Claim], scores: dict[str, float]) -> list[ClaimCheck]:
    return [check_claim(claim, scores) for claim in claims]
