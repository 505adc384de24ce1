"""Run a table: train every row that learns, evaluate every row, keep what is finished.

Rows run in dependency order (``plan.run_order``), each seed of a row in turn (a ``Unit``;
``mdrlbt.cluster`` runs the units as tasks of a Ray cluster instead, through ``plan_units``
and ``attempt``):

1. a stored result whose config equals the unit's (``plan.unit_config``) is kept as it is;
2. a row that learns trains the unit in ``OUT/runs/ROW/seed_S`` with ``mdrlbt.training.train``:
   a run directory started for the same config resumes from its latest checkpoint (so an
   interrupted table goes on inside the unit it stopped in), any other starts afresh;
   ``init_from`` rows train a copy of their tree (``OUT/trees/ROW/seed_S.yaml``) whose
   brains point at the same seed of the rows they start from (with ``steps: 0`` they are
   only initialised, then evaluated);
3. the unit is evaluated with ``mdrlbt.evaluation.evaluate`` on its block of the episodes
   (``plan.episode_block``), with the table's one evaluation seed: greedy, and for a row
   with policies also with sampled actions; then its result is written (``results``).

A unit that fails is reported and the rows depending on its row are skipped; the others go
on. Ctrl-C while training writes a checkpoint and stops the whole table; Ctrl-C while
evaluating stops it too (the unit's evaluation runs again); run it again to go on.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from mdrlbt.dsl.diagnostics import DiagnosticError
from mdrlbt.experiment.plan import (
    RunOptions,
    Unit,
    check_episodes,
    run_order,
    unit_config,
    units_of,
)
from mdrlbt.experiment.results import (
    Episodes,
    UnitResult,
    read_result,
    read_training,
    write_result,
    write_training,
)
from mdrlbt.experiment.table_loader import LoadedTable

RUNS_DIR = "runs"
TREES_DIR = "trees"
Report = Callable[[str], None]


class ExperimentInterrupted(Exception):
    """Training was interrupted (Ctrl-C); its checkpoint is written, the table stops."""


@dataclass(frozen=True)
class RowOutcome:
    row: str
    seed: int
    status: str
    """``kept`` (finished earlier), ``done``, ``failed`` or ``skipped`` (a dependency failed);
    on Ray also ``interrupted`` (a task cancelled by Ctrl-C, ``message`` says where)."""
    message: str = ""


def run_dir_of(out: Path, row: str, seed: int) -> Path:
    return out / RUNS_DIR / row / f"seed_{seed}"


@dataclass(frozen=True)
class PlannedUnit:
    """A unit in run order, with its config and whether its stored result is current."""

    unit: Unit
    config: dict
    kept: bool


@dataclass(frozen=True)
class FinishedUnit:
    """What a unit computed, for ``results.write_result``."""

    result: UnitResult
    episodes: Episodes


def plan_units(loaded: LoadedTable, options: RunOptions) -> list[PlannedUnit]:
    """The units of the rows ``options`` select, in run order (``plan.run_order``)."""
    rows = run_order(loaded, options.only)
    check_episodes(loaded, rows, options.episodes or loaded.table.defaults.episodes)
    configs: dict[tuple[str, int], dict] = {}
    planned: list[PlannedUnit] = []
    for row in rows:
        for unit in units_of(loaded, row):
            config = unit_config(loaded, unit, options, configs)
            configs[unit.key] = config
            stored = read_result(options.out, row.id, unit.seed)
            current = stored is not None and stored.config == config
            planned.append(PlannedUnit(unit, config, current))
    return planned


def run_experiment(
    loaded: LoadedTable, options: RunOptions, report: Report = print
) -> list[RowOutcome]:
    """Run the rows ``options`` select; returns what happened to each unit, in run order."""
    failed: set[str] = set()
    outcomes: list[RowOutcome] = []
    for planned in plan_units(loaded, options):
        unit = planned.unit
        blocked = [name for name in unit.row.dependencies() if name in failed]
        if blocked:
            failed.add(unit.row.id)
            outcomes.append(skipped(unit, blocked, report))
            continue
        if planned.kept:
            outcomes.append(kept(unit, report))
            continue
        outcome, finished = attempt(loaded, unit, planned.config, options.out, report)
        if finished is not None:
            write_result(options.out, finished.result, finished.episodes)
        outcomes.append(outcome)
        if outcome.status == "failed":
            failed.add(unit.row.id)
    return outcomes


def skipped(unit: Unit, blocked: list[str], report: Report) -> RowOutcome:
    report(f"{unit.name}: skipped (needs {', '.join(blocked)})")
    return RowOutcome(unit.row.id, unit.seed, "skipped", f"needs {', '.join(blocked)}")


def kept(unit: Unit, report: Report) -> RowOutcome:
    report(f"{unit.name}: finished earlier, kept")
    return RowOutcome(unit.row.id, unit.seed, "kept")


def attempt(
    loaded: LoadedTable, unit: Unit, config: dict, out: Path, report: Report
) -> tuple[RowOutcome, FinishedUnit | None]:
    """Train (or resume) and evaluate one unit; its outcome, and its result unless it
    failed. ``ExperimentInterrupted`` goes through."""
    row, seed = unit.row.id, unit.seed
    try:
        finished = _run_unit(loaded, unit, config, out, report)
    except ExperimentInterrupted:
        raise
    except DiagnosticError as error:
        for diagnostic in error.diagnostics:
            report(f"{unit.name}: {diagnostic}")
        return RowOutcome(row, seed, "failed", str(error.diagnostics[0])), None
    except Exception as error:  # one unit's failure must not lose the rows after it
        message = _failure(error)
        report(f"{unit.name}: failed: {message}")
        return RowOutcome(row, seed, "failed", message), None
    return RowOutcome(row, seed, "done"), finished


def _failure(error: Exception) -> str:
    """A failed unit's message: the errors the commands print as they are (a run directory
    that cannot be used, in use by another training say, or a checkpoint that cannot be
    read), anything else with its type."""
    from mdrlbt.rl.errors import CheckpointError
    from mdrlbt.training.run_dir import RunDirError

    if isinstance(error, (CheckpointError, RunDirError)):
        return str(error)
    return f"{type(error).__name__}: {(str(error).splitlines() or [''])[0]}"


def _run_unit(
    loaded: LoadedTable, unit: Unit, config: dict, out: Path, report: Report
) -> FinishedUnit:
    from mdrlbt.evaluation import evaluate

    row = unit.row
    run_dir: Path | None = None
    trained, train_seconds = 0, 0.0
    target = loaded.tree_path(row)
    if config["steps"] or row.init_from:
        run_dir = run_dir_of(out, row.id, unit.seed)
        trained, train_seconds = _train(loaded, unit, config, out, run_dir, report)
        target = run_dir
    first, count = config["first_episode"], config["block_episodes"]
    summaries, scores, times = {}, {}, {}
    started = time.perf_counter()
    for mode in ("greedy", "stochastic") if run_dir is not None else ("greedy",):
        report(f"{unit.name}: evaluating episodes {first}-{first + count - 1} ({mode})")
        summary, log = evaluate(
            str(target), count, seed=config["eval_seed"], envs=config["eval_envs"],
            first_episode=first, deterministic=mode == "greedy",
        )  # fmt: skip
        summaries[mode], scores[mode], times[mode] = summary.as_json(), log.scores, log.times
        report(
            f"{unit.name} ({mode}): score {summary.score_mean:.2f} ± {summary.score_std:.2f}, "
            f"time {summary.time_mean:.2f} ± {summary.time_std:.2f} s"
        )
    eval_seconds = time.perf_counter() - started
    relative = str(run_dir.relative_to(out)) if run_dir is not None else None
    result = UnitResult(
        row.id, unit.seed, config, summaries["greedy"], summaries.get("stochastic"),
        trained, train_seconds, eval_seconds, relative,
    )  # fmt: skip
    return FinishedUnit(result, Episodes(scores, times))


def _checkpoint_steps(run_dir: Path) -> int | None:
    from mdrlbt.learning.checkpoints import latest_checkpoint

    path = latest_checkpoint(run_dir) if (run_dir / "config.json").is_file() else None
    return None if path is None else int(path.stem.removeprefix("step_"))


def _train(
    loaded: LoadedTable, unit: Unit, config: dict, out: Path, run_dir: Path, report: Report
) -> tuple[int, float]:
    """Train (or resume) the unit's run; returns the steps trained and the wall seconds."""
    from mdrlbt.training import Progress, train

    row, seed = unit.row.id, unit.seed
    steps = int(config["steps"])
    record = read_training(out, row, seed)
    same = record is not None and record[0] == config
    seconds = record[1] if same else 0.0
    done = _checkpoint_steps(run_dir) if same else None
    if done is not None and done >= steps:
        return done, seconds
    resume = done is not None
    tree = None if resume else _tree_to_train(loaded, unit, out)
    if not resume:
        write_training(out, row, seed, config, 0.0)
        seconds = 0.0
    report(f"{unit.name}: {'resuming at ' + str(done) if resume else 'training'} ({steps} steps)")

    def progress(p: Progress) -> None:
        report(
            f"{unit.name}: {p.steps}/{p.total_steps} steps, {p.episodes} episodes, "
            f"score {p.score_mean:.1f}, {p.steps_per_second:.0f} steps/s"
        )

    started = time.perf_counter()
    try:
        result = train(
            tree,
            steps,
            run_dir,
            seed=seed,
            n_envs=config["n_envs"],
            resume=resume,
            force=not resume,
            progress=progress,
            checkpoint_every=None if resume else config["checkpoint_every"],
        )
    finally:
        seconds += time.perf_counter() - started
        write_training(out, row, seed, config, seconds)
    if result.interrupted:
        raise ExperimentInterrupted(
            f"{unit.name} interrupted at {result.steps} steps (checkpoint written); "
            "run the same command again to resume"
        )
    return result.steps, seconds


def _tree_to_train(loaded: LoadedTable, unit: Unit, out: Path) -> Path:
    """The row's tree, or for ``init_from`` rows a copy whose brains start from the same
    seed's runs of the rows named (absolute paths, so the copy works from any folder)."""
    row = unit.row
    path = loaded.tree_path(row)
    if not row.init_from:
        return path
    from ruamel.yaml import YAML

    yaml = YAML(typ="rt")
    document = yaml.load(path.read_text(encoding="utf-8"))
    for brain, source in row.init_from.items():
        document["brains"][brain]["init_from"] = str(run_dir_of(out, source, unit.seed).resolve())
    copy = out / TREES_DIR / row.id / f"seed_{unit.seed}{path.suffix}"
    copy.parent.mkdir(parents=True, exist_ok=True)
    with copy.open("w", encoding="utf-8") as handle:
        yaml.dump(document, handle)
    return copy


def collect_results(loaded: LoadedTable, options: RunOptions) -> dict[tuple[str, int], UnitResult]:
    """The stored results that are current: their config equals the unit's now."""
    configs: dict[tuple[str, int], dict] = {}
    found: dict[tuple[str, int], UnitResult] = {}
    for row in run_order(loaded, ()):
        for unit in units_of(loaded, row):
            config = unit_config(loaded, unit, options, configs)
            configs[unit.key] = config
            stored = read_result(options.out, row.id, unit.seed)
            if stored is not None and stored.config == config:
                found[unit.key] = stored
    return found
