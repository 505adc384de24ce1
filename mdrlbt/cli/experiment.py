"""The ``experiment`` command: train and evaluate every row of a results table (the MDRL-BT
paper's Table 1: ``experiments/table1.yaml``) and compare with the paper.

Module level imports only typer; the simulator, torch and matplotlib load when it runs.
A bad table file prints file:line:col diagnostics and exits with code 2; a row that fails
is reported and the command exits with code 1 after the others ran; Ctrl-C keeps what is
finished (exit 130), and the same command resumes, inside the (row, seed) it stopped in.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import typer

from mdrlbt import exit_codes
from mdrlbt.cli import blas_threads  # noqa: F401  (before numpy loads)
from mdrlbt.cli.builtin_commands import tree_path
from mdrlbt.cli.limits import BUDGET_SCALE_MAX, EPISODES_MAX
from mdrlbt.cli.messages import exit_invalid, refuse


def experiment_command(
    table: Annotated[
        Path, typer.Argument(help="A table file (experiments/table1.yaml).", callback=tree_path)
    ],
    budget_scale: Annotated[
        float,
        typer.Option(
            "--budget-scale",
            min=0.0,
            max=BUDGET_SCALE_MAX,
            help="Multiply every row's training steps.",
        ),
    ] = 1.0,
    episodes: Annotated[
        int | None,
        typer.Option(
            "--episodes",
            min=1,
            max=EPISODES_MAX,
            help="Evaluation episodes per row, split over its seeds (default: the table's).",
        ),
    ] = None,
    only: Annotated[
        list[str] | None,
        typer.Option("--only", help="Run only this row (and what it depends on); repeatable."),
    ] = None,
    out: Annotated[
        Path, typer.Option("--out", help="Folder for runs, results, tables and figures.")
    ] = Path("runs/table1"),
    ray: Annotated[
        str | None,
        typer.Option(
            "--ray",
            metavar="ADDRESS",
            help="Run every (row, seed) as a task of a Ray cluster: auto (the one this "
            "machine joined), HOST:PORT (its head), or local (a Ray instance for this command "
            "alone). The nodes must share --out and the table's folder. Needs the ray extra.",
        ),
    ] = None,
    cpus_per_unit: Annotated[
        int,
        typer.Option(
            "--cpus-per-unit", min=1, help="With --ray: CPUs (MuJoCo threads) of each task."
        ),
    ] = 1,
) -> None:
    """Train every row that learns with each of its seeds, evaluate every row greedy and
    stochastic on the same placements, print and write the table beside the paper's values
    with the claims checked against their 95 % intervals; finished seeds are kept, so it
    resumes (inside a seed's training, from its last checkpoint)."""
    from rich.console import Console

    from mdrlbt.dsl.diagnostics import DiagnosticError
    from mdrlbt.experiment.outputs import claim_lines, rich_table
    from mdrlbt.experiment.plan import RunOptions
    from mdrlbt.experiment.publish import publish
    from mdrlbt.experiment.runner import ExperimentInterrupted, run_experiment
    from mdrlbt.experiment.table_loader import load_table
    from mdrlbt.output_paths import OutputPathError, check_output_dir

    console = Console()
    if not console.is_terminal:
        console.width = 160  # a log or a pipe: keep the table's rows on one line each
    errors = Console(stderr=True)
    try:
        check_output_dir(out, "--out")
    except OutputPathError as error:
        refuse("experiment", str(error))
    try:
        loaded = load_table(table)
        options = RunOptions(out, budget_scale, episodes, tuple(only or ()))

        def report(line: str) -> None:
            errors.print(line, markup=False, highlight=False)

        if ray is None:
            outcomes = run_experiment(loaded, options, report)
        else:
            outcomes = _on_ray(ray, loaded, options, report, cpus_per_unit)
    except DiagnosticError as error:
        exit_invalid(error.diagnostics)
    except (ExperimentInterrupted, KeyboardInterrupt) as error:
        typer.echo(str(error) or "interrupted; run the same command again to resume", err=True)
        raise typer.Exit(exit_codes.INTERRUPTED) from None
    published = publish(loaded, options)
    console.print(rich_table(loaded.table.name, published.lines))
    for line in claim_lines(published.checks):
        console.print(line, markup=False, highlight=False)
    for path in published.files:
        console.print(f"wrote {path}", markup=False, highlight=False)
    failed = [outcome for outcome in outcomes if outcome.status in ("failed", "skipped")]
    if failed:
        for outcome in failed:
            message = f"{outcome.row} seed {outcome.seed}: {outcome.status}: {outcome.message}"
            typer.echo(message, err=True)
        raise typer.Exit(exit_codes.FAILED)


def _on_ray(
    address: str, loaded: Any, options: Any, report: Callable[[str], None], cpus_per_unit: int
) -> list[Any]:
    from mdrlbt.cluster import ClusterError, connect
    from mdrlbt.cluster.connection import disconnect
    from mdrlbt.cluster.experiment_tasks import run_experiment_on_ray

    try:
        ray = connect(address)
        return run_experiment_on_ray(ray, loaded, options, report, cpus_per_unit)
    except ClusterError as error:
        refuse("experiment", str(error))
    finally:
        disconnect()


def register(app: typer.Typer) -> None:
    app.command("experiment")(experiment_command)
