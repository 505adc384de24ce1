"""n-step returns from the replay buffer: links follow each slot, stop at episode ends, at
overwritten rows and at transitions nothing followed yet."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from mdrlbt.rl.buffers import ReplayBuffer
from mdrlbt.rl.normalizers import IdentityNormalizer
from mdrlbt.rl.off_policy import SampledBatch
from mdrlbt.rl.transitions import ActionSpace, Transitions

SPACE = ActionSpace(True, 2)


def batch(slots, obs, rewards, steps=None, terminated=None, truncated=None) -> Transitions:  # noqa: ANN001
    n = len(slots)
    return Transitions(
        slots=np.array(slots),
        obs=np.array(obs, dtype=np.float32).reshape(n, 1),
        actions=np.zeros(n, dtype=np.int64),
        rewards=np.array(rewards, dtype=np.float32),
        steps=np.array(steps or [1] * n, dtype=np.float32),
        terminated=np.array(terminated or [False] * n),
        truncated=np.array(truncated or [False] * n),
        next_obs=np.array(obs, dtype=np.float32).reshape(n, 1) + 1,
    )


def learner(buffer: ReplayBuffer, n: int, gamma: float = 0.5) -> SimpleNamespace:
    return SimpleNamespace(
        buffer=buffer,
        normalizer=IdentityNormalizer(1),
        gamma=gamma,
        hp=SimpleNamespace(n_step_return=n),
    )


def two_slots() -> ReplayBuffer:
    """Slot 0: obs 0, 1, 2 then its episode ends (terminated); slot 1: obs 10, 11, 12."""
    buffer = ReplayBuffer(16, 1, SPACE)
    buffer.add(batch([0, 1], [0, 10], [1.0, 10.0]))
    buffer.add(batch([1, 0], [11, 1], [20.0, 2.0], steps=[2, 1]))
    buffer.add(batch([0, 1], [2, 12], [4.0, 40.0], terminated=[True, False]))
    buffer.add(batch([0], [100], [8.0]))  # slot 0's next episode
    return buffer


def test_three_step_returns_follow_each_slot_and_stop_at_its_episode_end() -> None:
    sample = SampledBatch(learner(two_slots(), 3), np.array([0, 1, 3, 4, 6]))
    # slot 0 from obs 0: 1 + .5*2 + .25*4 = 3, terminated after obs 2 (row 4)
    # slot 1 from obs 10: 10 + .5*20 + .5**3*40 = 25, next obs 13, still running
    # slot 0 from obs 1: 2 + .5*4 = 4; row 4 (obs 2): 4; row 6 (obs 100): 8, nothing followed
    assert sample.rewards.tolist() == [3.0, 25.0, 4.0, 4.0, 8.0]
    assert sample.discounts.tolist() == [0.125, 0.0625, 0.25, 0.5, 0.5]
    assert sample.not_terminated.tolist() == [0.0, 1.0, 0.0, 0.0, 1.0]
    assert sample.next_obs.flatten().tolist() == [3.0, 13.0, 3.0, 3.0, 101.0]
    assert sample.step_next_obs.flatten().tolist() == [1.0, 11.0, 2.0, 3.0, 101.0]


def test_one_step_is_the_plain_transition() -> None:
    sample = SampledBatch(learner(two_slots(), 1), np.array([0, 1]))
    assert sample.rewards.tolist() == [1.0, 10.0]
    assert sample.discounts.tolist() == [0.5, 0.5]
    assert sample.next_obs.flatten().tolist() == [1.0, 11.0]


def test_a_truncated_transition_ends_the_chain_and_bootstraps() -> None:
    buffer = ReplayBuffer(8, 1, SPACE)
    buffer.add(batch([0], [0], [1.0], truncated=[True]))
    buffer.add(batch([0], [5], [2.0]))
    sample = SampledBatch(learner(buffer, 3), np.array([0]))
    assert (sample.rewards.tolist(), sample.not_terminated.tolist()) == ([1.0], [1.0])


def test_an_overwritten_row_is_not_followed() -> None:
    buffer = ReplayBuffer(3, 1, SPACE)
    buffer.add(batch([0], [0], [1.0]))
    buffer.add(batch([0], [1], [2.0]))
    buffer.add(batch([1], [7], [0.0]))
    buffer.add(batch([2], [9], [0.0]))  # writes over row 0 (slot 0's obs 0)
    buffer.add(batch([3], [9], [0.0]))  # writes over row 1, which row 0 linked to
    assert buffer.next_rows(np.array([0, 1, 2])).tolist() == [-1, -1, -1]
    assert buffer.added == 5


def test_stamps_count_every_transition_and_links_name_the_slot_s_next() -> None:
    buffer = two_slots()
    assert buffer.stamp[: buffer.size].tolist() == [0, 1, 2, 3, 4, 5, 6]
    # rows: 0 s0 obs0, 1 s1 obs10, 2 s1 obs11, 3 s0 obs1, 4 s0 obs2 (ends), 5 s1 obs12, 6 s0
    assert buffer.following[: buffer.size].tolist() == [3, 2, 5, 4, -1, -1, -1]
