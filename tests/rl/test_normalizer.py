"""Welford/Chan running statistics: batched, merged and restored statistics agree exactly."""

import numpy as np
import pytest

from mdrlbt.rl.normalizers import RunningNormalizer


@pytest.mark.parametrize("split", [1, 7, 50])
def test_batched_and_merged_statistics_equal_numpy(split: int) -> None:
    data = np.random.default_rng(0).normal(3.0, 2.0, size=(100, 3))
    whole, left, right = RunningNormalizer(3), RunningNormalizer(3), RunningNormalizer(3)
    for start in range(0, 100, split):
        whole.update(data[start : start + split])
    left.update(data[:37])
    right.update(data[37:])
    left.merge_from(right)
    for stats in (whole, left):
        np.testing.assert_allclose(stats.mean, data.mean(0), rtol=1e-12)
        np.testing.assert_allclose(stats.var, data.var(0), rtol=1e-10)


def test_state_dict_round_trip_normalizes_identically() -> None:
    data = np.random.default_rng(1).normal(size=(20, 2)).astype(np.float32)
    source, restored = RunningNormalizer(2), RunningNormalizer(2)
    source.update(data)
    restored.load_state_dict(source.state_dict())
    np.testing.assert_array_equal(restored.normalize(data), source.normalize(data))


def test_size_mismatch_is_reported() -> None:
    with pytest.raises(ValueError, match=r"^normalizer has 2 features, this brain expects 3$"):
        RunningNormalizer(3).load_state_dict(RunningNormalizer(2).state_dict())
