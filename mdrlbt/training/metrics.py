"""Training metrics: rows of a CSV file and TensorBoard scalars, written every log interval.

Besides the run's columns (score, time, success and time-out rates, speed) every brain has
its reward, update and step counts and its learner's diagnostics (``learner.diagnostics``:
PPO's entropy, approx-KL, clip fraction, explained variance and losses; SAC's Q, α, entropy
and losses), each the mean over the updates since the last row (NaN when none ran), in a
column named ``<diagnostic>_<brain>``. TensorBoard gets every statistic of the updates under
``<brain>/<statistic>``.
"""

from __future__ import annotations

import csv
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from mdrlbt.learning.brains import Brain
from mdrlbt.run.episodes import EpisodeResults

METRICS_FILE = "metrics.csv"


@dataclass
class EpisodeTally:
    """Episodes finished since the last log row."""

    scores: list[float] = field(default_factory=list)
    times: list[float] = field(default_factory=list)
    successes: int = 0
    timeouts: int = 0
    total: int = 0

    def add(self, results: EpisodeResults) -> None:
        self.scores.extend(results.scores.tolist())
        self.times.extend(results.times.tolist())
        self.successes += int(results.succeeded.sum())
        self.timeouts += int(results.timed_out.sum())
        self.total += len(results.copies)

    def clear(self) -> None:
        self.scores.clear()
        self.times.clear()
        self.successes = 0
        self.timeouts = 0


def diagnostics_of(brain: Brain) -> tuple[str, ...]:
    """The diagnostics its learner reports with each update (none for a learner without)."""
    return tuple(getattr(brain.learner, "diagnostics", ()))


HEADLINE = {"ppo": ("entropy_fraction", "explained_variance"), "sac": ("alpha", "entropy_fraction")}
"""The two diagnostics the progress line shows per algorithm: whether the policy still acts at
random, and PPO's critic or SAC's temperature. Continuous policies have no uniform entropy:
they show ``entropy`` in place of ``entropy_fraction``."""


def headline_of(brain: Brain) -> tuple[str, ...]:
    reported = diagnostics_of(brain)
    names = HEADLINE.get(brain.settings.algorithm, ())
    shown = [
        "entropy" if name == "entropy_fraction" and name not in reported else name for name in names
    ]
    return tuple(name for name in shown if name in reported)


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
            "timeout_rate",
            *(f"{name}_{brain.name}" for brain in self.brains for name in diagnostics_of(brain)),
        ]
        self.history: list[dict[str, float]] = []
        """A resumed run's rows up to where it resumes (what the hints judge it by)."""
        if resume and self.path.is_file():
            _align_header(self.path, self.columns)
            self.history = _rows_up_to(self.path, start_steps)
        else:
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
            "timeout_rate": tally.timeouts / len(tally.scores) if tally.scores else float("nan"),
        }
        for brain in self.brains:
            mean = brain.take_mean_return()
            row[f"reward_{brain.name}"] = float("nan") if mean is None else mean
            row[f"updates_{brain.name}"] = getattr(brain.learner, "updates", 0)
            row[f"steps_{brain.name}"] = getattr(brain.learner, "steps", 0)
            statistics = _mean_statistics(brain.updates)
            brain.updates.clear()
            for name, value in statistics.items():
                if np.isfinite(value):
                    self.writer.add_scalar(f"{brain.name}/{name}", value, steps)
            for name in diagnostics_of(brain):
                row[f"{name}_{brain.name}"] = statistics.get(name, float("nan"))
        with self.path.open("a", newline="") as out:
            csv.writer(out).writerow([row[c] for c in self.columns])
        for name, value in row.items():
            if name != "steps" and np.isfinite(value):
                self.writer.add_scalar(f"train/{name}", value, steps)
        self.writer.flush()
        tally.clear()
        return row

    def write_hints(self, steps: int, hints: list[str]) -> None:
        """Hints also go to TensorBoard (text, under ``hints``), for runs nobody watched."""
        if hints:
            self.writer.add_text("hints", "\n\n".join(hints), steps)
            self.writer.flush()

    def close(self) -> None:
        self.writer.close()


def _mean(values: list[float]) -> float:
    return float(np.mean(values)) if values else float("nan")


def _mean_statistics(updates: list[dict[str, float]]) -> dict[str, float]:
    """Each statistic's mean over the updates that report it."""
    gathered: dict[str, list[float]] = {}
    for update in updates:
        for name, value in update.items():
            gathered.setdefault(name, []).append(value)
    return {name: float(np.mean(values)) for name, values in gathered.items()}


def _align_header(path: Path, columns: list[str]) -> None:
    """A resumed run whose file has other columns (written before diagnostics existed, say)
    gets this run's header; its rows keep their values by name, NaN where a column is new."""
    with path.open(newline="") as source:
        rows = list(csv.reader(source))
    if rows and rows[0] == columns:
        return
    header = rows[0] if rows else []
    with path.open("w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(columns)
        for values in rows[1:]:
            by_name = dict(zip(header, values, strict=False))
            writer.writerow([by_name.get(name, "nan") for name in columns])


def _rows_up_to(path: Path, steps: int) -> list[dict[str, float]]:
    """The file's rows up to ``steps``, as numbers (a value that is not one reads NaN)."""
    rows = []
    with path.open(newline="") as source:
        for values in csv.DictReader(source):
            row = {name: _number(text) for name, text in values.items() if name is not None}
            if row.get("steps", math.inf) <= steps:
                rows.append(row)
    return rows


def _number(text: str | None) -> float:
    try:
        return float(text) if text is not None else math.nan
    except ValueError:
        return math.nan
