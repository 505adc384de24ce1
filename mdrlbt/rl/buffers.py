"""Preallocated numpy buffers: on-policy rollouts (with slot-wise GAE) and a replay buffer."""

from __future__ import annotations

import numpy as np

from mdrlbt.rl.transitions import ActionSpace, Transitions


class TransitionStore:
    """Fixed-capacity columns of transitions; appends copy a whole batch with numpy at once."""

    def __init__(self, capacity: int, obs_size: int, space: ActionSpace) -> None:
        self.capacity = capacity
        self.space = space
        action_shape = (capacity,) if space.discrete else (capacity, space.size)
        self.obs = np.zeros((capacity, obs_size), dtype=np.float32)
        self.next_obs = np.zeros((capacity, obs_size), dtype=np.float32)
        self.actions = np.zeros(action_shape, dtype=np.int64 if space.discrete else np.float32)
        self.rewards = np.zeros(capacity, dtype=np.float32)
        self.steps = np.ones(capacity, dtype=np.float32)
        self.terminated = np.zeros(capacity, dtype=bool)
        self.truncated = np.zeros(capacity, dtype=bool)
        self.slots = np.zeros(capacity, dtype=np.int64)
        self.log_probs = np.zeros(capacity, dtype=np.float32)
        self.masks = np.ones((capacity, space.size), dtype=bool) if space.discrete else None
        self.next_masks = np.ones((capacity, space.size), dtype=bool) if space.discrete else None

    def write(self, index: np.ndarray | slice, batch: Transitions) -> None:
        self.obs[index] = batch.obs
        self.next_obs[index] = batch.next_obs
        self.actions[index] = batch.actions
        self.rewards[index] = batch.rewards
        self.steps[index] = batch.steps
        self.terminated[index] = batch.terminated
        self.truncated[index] = batch.truncated
        self.slots[index] = batch.slots
        if batch.log_probs is not None:
            self.log_probs[index] = batch.log_probs
        if self.masks is not None and self.next_masks is not None:
            self.masks[index] = True if batch.masks is None else batch.masks
            self.next_masks[index] = True if batch.next_masks is None else batch.next_masks


class RolloutBuffer(TransitionStore):
    """On-policy transitions in arrival order; ``rows`` remembers which came together.

    Capacity is ``buffer_size`` plus one batch of slack so the last batch is kept whole.
    """

    def __init__(self, buffer_size: int, max_batch: int, obs_size: int, space: ActionSpace):
        super().__init__(buffer_size + max_batch, obs_size, space)
        self.buffer_size = buffer_size
        self.size = 0
        self.row_bounds: list[int] = [0]

    @property
    def full(self) -> bool:
        return self.size >= self.buffer_size

    def add(self, batch: Transitions) -> None:
        end = self.size + len(batch)
        if end > self.capacity:
            raise ValueError(
                f"rollout buffer overflow: {end} transitions > capacity {self.capacity}; "
                "call update() when full"
            )
        self.write(slice(self.size, end), batch)
        self.size = end
        self.row_bounds.append(end)

    def clear(self) -> None:
        self.size = 0
        self.row_bounds = [0]


def generalized_advantages(
    slots: np.ndarray,
    rewards: np.ndarray,
    values: np.ndarray,
    next_values: np.ndarray,
    discounts: np.ndarray,
    terminated: np.ndarray,
    truncated: np.ndarray,
    lambd: float,
    row_bounds: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """GAE(λ) (Schulman et al. 2016, eq. 16) per slot, with a discount per transition.

    For transition t of a slot, followed in that slot by t+1:
        δ_t = r_t + d_t (1 - term_t) V(s'_t) - V(s_t),    d_t = γ^k_t
        A_t = δ_t + d_t λ (1 - term_t)(1 - trunc_t) A_{t+1}
    A truncated transition (time limit) bootstraps from V(s'_t) and cuts the chain; so does the
    last transition of each slot in the buffer. λ weighs decisions, not control steps, as in
    the options framework where one decision spans k steps. Rows (``row_bounds[i]`` to
    ``row_bounds[i+1]``) are processed newest first, each with one vectorized numpy step.
    Returns (advantages, returns = advantages + values).
    """
    unique_slots, dense_slot = np.unique(slots, return_inverse=True)
    following = np.zeros(unique_slots.shape[0], dtype=np.float64)
    nonterminal = 1.0 - terminated.astype(np.float64)
    deltas = rewards + discounts * nonterminal * next_values - values
    carry = discounts * lambd * nonterminal * (1.0 - truncated.astype(np.float64))
    advantages = np.empty_like(deltas, dtype=np.float64)
    for row in range(len(row_bounds) - 2, -1, -1):
        rows = slice(int(row_bounds[row]), int(row_bounds[row + 1]))
        owner = dense_slot[rows]
        advantage = deltas[rows] + carry[rows] * following[owner]
        advantages[rows] = advantage
        following[owner] = advantage
    return advantages, advantages + values


def horizon_cuts(
    slots: np.ndarray, ended: np.ndarray, horizon: int, row_bounds: np.ndarray
) -> np.ndarray:
    """The transitions after which ML-Agents' ``time_horizon`` cuts a slot's trajectory: the
    ``horizon``-th of each segment, counted per slot from the buffer's start, an episode's
    end (``ended``) or the previous cut. GAE treats them as truncated (it bootstraps from
    V(s') and looks no further). Rows are as in ``generalized_advantages``."""
    unique_slots, dense_slot = np.unique(slots, return_inverse=True)
    length = np.zeros(unique_slots.shape[0], dtype=np.int64)
    cuts = np.zeros(slots.shape[0], dtype=bool)
    for row in range(len(row_bounds) - 1):
        rows = slice(int(row_bounds[row]), int(row_bounds[row + 1]))
        owner = dense_slot[rows]
        length[owner] += 1
        cut = length[owner] >= horizon
        cuts[rows] = cut
        length[owner[cut | ended[rows]]] = 0
    return cuts


class ReplayBuffer(TransitionStore):
    """Circular replay memory for SAC that also links each transition to the same slot's next
    one, so that a sample can be extended to an n-step return.

    ``stamp`` numbers every row by its arrival (0, 1, 2, ... over the whole run);
    ``following`` holds the stamp of the slot's next transition, or -1 when the row ended its
    slot's episode or nothing followed yet. A link is live while the row it names still holds
    that stamp (the ring has not written over it).
    """

    def __init__(self, capacity: int, obs_size: int, space: ActionSpace) -> None:
        super().__init__(capacity, obs_size, space)
        self.size = 0
        self.cursor = 0
        self.stamp = np.full(capacity, -1, dtype=np.int64)
        self.following = np.full(capacity, -1, dtype=np.int64)
        self._last_stamp = np.full(0, -1, dtype=np.int64)

    @property
    def added(self) -> int:
        return int(self.stamp[self.cursor - 1]) + 1 if self.size else 0

    def add(self, batch: Transitions) -> None:
        count = len(batch)
        index = (self.cursor + np.arange(count)) % self.capacity
        stamps = self.added + np.arange(count, dtype=np.int64)
        self.write(index, batch)
        self.stamp[index] = stamps
        self.following[index] = -1
        self._link(batch, stamps)
        self.cursor = int((self.cursor + count) % self.capacity)
        self.size = min(self.size + count, self.capacity)

    def _link(self, batch: Transitions, stamps: np.ndarray) -> None:
        slots = np.asarray(batch.slots, dtype=np.int64)
        if slots.size and slots.max() >= self._last_stamp.shape[0]:
            grown = np.full(int(slots.max()) + 1, -1, dtype=np.int64)
            grown[: self._last_stamp.shape[0]] = self._last_stamp
            self._last_stamp = grown
        previous = self._last_stamp[slots]
        linked = previous >= 0
        rows = previous[linked] % self.capacity
        live = self.stamp[rows] == previous[linked]
        self.following[rows[live]] = stamps[linked][live]
        ended = np.asarray(batch.terminated) | np.asarray(batch.truncated)
        self._last_stamp[slots] = np.where(ended, -1, stamps)

    def next_rows(self, rows: np.ndarray) -> np.ndarray:
        """The row of each row's following transition, or -1 where none is live."""
        following = self.following[rows]
        candidate = following % self.capacity
        live = (following >= 0) & (self.stamp[candidate] == following)
        return np.where(live, candidate, -1)

    def sample_indices(self, rng: np.random.Generator, batch_size: int) -> np.ndarray:
        return rng.integers(0, self.size, size=batch_size)
