"""Metrics of a resumed run cut back to its checkpoint.

A run killed after its last checkpoint (``kill -9``, a power cut) has logged rows past it;
resuming repeats those steps, so the rows and TensorBoard events after the checkpoint's
step are removed first: no step appears twice and no curve goes back in time.
"""

from __future__ import annotations

import csv
import os
from pathlib import Path

from mdrlbt.training.run_dir import METRICS_FILE, TENSORBOARD_DIR


def truncate_metrics(run_dir: Path, step: int) -> None:
    """Keep the rows and events up to ``step`` in metrics.csv and every event file."""
    _truncate_csv(run_dir / METRICS_FILE, step)
    folder = run_dir / TENSORBOARD_DIR
    if folder.is_dir():
        for path in sorted(folder.glob("events.out.tfevents.*")):
            _truncate_events(path, step)


def _replace(path: Path, write: object) -> None:
    temporary = path.with_name(f".{path.name}.tmp")
    write(temporary)  # type: ignore[operator]
    os.replace(temporary, path)


def _truncate_csv(path: Path, step: int) -> None:
    if not path.is_file():
        return
    with path.open(newline="") as rows:
        table = list(csv.reader(rows))
    if not table or "steps" not in table[0]:
        return
    column = table[0].index("steps")
    kept = [table[0]]
    for row in table[1:]:
        try:
            if float(row[column]) > step:
                continue
        except (IndexError, ValueError):
            continue  # a row cut short by the kill
        kept.append(row)
    if len(kept) == len(table):
        return

    def write(target: Path) -> None:
        with target.open("w", newline="") as out:
            csv.writer(out).writerows(kept)

    _replace(path, write)


def _truncate_events(path: Path, step: int) -> None:
    from tensorboard.backend.event_processing.event_file_loader import RawEventFileLoader
    from tensorboard.compat.proto import event_pb2
    from tensorboard.summary.writer.record_writer import RecordWriter

    records = list(RawEventFileLoader(str(path)).Load())
    kept = [r for r in records if event_pb2.Event.FromString(r).step <= step]
    if len(kept) == len(records):
        return

    def write(target: Path) -> None:
        with target.open("wb") as out:
            writer = RecordWriter(out)
            for record in kept:
                writer.write(record)
            writer.flush()

    _replace(path, write)
