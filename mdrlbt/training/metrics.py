"""Training metrics: rows of a CSV file and TensorBoard scalars, written every log interval."""

from __future__ import annotations

import csv
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from mdrlbt.learning.brain import Brain
from mdrlbt.learning.episodes import EpisodeResults

METRICS_FILE = "metrics.csv"


@dataclass
class EpisodeTally:
    """Episodes finished since the last log row."""

    scores: list[float] = field(default_factory=list)
    times: list[float] = field(default_factory=list)
    successes: int = 0
    total: int = 0

    def add(self, results: EpisodeResults) -> None:
        self.scores.extend(results.scores.tolist())
        self.times.extend(results.times.tolist())
        self.successes += int(results.succeeded.sum())
        self.total += len(results.copies)

    def clear(self) -> None:
        self.scores.clear()
        self.times.clear()
        self.successes = 0


class MetricsLog:
    def __init__(
        self, run_dir: Path, brains: Sequence[Brain], resume: bool, start_steps: int = 0
    ) -> None:
        self.path = run_dir / METRICS_FILE
        self.brains = list(brains)
        self.columns = [
            "steps",
            "episodes",
            "score_mean",
            "time_mean",
            "success_rate",
            "steps_per_second",
            *(f"reward_{brain.name}" for brain in self.brains),
            *(f"updates_{brain.name}" for brain in self.brains),
            *(f"steps_{brain.name}" for brain in self.brains),
        ]
        if not (resume and self.path.is_file()):
            with self.path.open("w", newline="") as out:
                csv.writer(out).writerow(self.columns)
        from torch.utils.tensorboard import SummaryWriter

        self.writer = SummaryWriter(str(run_dir / "tensorboard"))
        self._last_steps = start_steps
        self._last_clock = time.perf_counter()

    def write(self, steps: int, tally: EpisodeTally) -> dict[str, float]:
        now = time.perf_counter()
        rate = 0.0
        if now > self._last_clock:
            rate = (steps - self._last_steps) / (now - self._last_clock)
        self._last_steps, self._last_clock = steps, now
        row: dict[str, float] = {
            "steps": steps,
            "episodes": tally.total,
            "score_mean": _mean(tally.scores),
            "time_mean": _mean(tally.times),
            "success_rate": tally.successes / len(tally.scores) if tally.scores else float("nan"),
            "steps_per_second": rate,
        }
        for brain in self.brains:
            mean = brain.take_mean_return()
            row[f"reward_{brain.name}"] = float("nan") if mean is None else mean
            row[f"updates_{brain.name}"] = getattr(brain.learner, "updates", 0)
            row[f"steps_{brain.name}"] = getattr(brain.learner, "steps", 0)
            for update in brain.updates:
                for name, value in update.items():
                    self.writer.add_scalar(f"{brain.name}/{name}", value, steps)
            brain.updates.clear()
        with self.path.open("a", newline="") as out:
            csv.writer(out).writerow([row[c] for c in self.columns])
        for name, value in row.items():
            if name != "steps" and np.isfinite(value):
                self.writer.add_scalar(f"train/{name}", value, steps)
        self.writer.flush()
        tally.clear()
        return row

    def close(self) -> None:
        self.writer.close()


def _mean(values: list[float]) -> float:
    return float(np.mean(values)) if values else float("nan")
