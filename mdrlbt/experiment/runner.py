"""Run a table: train every row that learns, evaluate every row, keep what is finished.

For each row, in dependency order (``plan.run_order``):

1. a stored result whose config equals the row's (``plan.row_config``) is kept as it is;
2. a row with learning nodes trains in ``OUT/runs/ROW`` with ``mdrlbt.train.train``: a run
   directory started for the same config resumes from its latest checkpoint (``resume``),
   any other starts afresh; ``init_from`` rows train a copy of their tree
   (``OUT/trees/ROW.yaml``) whose brains point at the runs they start from;
3. the row is evaluated with ``mdrlbt.evaluate.evaluate`` (the run directory, or the tree
   file of a row that does not learn) and its result written (``results``).

A row that fails is reported and the rows depending on it are skipped; the others go on.
Ctrl-C while training writes a checkpoint and stops the whole table (run it again to go on).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from mdrlbt.dsl.diagnostics import DiagnosticError
from mdrlbt.experiment.plan import RunOptions, row_config, run_order
from mdrlbt.experiment.results import (
    RowResult,
    read_result,
    read_training,
    write_result,
    write_training,
)
from mdrlbt.experiment.table import Row
from mdrlbt.experiment.table_loader import LoadedTable

RUNS_DIR = "runs"
TREES_DIR = "trees"
Report = Callable[[str], None]


class ExperimentInterrupted(Exception):
    """Training was interrupted (Ctrl-C); its checkpoint is written, the table stops."""


@dataclass(frozen=True)
class RowOutcome:
    row: str
    status: str
    """``kept`` (finished earlier), ``done``, ``failed`` or ``skipped`` (a dependency failed)."""
    message: str = ""


def run_experiment(
    loaded: LoadedTable, options: RunOptions, report: Report = print
) -> list[RowOutcome]:
    """Run the rows ``options`` select; returns what happened to each, in run order."""
    configs: dict[str, dict] = {}
    failed: set[str] = set()
    outcomes: list[RowOutcome] = []
    for row in run_order(loaded, options.only):
        blocked = [name for name in row.dependencies() if name in failed]
        if blocked:
            failed.add(row.id)
            outcomes.append(RowOutcome(row.id, "skipped", f"needs {', '.join(blocked)}"))
            report(f"{row.id}: skipped (needs {', '.join(blocked)})")
            continue
        config = row_config(loaded, row, options, configs)
        configs[row.id] = config
        stored = read_result(options.out, row.id)
        if stored is not None and stored.config == config:
            outcomes.append(RowOutcome(row.id, "kept"))
            report(f"{row.id}: finished earlier, kept")
            continue
        try:
            _run_row(loaded, row, config, options.out, report)
        except ExperimentInterrupted:
            raise
        except DiagnosticError as error:
            failed.add(row.id)
            for diagnostic in error.diagnostics:
                report(f"{row.id}: {diagnostic}")
            outcomes.append(RowOutcome(row.id, "failed", str(error.diagnostics[0])))
        except Exception as error:  # one row's failure must not lose the rows after it
            failed.add(row.id)
            message = f"{type(error).__name__}: {(str(error).splitlines() or [''])[0]}"
            report(f"{row.id}: failed: {message}")
            outcomes.append(RowOutcome(row.id, "failed", message))
        else:
            outcomes.append(RowOutcome(row.id, "done"))
    return outcomes


def _run_row(loaded: LoadedTable, row: Row, config: dict, out: Path, report: Report) -> None:
    from mdrlbt.evaluate import evaluate

    run_dir: Path | None = None
    trained, train_seconds = 0, 0.0
    target = loaded.tree_path(row)
    if config["steps"]:
        run_dir = out / RUNS_DIR / row.id
        trained, train_seconds = _train(loaded, row, config, out, run_dir, report)
        target = run_dir
    report(f"{row.id}: evaluating {config['episodes']} episodes")
    started = time.perf_counter()
    summary, log = evaluate(
        str(target), config["episodes"], seed=config["eval_seed"], envs=config["eval_envs"]
    )
    eval_seconds = time.perf_counter() - started
    relative = str(run_dir.relative_to(out)) if run_dir is not None else None
    result = RowResult(
        row.id, config, summary.as_json(), trained, train_seconds, eval_seconds, relative
    )
    write_result(out, result, log.scores, log.times)
    report(
        f"{row.id}: score {summary.score_mean:.2f} ± {summary.score_std:.2f}, "
        f"time {summary.time_mean:.2f} ± {summary.time_std:.2f} s"
    )


def _checkpoint_steps(run_dir: Path) -> int | None:
    from mdrlbt.learning.checkpoints import latest_checkpoint

    path = latest_checkpoint(run_dir) if (run_dir / "config.json").is_file() else None
    return None if path is None else int(path.stem.removeprefix("step_"))


def _train(
    loaded: LoadedTable, row: Row, config: dict, out: Path, run_dir: Path, report: Report
) -> tuple[int, float]:
    """Train (or resume) the row's run; returns the steps trained and the wall seconds."""
    from mdrlbt.train import Progress, train

    steps = int(config["steps"])
    record = read_training(out, row.id)
    seconds = record[1] if record is not None and record[0] == config else 0.0
    done = _checkpoint_steps(run_dir) if record is not None and record[0] == config else None
    if done is not None and done >= steps:
        return done, seconds
    resume = done is not None
    tree = None if resume else _tree_to_train(loaded, row, out)
    if not resume:
        write_training(out, row.id, config, 0.0)
        seconds = 0.0
    report(f"{row.id}: {'resuming at ' + str(done) if resume else 'training'} ({steps} steps)")

    def progress(p: Progress) -> None:
        report(
            f"{row.id}: {p.steps}/{p.total_steps} steps, {p.episodes} episodes, "
            f"score {p.score_mean:.1f}, {p.steps_per_second:.0f} steps/s"
        )

    started = time.perf_counter()
    try:
        result = train(
            tree,
            steps,
            run_dir,
            seed=config["seed"],
            n_envs=config["n_envs"],
            resume=resume,
            force=not resume,
            progress=progress,
        )
    finally:
        seconds += time.perf_counter() - started
        write_training(out, row.id, config, seconds)
    if result.interrupted:
        raise ExperimentInterrupted(
            f"{row.id} interrupted at {result.steps} steps (checkpoint written); "
            "run the same command again to resume"
        )
    return result.steps, seconds


def _tree_to_train(loaded: LoadedTable, row: Row, out: Path) -> Path:
    """The row's tree, or for ``init_from`` rows a copy whose brains start from the runs of
    the rows named (absolute paths, so the copy works from any folder)."""
    path = loaded.tree_path(row)
    if not row.init_from:
        return path
    from ruamel.yaml import YAML

    yaml = YAML(typ="rt")
    document = yaml.load(path.read_text(encoding="utf-8"))
    for brain, source in row.init_from.items():
        document["brains"][brain]["init_from"] = str((out / RUNS_DIR / source).resolve())
    copy = out / TREES_DIR / f"{row.id}{path.suffix}"
    copy.parent.mkdir(parents=True, exist_ok=True)
    with copy.open("w", encoding="utf-8") as handle:
        yaml.dump(document, handle)
    return copy


def collect_results(loaded: LoadedTable, options: RunOptions) -> dict[str, RowResult]:
    """The stored results that are current: their config equals the row's now."""
    configs: dict[str, dict] = {}
    found: dict[str, RowResult] = {}
    for row in run_order(loaded, ()):
        config = row_config(loaded, row, options, configs)
        configs[row.id] = config
        stored = read_result(options.out, row.id)
        if stored is not None and stored.config == config:
            found[row.id] = stored
    return found
