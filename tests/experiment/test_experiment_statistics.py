"""The claims' statistics: a stratified bootstrap over seeds and the paired episodes within
them, and the verdicts it gives (holds, does not hold, not resolved)."""

from __future__ import annotations

import numpy as np
import pytest

from mdrlbt.experiment.bootstrap import hierarchical_interval
from mdrlbt.experiment.claims import RowValues, check_claim
from mdrlbt.experiment.plan import episode_block
from mdrlbt.experiment.table import Claim

RNG = np.random.default_rng(0)


def test_blocks_cut_the_episodes_without_gaps() -> None:
    blocks = [episode_block(32000, k, 3) for k in range(3)]
    assert blocks == [(0, 10666), (10666, 10667), (21333, 10667)]
    assert episode_block(7, 0, 1) == (0, 7)


def test_a_constant_difference_has_no_width() -> None:
    interval = hierarchical_interval(np.full(300, 1.5), 3)
    assert (interval.estimate, interval.low, interval.high) == (1.5, 1.5, 1.5)


def test_the_seed_level_widens_the_interval() -> None:
    """Seeds whose means differ by far more than the episode noise: the interval spans the
    seeds, which resampling the episodes alone would hide."""
    noise = np.random.default_rng(1).normal(0.0, 0.1, size=3000)
    values = np.repeat([1.0, 2.0, 3.0], 1000) + noise
    both = hierarchical_interval(values, 3)
    episodes_only = hierarchical_interval(values, 1)
    assert both.estimate == pytest.approx(2.0, abs=0.01)
    assert both.low < 1.5 and both.high > 2.5
    assert episodes_only.high - episodes_only.low < 0.2 * (both.high - both.low)


def test_the_same_values_give_the_same_interval() -> None:
    values = np.random.default_rng(2).normal(size=600)
    assert hierarchical_interval(values, 3) == hierarchical_interval(values, 3)


def rows(**scores: np.ndarray) -> dict[str, dict[str, RowValues]]:
    values = {name: RowValues(s, 20.0 - s / 10, 3 if name != "script" else 1)
              for name, s in scores.items()}  # fmt: skip
    return {"greedy": values, "stochastic": values}


def verdict(kind: str, **scores: np.ndarray) -> str:
    claim = Claim(text="t", kind=kind, rows=["mine"], others=["script"])
    return check_claim(claim, rows(**scores)).verdict


BASE = RNG.normal(90.0, 5.0, size=900)
NOISE = RNG.normal(0.0, 1.0, size=900)


@pytest.mark.parametrize(("kind", "mine", "expected"), [
    ("beats", BASE + 1.0, "greedy: holds; stochastic: holds"),
    ("beats", BASE - 1.0, "greedy: does not hold; stochastic: does not hold"),
    ("beats", BASE + NOISE, "greedy: not resolved; stochastic: not resolved"),
    ("faster", BASE + 1.0, "greedy: holds; stochastic: holds"),  # more score, less time here
    ("faster", BASE - 1.0, "greedy: does not hold; stochastic: does not hold"),
])  # fmt: skip
def test_a_claim_holds_only_beyond_its_interval(kind: str, mine: np.ndarray, expected: str) -> None:
    assert verdict(kind, mine=mine, script=BASE) == expected


def test_paired_episodes_resolve_a_small_gain_hidden_by_the_placements() -> None:
    """The placements vary the scores by ±5, the gain is 0.2 on every one: paired, it shows."""
    assert verdict("beats", mine=BASE + 0.2, script=BASE) == "greedy: holds; stochastic: holds"
    shuffled = np.random.default_rng(3).permutation(
        BASE
    )  # the same scores on other placements: no pairing
    assert verdict("beats", mine=shuffled + 0.2, script=BASE).startswith("greedy: not resolved")


def test_only_positive_needs_the_others_at_or_below_zero() -> None:
    claim = Claim(text="t", kind="only_positive", rows=["mine"], others=["script"])
    rng = np.random.default_rng(4)
    below = rows(mine=BASE, script=-rng.uniform(0, 1, size=900))
    assert check_claim(claim, below).verdict == "greedy: holds; stochastic: holds"
    unclear = rows(mine=BASE, script=rng.normal(0.0, 1.0, size=900))
    assert check_claim(claim, unclear).verdict == "greedy: not resolved; stochastic: not resolved"


def test_a_claim_with_a_missing_row_is_not_checked() -> None:
    claim = Claim(text="t", kind="beats", rows=["mine"], others=["script"])
    check = check_claim(claim, rows(mine=BASE))
    assert (check.verdict, check.detail) == ("not checked", "no result for script")
