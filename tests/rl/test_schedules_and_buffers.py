"""ML-Agents' linear decay, and the rollout buffer's overflow message."""

import re

import numpy as np
import pytest

from mdrlbt.rl.buffers import ReplayBuffer, RolloutBuffer
from mdrlbt.rl.schedules import Decayed
from mdrlbt.rl.transitions import ActionSpace, Transitions


@pytest.mark.parametrize(
    ("schedule", "step", "expected"),
    [
        ("linear", 0, 0.2),
        ("linear", 500, 0.15),
        ("linear", 1000, 0.1),
        ("linear", 5000, 0.1),
        ("constant", 5000, 0.2),
    ],
)
def test_decayed_values(schedule: str, step: int, expected: float) -> None:
    assert Decayed(schedule, 0.2, 0.1, 1000).at(step) == pytest.approx(expected, abs=1e-15)


def _batch(size: int, start: int = 0) -> Transitions:
    values = np.arange(start, start + size, dtype=np.float32)
    return Transitions(
        slots=np.arange(size),
        obs=values[:, None],
        actions=np.zeros(size, dtype=np.int64),
        rewards=values,
        steps=np.ones(size, dtype=np.float32),
        terminated=np.zeros(size, dtype=bool),
        truncated=np.zeros(size, dtype=bool),
        next_obs=values[:, None],
    )


def test_rollout_buffer_overflow_is_reported() -> None:
    buffer = RolloutBuffer(4, 2, 1, ActionSpace(discrete=True, size=2))
    buffer.add(_batch(2))
    buffer.add(_batch(2))
    message = "rollout buffer overflow: 7 transitions > capacity 6; call update() when full"
    with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
        buffer.add(_batch(3))


def test_replay_buffer_wraps_around() -> None:
    buffer = ReplayBuffer(5, 1, ActionSpace(discrete=True, size=2))
    buffer.add(_batch(3, start=0))
    buffer.add(_batch(3, start=3))
    assert (buffer.size, buffer.cursor) == (5, 1)
    np.testing.assert_array_equal(buffer.rewards, [5, 1, 2, 3, 4])
