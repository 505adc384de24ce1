"""A row's stored result: ``OUT/results/ROW.json`` (config, summary, budgets, wall times)
and ``OUT/results/ROW.npz`` (every episode's score and time, for the distributions)."""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

RESULTS_DIR = "results"


@dataclass(frozen=True)
class RowResult:
    row: str
    config: dict[str, Any]
    summary: dict[str, Any]
    """``mdrlbt.evaluate.EvalSummary.as_json()``."""
    trained_steps: int
    train_seconds: float
    eval_seconds: float
    run_dir: str | None
    """The training run directory (relative to the output folder); ``None``: not trained."""


def result_path(out: Path, row: str) -> Path:
    return out / RESULTS_DIR / f"{row}.json"


def episodes_path(out: Path, row: str) -> Path:
    return out / RESULTS_DIR / f"{row}.npz"


def training_path(out: Path, row: str) -> Path:
    """Wall time spent training a row so far, kept across interrupted attempts."""
    return out / RESULTS_DIR / f"{row}.training.json"


def write_text_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(handle, "w") as out:
        out.write(text)
    os.replace(temporary, path)


def write_result(out: Path, result: RowResult, scores: np.ndarray, times: np.ndarray) -> None:
    """The episodes first, the JSON last: a JSON file means the row is complete."""
    path = episodes_path(out, result.row)
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez(path, scores=scores, times=times)
    write_text_atomic(result_path(out, result.row), json.dumps(asdict(result), indent=2) + "\n")


def read_result(out: Path, row: str) -> RowResult | None:
    """The stored result of ``row``, or ``None`` when there is none or it cannot be read."""
    path = result_path(out, row)
    if not path.is_file() or not episodes_path(out, row).is_file():
        return None
    try:
        return RowResult(**json.loads(path.read_text()))
    except (json.JSONDecodeError, TypeError, UnicodeDecodeError):
        return None


def read_episodes(out: Path, row: str) -> tuple[np.ndarray, np.ndarray]:
    with np.load(episodes_path(out, row), allow_pickle=False) as data:
        return data["scores"], data["times"]


def read_training(out: Path, row: str) -> tuple[dict[str, Any], float] | None:
    """The config a row's run directory was started for and the seconds trained so far."""
    try:
        stored = json.loads(training_path(out, row).read_text())
        return dict(stored["config"]), float(stored["seconds"])
    except (OSError, json.JSONDecodeError, UnicodeDecodeError, KeyError, TypeError):
        return None


def write_training(out: Path, row: str, config: dict[str, Any], seconds: float) -> None:
    text = json.dumps({"config": config, "seconds": seconds}, indent=2) + "\n"
    write_text_atomic(training_path(out, row), text)
