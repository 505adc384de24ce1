"""``mdrlbt experiment --ray``: every (row, seed) unit of a table as one task of a Ray cluster.

The driver plans the units as a local run does (``runner.plan_units``: the same configs, the
same finished results kept) and submits a unit once every unit of the rows it depends on is
done (``init_from`` and ``after``), so Option_pre waits for BT_ppo's runs. A task trains and
evaluates its unit with the local run's own ``runner.attempt`` (its run directory in the
table's folder, checkpoints as they are written) and returns the result; the driver writes
it (``results.write_result``), so the table, figures and per-row folders are those of a
local run. A unit whose row depends on a failed one is skipped, as locally.

A task asks for the CPUs it uses and runs MuJoCo on that many threads; torch runs on one
(``rl.threads``: one thread keeps a seed's run bit for bit the same, as the local run's).
A task whose worker dies is retried by Ray; the retry finds the unit's run directory and
resumes it from its latest checkpoint, as a local run started again does.

Ctrl-C cancels the running tasks, which Ray does by raising ``KeyboardInterrupt`` in them: a
training writes its checkpoint and stops, as it does locally, and the driver waits for that
before it leaves (leaving ends the tasks of its job, mid-write if need be). A unit that
finished meanwhile keeps its result.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable
from typing import Any

from mdrlbt.cluster.worker_threads import use_threads
from mdrlbt.experiment.plan import RunOptions
from mdrlbt.experiment.runner import (
    ExperimentInterrupted,
    FinishedUnit,
    PlannedUnit,
    RowOutcome,
    attempt,
    kept,
    plan_units,
    skipped,
)
from mdrlbt.experiment.table_loader import LoadedTable

TASK_RETRIES = 3
"""Times Ray runs a unit again after its worker died (each time from its last checkpoint)."""
STOP_SECONDS = 300.0
"""How long a Ctrl-C waits for the running units to write their checkpoints and stop."""
INTERRUPTED = "interrupted"
"""The status of a unit whose task was cancelled (``RowOutcome.message`` says where)."""


def run_unit(
    loaded: LoadedTable, planned: PlannedUnit, options: RunOptions, cpus: int
) -> tuple[RowOutcome, FinishedUnit | None]:
    """One unit, on a worker: its progress lines go to the worker's stderr (Ray shows them
    on the driver's)."""
    use_threads(cpus)

    def report(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    unit = planned.unit
    try:
        return attempt(loaded, unit, planned.config, options.out, report)
    except ExperimentInterrupted as stopped:  # cancelled while training: checkpoint written
        return RowOutcome(unit.row.id, unit.seed, INTERRUPTED, str(stopped)), None
    except KeyboardInterrupt:  # cancelled while evaluating
        message = f"{unit.name} interrupted while evaluating; it is evaluated again on the next run"
        return RowOutcome(unit.row.id, unit.seed, INTERRUPTED, message), None


def run_experiment_on_ray(
    ray: Any,
    loaded: LoadedTable,
    options: RunOptions,
    report: Callable[[str], None],
    cpus_per_unit: int = 1,
) -> list[RowOutcome]:
    """Run the rows ``options`` select as tasks; what happened to each unit, in run order."""
    from dataclasses import replace

    # the workers' current folder is not the driver's
    loaded = replace(loaded, path=loaded.path.resolve())
    options = replace(options, out=options.out.resolve())
    planned = plan_units(loaded, options)
    task = ray.remote(num_cpus=cpus_per_unit, max_retries=TASK_RETRIES)(run_unit)
    outcomes: dict[tuple[str, int], RowOutcome] = {}
    units_of_row: dict[str, list[tuple[str, int]]] = {}
    for unit in planned:
        units_of_row.setdefault(unit.unit.row.id, []).append(unit.unit.key)
    waiting = list(planned)
    running: dict[Any, PlannedUnit] = {}
    loaded_ref, options_ref = ray.put(loaded), ray.put(options)
    try:
        while waiting or running:
            waiting, ready_units = _settle(waiting, outcomes, units_of_row, report)
            for unit in ready_units:
                running[task.remote(loaded_ref, unit, options_ref, cpus_per_unit)] = unit
            if not running:
                if waiting:  # run_order puts every dependency first: cannot happen
                    raise RuntimeError(f"units wait on nothing: {[u.unit.name for u in waiting]}")
                continue
            ready, _ = ray.wait(list(running), num_returns=1)
            unit = running.pop(ready[0])
            outcome = _collect(ray, ready[0], unit, options)
            outcomes[unit.unit.key] = outcome
            report(f"{unit.unit.name}: {outcome.status}{_suffix(outcome)}")
    except KeyboardInterrupt:
        raise ExperimentInterrupted(_stop(ray, running, options, report)) from None
    return [outcomes[unit.unit.key] for unit in planned]


def _stop(
    ray: Any, running: dict[Any, PlannedUnit], options: RunOptions, report: Callable[[str], None]
) -> str:
    """Cancel the running units and wait until they stop (a second Ctrl-C stops waiting:
    what their trainings did after their last checkpoints is then lost); the message of the
    interruption."""
    for ref in running:
        ray.cancel(ref)  # a KeyboardInterrupt in the task: its training writes a checkpoint
    ready: list[Any] = []
    if running:
        with contextlib.suppress(KeyboardInterrupt):  # a second Ctrl-C
            ready = ray.wait(list(running), num_returns=len(running), timeout=STOP_SECONDS)[0]
    lines: list[str] = []
    for ref in ready:
        outcome = _collect(ray, ref, running[ref], options)
        if outcome.status == "done":  # finished before the cancel reached it
            report(f"{running[ref].unit.name}: done")
        elif outcome.status == INTERRUPTED:
            lines.append(outcome.message)
    return "\n".join(lines) or "interrupted; run the same command again to resume"


def _settle(
    waiting: list[PlannedUnit],
    outcomes: dict[tuple[str, int], RowOutcome],
    units_of_row: dict[str, list[tuple[str, int]]],
    report: Callable[[str], None],
) -> tuple[list[PlannedUnit], list[PlannedUnit]]:
    """Settle the waiting units that can be: kept and skipped ones get their outcome; returns
    those still waiting and those ready to run."""
    still: list[PlannedUnit] = []
    ready: list[PlannedUnit] = []
    for unit in waiting:
        dependencies = unit.unit.row.dependencies()
        settled = [outcomes.get(key) for name in dependencies for key in units_of_row[name]]
        blocked = [
            name
            for name in dependencies
            if any(
                outcomes.get(key) is not None and outcomes[key].status in ("failed", "skipped")
                for key in units_of_row[name]
            )
        ]
        if blocked and all(outcome is not None for outcome in settled):
            outcomes[unit.unit.key] = skipped(unit.unit, blocked, report)
        elif any(outcome is None for outcome in settled):
            still.append(unit)
        elif unit.kept:
            outcomes[unit.unit.key] = kept(unit.unit, report)
        else:
            ready.append(unit)
    return still, ready


def _collect(ray: Any, ref: Any, unit: PlannedUnit, options: RunOptions) -> RowOutcome:
    """The outcome of a task that ended; its result is written when it has one."""
    from mdrlbt.experiment.results import write_result

    outcome, finished = _result_of(ray, ref, unit)
    if finished is not None:
        write_result(options.out, finished.result, finished.episodes)
    return outcome


def _result_of(ray: Any, ref: Any, unit: PlannedUnit) -> tuple[RowOutcome, FinishedUnit | None]:
    """The task's outcome; a task that could not finish (its worker lost more often than it
    is retried, or an interruption) is a failed unit."""
    from ray.exceptions import RayError

    try:
        return ray.get(ref)
    except RayError as error:
        cause = getattr(error, "cause", None) or error
        first = (str(cause).strip().splitlines() or [type(cause).__name__])[0]
        return RowOutcome(unit.unit.row.id, unit.unit.seed, "failed", first), None


def _suffix(outcome: RowOutcome) -> str:
    return f": {outcome.message}" if outcome.message else ""
