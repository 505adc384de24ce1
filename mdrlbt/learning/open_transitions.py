"""The open transition of every slot of one brain, with the rewards it gathers.

A slot (one learning node in one copy) has at most one open transition: the observation,
action, log-probability and mask of its last decision, the control step it was made in, and
the reward and control steps accumulated since (an SMDP transition: the learner discounts it
by ``gamma**steps``). The brain starts transitions when it decides and closes them when the
next decision or the end of the node's option comes; its staged batch
(``closed_transitions``) copies what it closes. ``returns`` are the rewards of an option's
closed transitions summed until the option ends, for the mean return a run logs.
"""

from __future__ import annotations

import numpy as np

from mdrlbt.rl.transitions import ActionSpace


class OpenTransitions:
    def __init__(self, slots: int, obs_size: int, space: ActionSpace) -> None:
        action_shape = (slots,) if space.discrete else (slots, space.size)
        self.open = np.zeros(slots, dtype=bool)
        self.obs = np.zeros((slots, obs_size), dtype=np.float32)
        self.actions = np.zeros(action_shape, dtype=np.int64 if space.discrete else np.float32)
        self.log_probs = np.zeros(slots, dtype=np.float32)
        self.masks = np.ones((slots, space.size), dtype=bool)
        self.rewards = np.zeros(slots, dtype=np.float64)
        self.steps = np.zeros(slots, dtype=np.int64)
        """Control steps each open transition has lasted."""
        self.decided_at = np.zeros(slots, dtype=np.int64)
        """The control step (``RequestQueue.tick``) of each slot's last decision."""
        self.returns = np.zeros(slots, dtype=np.float64)
        self._returns_sum = 0.0
        self._returns_count = 0

    def start(
        self,
        slots: np.ndarray,
        obs: np.ndarray,
        actions: np.ndarray,
        log_probs: np.ndarray,
        masks: np.ndarray | None,
        tick: int,
    ) -> None:
        """Open transitions of ``slots`` from these decisions, made in control step ``tick``."""
        self.open[slots] = True
        self.obs[slots] = obs
        self.actions[slots] = actions
        self.log_probs[slots] = log_probs
        if masks is not None:
            self.masks[slots] = masks
        self.rewards[slots] = 0.0
        self.steps[slots] = 0
        self.decided_at[slots] = tick

    def close(self, slots: np.ndarray) -> None:
        self.open[slots] = False
        self.returns[slots] += self.rewards[slots]

    def add_reward(self, slot: int, value: float) -> None:
        self.rewards[slot] += value

    def pass_step(self) -> None:
        """One control step passed: every open transition lasted one step more."""
        self.steps += self.open

    def add_step_rewards(self, rewards: np.ndarray) -> np.ndarray:
        """Add ``rewards`` (one per slot, changed in place) to the open transitions; a slot
        without one gets nothing. Returns what was added."""
        rewards *= self.open
        self.rewards += rewards
        return rewards

    def end_option(self, slot: int) -> None:
        """The slot's option is over: its return counts towards the mean."""
        self._returns_sum += float(self.returns[slot])
        self._returns_count += 1
        self.returns[slot] = 0.0

    def take_mean_return(self) -> float | None:
        """Mean return of the options that ended since the last call."""
        if self._returns_count == 0:
            return None
        mean = self._returns_sum / self._returns_count
        self._returns_sum, self._returns_count = 0.0, 0
        return mean
