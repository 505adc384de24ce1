"""A unit's stored result (one row, one seed), under ``OUT/results/ROW/``:

- ``seed_S.json``: its config, the greedy and stochastic summaries, steps and wall times;
- ``seed_S.npz``: every episode's score and time of its block, greedy and stochastic, in
  episode order (for the paired statistics and the distributions);
- ``seed_S.training.json``: the config its run directory was started for and the seconds
  trained so far (kept across interrupted attempts).

The JSON is written last: a JSON file means the unit is complete.
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

RESULTS_DIR = "results"
MODES = ("greedy", "stochastic")


@dataclass(frozen=True)
class UnitResult:
    row: str
    seed: int
    config: dict[str, Any]
    greedy: dict[str, Any]
    """``mdrlbt.evaluation.EvalSummary.as_json()`` of the greedy evaluation."""
    stochastic: dict[str, Any] | None
    """The same with sampled actions; ``None`` for a tree without policies (it would play
    the same episodes the same way)."""
    trained_steps: int
    train_seconds: float
    eval_seconds: float
    run_dir: str | None
    """The training run directory (relative to the output folder); ``None``: not trained."""


@dataclass(frozen=True)
class Episodes:
    """Per-episode values of one unit's block, in episode order."""

    scores: dict[str, np.ndarray]
    """Mode (``greedy``, ``stochastic``) -> scores."""
    times: dict[str, np.ndarray]


def _stem(out: Path, row: str, seed: int) -> Path:
    return out / RESULTS_DIR / row / f"seed_{seed}"


def result_path(out: Path, row: str, seed: int) -> Path:
    return _stem(out, row, seed).with_suffix(".json")


def episodes_path(out: Path, row: str, seed: int) -> Path:
    return _stem(out, row, seed).with_suffix(".npz")


def training_path(out: Path, row: str, seed: int) -> Path:
    return _stem(out, row, seed).with_suffix(".training.json")


def write_text_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(handle, "w") as out:
        out.write(text)
    os.replace(temporary, path)


def write_result(out: Path, result: UnitResult, episodes: Episodes) -> None:
    """The episodes first, the JSON last (each replaced atomically)."""
    path = episodes_path(out, result.row, result.seed)
    path.parent.mkdir(parents=True, exist_ok=True)
    arrays = {f"{mode}_scores": values for mode, values in episodes.scores.items()}
    arrays |= {f"{mode}_times": values for mode, values in episodes.times.items()}
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".npz")
    with os.fdopen(handle, "wb") as stream:
        np.savez(stream, **arrays)
    os.replace(temporary, path)
    text = json.dumps(asdict(result), indent=2) + "\n"
    write_text_atomic(result_path(out, result.row, result.seed), text)


def read_result(out: Path, row: str, seed: int) -> UnitResult | None:
    """The stored result of ``row``'s ``seed``, or ``None`` when there is none or it cannot
    be read."""
    path = result_path(out, row, seed)
    if not path.is_file() or not episodes_path(out, row, seed).is_file():
        return None
    try:
        return UnitResult(**json.loads(path.read_text()))
    except (json.JSONDecodeError, TypeError, UnicodeDecodeError):
        return None


def read_episodes(out: Path, row: str, seed: int) -> Episodes:
    """A unit's episodes; a tree without policies gives its greedy episodes as stochastic."""
    with np.load(episodes_path(out, row, seed), allow_pickle=False) as data:
        scores = {mode: data[f"{mode}_scores"] for mode in MODES if f"{mode}_scores" in data}
        times = {mode: data[f"{mode}_times"] for mode in MODES if f"{mode}_times" in data}
    scores.setdefault("stochastic", scores["greedy"])
    times.setdefault("stochastic", times["greedy"])
    return Episodes(scores, times)


def read_training(out: Path, row: str, seed: int) -> tuple[dict[str, Any], float] | None:
    """The config a unit's run directory was started for and the seconds trained so far."""
    try:
        stored = json.loads(training_path(out, row, seed).read_text())
        return dict(stored["config"]), float(stored["seconds"])
    except (OSError, json.JSONDecodeError, UnicodeDecodeError, KeyError, TypeError):
        return None


def write_training(out: Path, row: str, seed: int, config: dict[str, Any], seconds: float) -> None:
    text = json.dumps({"config": config, "seconds": seconds}, indent=2) + "\n"
    write_text_atomic(training_path(out, row, seed), text)
