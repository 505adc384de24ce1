"""ML-Agents' decayed hyperparameters: linear from the initial value to a floor at max_steps."""

from __future__ import annotations

from dataclasses import dataclass

from mdrlbt.rl.config import Schedule

# Floors used by ML-Agents (``ModelUtils.DecayedValue`` callers in ``ppo/optimizer_torch.py``).
LEARNING_RATE_FLOOR = 1.0e-10
EPSILON_FLOOR = 0.1
BETA_FLOOR = 1.0e-5


@dataclass(frozen=True)
class Decayed:
    schedule: Schedule
    initial: float
    floor: float
    max_steps: int

    def at(self, step: int) -> float:
        if self.schedule == "constant":
            return self.initial
        remaining = max(0.0, 1.0 - step / self.max_steps)
        return (self.initial - self.floor) * remaining + self.floor
