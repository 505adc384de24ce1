"""GAE(λ) with per-transition discounts γ^k, truncation bootstrap and interleaved slots."""

import numpy as np
import pytest

from mdrlbt.rl.buffers import generalized_advantages

GAMMA, LAMBD = 0.9, 0.8


def _gae(slots, rewards, values, next_values, steps, terminated, truncated, rows=None):
    count = len(slots)
    bounds = np.arange(count + 1) if rows is None else np.asarray(rows)
    return generalized_advantages(
        np.asarray(slots),
        np.asarray(rewards, dtype=np.float64),
        np.asarray(values, dtype=np.float64),
        np.asarray(next_values, dtype=np.float64),
        GAMMA ** np.asarray(steps, dtype=np.float64),
        np.asarray(terminated, dtype=bool),
        np.asarray(truncated, dtype=bool),
        LAMBD,
        bounds,
    )


# Hand computations, with d = γ^k = [0.9, 0.81, 0.9]:
#   terminated at the end: δ2 = 3 − 0.7 = 2.3; δ1 = 2 + 0.81·0.7 − 0.6 = 1.967;
#   δ0 = 1 + 0.9·0.6 − 0.5 = 1.04; A1 = δ1 + 0.81·0.8·A2; A0 = δ0 + 0.9·0.8·A1.
#   truncated at the end: δ2 = 3 + 0.9·0.8 − 0.7 = 3.02 (bootstrap from V(s'_2) = 0.8).
#   truncated in the middle: the chain is cut after t1, t1 bootstraps from V(s'_1) = 0.7.
CASES = {
    "multi-step, terminated": (
        [False, False, True],
        [False, False, False],
        [3.529328, 3.4574, 2.3],
    ),
    "multi-step, truncated at the end": (
        [False, False, False],
        [False, False, True],
        [3.8652512, 3.92396, 3.02],
    ),
    "truncated in the middle": (
        [False, False, True],
        [False, True, False],
        [1.04 + 0.72 * 1.967, 1.967, 2.3],
    ),
}


@pytest.mark.parametrize("name", list(CASES))
def test_gae_matches_hand_computation(name: str) -> None:
    terminated, truncated, expected = CASES[name]
    advantages, returns = _gae(
        [7, 7, 7],
        [1.0, 2.0, 3.0],
        [0.5, 0.6, 0.7],
        [0.6, 0.7, 0.8],
        [1, 2, 1],
        terminated,
        truncated,
    )
    np.testing.assert_allclose(advantages, expected, rtol=1e-12)
    np.testing.assert_allclose(returns, np.asarray(expected) + [0.5, 0.6, 0.7], rtol=1e-12)


def test_interleaved_slots_equal_separate_trajectories() -> None:
    # Rows: step 0 {a, b}, step 1 {b}, step 2 {a, b}; slot a's second decision spans 2 steps.
    slots = [0, 1, 1, 0, 1]
    rewards = [1.0, -1.0, 0.5, 2.0, 0.25]
    values = [0.1, 0.2, 0.3, 0.4, 0.5]
    next_values = [0.4, 0.3, 0.5, 0.9, 0.7]
    steps = [2, 1, 1, 1, 1]
    done = [False] * 5
    together, _ = _gae(slots, rewards, values, next_values, steps, done, done, rows=[0, 2, 3, 5])
    for slot in (0, 1):
        index = [i for i, owner in enumerate(slots) if owner == slot]
        alone, _ = _gae(
            [slot] * len(index),
            *([np.asarray(column)[index] for column in (rewards, values, next_values, steps)]),
            [False] * len(index),
            [False] * len(index),
        )
        np.testing.assert_allclose(together[index], alone, rtol=1e-12)
    # Slot a by hand: A1 = 2 + 0.9·0.9 − 0.4 = 2.41; A0 = 1 + 0.81·0.4 − 0.1 + 0.81·0.8·2.41.
    np.testing.assert_allclose(together[[0, 3]], [1.224 + 0.648 * 2.41, 2.41], rtol=1e-12)
