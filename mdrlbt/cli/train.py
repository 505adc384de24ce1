"""``mdrlbt train``: train the learning nodes of a tree, with live progress per brain.

With no TREE it trains the default tree (``trees/exp1_bt_ppo.yaml``) into ``runs/default``
on a short budget, so a first ``mdrlbt train && mdrlbt eval runs/default`` shows a trained
tree within minutes. A tree's run directory defaults to ``runs/<tree file stem>`` and its
budget to the largest ``max_steps`` its brains set (as ML-Agents trains); brains that set
none follow the budget (``mdrlbt.run.budget``).

Exit codes (``mdrlbt.exit_codes``): 0 trained, 2 a bad tree (file:line:col diagnostics), a
run directory that cannot be used or a checkpoint that cannot be read (one line saying what
to do), 1 training diverged, 130 stopped by Ctrl-C after writing a checkpoint.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, NoReturn

import typer

from mdrlbt import exit_codes
from mdrlbt.cli import blas_threads  # noqa: F401  (before numpy loads)
from mdrlbt.cli.builtin_commands import tree_path
from mdrlbt.cli.limits import ENVS_MAX, SEED_MAX
from mdrlbt.cli.messages import exit_invalid, refuse

if TYPE_CHECKING:
    from rich.progress import Progress as RichProgress
    from rich.progress import TaskID

    from mdrlbt.training import Progress

DEFAULT_RUN_DIR = Path("runs/default")
QUICK_STEPS = 400_000
"""Budget of ``mdrlbt train`` without a tree: a few minutes on two cores."""
RUNS_DIR = Path("runs")


def _fail(message: str, code: int = exit_codes.INVALID) -> NoReturn:
    refuse("train", message, code)


def _number(value: float, digits: int = 2) -> str:
    return "—" if math.isnan(value) else f"{value:.{digits}f}"


DIAGNOSTIC_LABELS = {
    "entropy_fraction": "entropy/uniform",
    "explained_variance": "expl.var",
    "alpha": "α",
}
"""Short labels of the diagnostics a brain's progress line shows (others show their name)."""


class ProgressView:
    """A rich progress display, shown from the first log row on: one bar for the run, one
    line per brain with its two main diagnostics, and the hints printed above them."""

    def __init__(self) -> None:
        self.display: RichProgress | None = None
        self.run_task: TaskID | None = None
        self.brain_tasks: dict[str, TaskID] = {}

    def __call__(self, progress: Progress) -> None:
        display = self.display
        if display is None:
            display = self.display = _display()
            display.start()
            self.run_task = display.add_task("steps", total=progress.total_steps, info="")
        assert self.run_task is not None
        info = (
            f"{progress.steps_per_second:6.0f} steps/s  score {_number(progress.score_mean, 1)}"
            f"  time {_number(progress.time_mean, 1)} s  episodes {progress.episodes}"
        )
        display.update(self.run_task, completed=progress.steps, info=info)
        for brain in progress.brains:
            task = self.brain_tasks.get(brain.name)
            if task is None:
                task = display.add_task(f"  {brain.name}", total=None, info="")
                self.brain_tasks[brain.name] = task
            diagnostics = "".join(
                f"  {DIAGNOSTIC_LABELS.get(name, name)} {_number(value)}"
                for name, value in brain.headline
            )
            info = (
                f"{brain.steps} steps  reward {_number(brain.reward_mean, 3)}  "
                f"updates {brain.updates}{diagnostics}"
            )
            display.update(task, completed=brain.steps, info=info)
        for hint in progress.hints:
            # above the live bars, one line each however wide the terminal
            display.console.print(hint, soft_wrap=True, markup=False, highlight=False)

    def close(self) -> None:
        if self.display is not None:
            self.display.stop()


def _display() -> RichProgress:
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    return Progress(
        TextColumn("[progress.description]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[info]}"),
        console=Console(stderr=True),
    )


def train_command(
    tree: Annotated[
        Path | None,
        typer.Argument(
            help="A tree file (default: trees/exp1_bt_ppo.yaml, short budget).", callback=tree_path
        ),
    ] = None,
    steps: Annotated[
        int | None,
        typer.Option(
            "--steps",
            min=1,
            help="Total control steps (default: the brains' max_steps; on --resume the "
            "run's own budget). Brains without max_steps follow it.",
        ),
    ] = None,
    run_dir: Annotated[
        Path | None,
        typer.Option("--run-dir", help="Where checkpoints and metrics go (default: runs/<stem>)."),
    ] = None,
    seed: Annotated[
        int | None,
        typer.Option("--seed", min=0, max=SEED_MAX, help="Seed of every random draw (default 0)."),
    ] = None,
    envs: Annotated[
        int | None,
        typer.Option(
            "--envs", min=1, max=ENVS_MAX, help="Copies of the scenario trained together."
        ),
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Continue the run from its latest checkpoint.")
    ] = False,
    checkpoint: Annotated[
        str | None,
        typer.Option(
            "--checkpoint",
            metavar="STEP|FILE",
            help="With --resume: continue from this checkpoint of the run (later ones are "
            "moved to checkpoints/superseded/).",
        ),
    ] = None,
    force: Annotated[
        bool,
        typer.Option(
            "--force", help="Replace an existing run directory (only one holding just a run)."
        ),
    ] = False,
    init_from: Annotated[
        list[str] | None,
        typer.Option(
            "--init-from",
            metavar="RUN[:SOURCE=BRAIN]",
            help="Start the brains RUN has (by name) from RUN's; RUN:SOURCE=BRAIN starts "
            "BRAIN from RUN's brain SOURCE. Repeatable.",
        ),
    ] = None,
    ray: Annotated[
        str | None,
        typer.Option(
            "--ray",
            metavar="ADDRESS",
            help="Collect on a Ray cluster: auto (the one this machine joined), HOST:PORT (its "
            "head), or local (a Ray instance for this command alone); the learners stay here. "
            "Needs the ray extra.",
        ),
    ] = None,
    workers: Annotated[
        int | None,
        typer.Option(
            "--workers",
            help="With --ray: rollout workers sharing the --envs copies (default 2).",
        ),
    ] = None,
) -> None:
    """Train the learning nodes of TREE; checkpoints and metrics.csv go to the run directory.

    Exit codes: 0 trained, 1 internal error or diverged, 2 bad input, 130 interrupted
    (Ctrl-C: the checkpoint is written first)."""
    # options that contradict each other are refused before torch loads (seconds)
    if resume and force:
        _fail("--resume and --force contradict each other (give one)")
    if resume and init_from:
        _fail("--init-from starts a new run; a resumed run continues from its own checkpoint")
    if checkpoint is not None and not resume:
        _fail(
            "--checkpoint chooses where --resume continues (a new run starts brains from "
            "another run with --init-from)"
        )
    if workers is not None and ray is None:
        _fail("--workers shares the copies over Ray workers; give --ray ADDRESS too")
    if workers is not None and workers < 1:
        _fail(f"--workers {workers}: give at least 1 rollout worker")
    from mdrlbt.cluster import ClusterError  # imports no ray
    from mdrlbt.dsl.diagnostics import DiagnosticError
    from mdrlbt.rl.errors import CheckpointError, TrainingDiverged
    from mdrlbt.training import DEFAULT_TREE, RunDirError, train
    from mdrlbt.training.run_dir import read_config
    from mdrlbt.training.trainer import DEFAULT_N_ENVS

    if run_dir is None:
        run_dir = DEFAULT_RUN_DIR if tree is None else RUNS_DIR / tree.stem
    if resume and (envs is not None or seed is not None):
        try:
            config = read_config(run_dir)
        except RunDirError as error:
            _fail(str(error))
        for option, given, key in (("--envs", envs, "n_envs"), ("--seed", seed, "seed")):
            if given is not None and given != config.get(key):
                _fail(
                    f"{option} cannot change on --resume (the run keeps the {option} "
                    f"{config.get(key)} it started with)"
                )
    copies = DEFAULT_N_ENVS if envs is None else envs
    if ray is not None and workers is not None and not resume:
        from mdrlbt.cluster.ray_training import check_workers

        try:
            check_workers(workers, copies)
        except ClusterError as error:
            _fail(str(error))
    quick = tree is None and steps is None and not resume
    if quick:
        steps = QUICK_STEPS
    view = ProgressView()
    cluster = _Cluster(ray, 2 if workers is None else workers)
    try:
        result = train(
            tree if resume or tree is not None else DEFAULT_TREE,
            steps,
            run_dir,
            seed=0 if seed is None else seed,
            n_envs=copies,
            resume=resume,
            force=force,
            init_from=init_from or None,
            progress=view,
            checkpoint=checkpoint,
            notice=lambda line: typer.echo(f"mdrlbt train: {line}", err=True),
            warn_budget=not quick and not resume and steps is not None,
            **cluster.collector(),
        )
    except DiagnosticError as error:
        exit_invalid(error.diagnostics)
    except (RunDirError, CheckpointError) as error:
        _fail(str(error))
    except ClusterError as error:
        _fail(str(error))
    except TrainingDiverged as error:
        _fail(str(error), exit_codes.FAILED)
    finally:
        view.close()
        cluster.close()
    score = _number(result.last_metrics.get("score_mean", math.nan), 1)
    stopped = " (interrupted)" if result.interrupted else ""
    typer.echo(
        f"{result.run_dir}: {result.steps} steps, {result.episodes} episodes, last score "
        f"{score}{stopped}; checkpoint {result.checkpoint}"
    )
    if result.interrupted:
        on_cluster = "" if ray is None else f" --ray {ray} --workers {cluster.workers}"
        typer.echo(
            f"continue it with: mdrlbt train --resume --run-dir {result.run_dir}{on_cluster}"
        )
        raise typer.Exit(exit_codes.INTERRUPTED)
    typer.echo(f"evaluate it with: mdrlbt eval {result.run_dir}")


class _Cluster:
    """``--ray``: the cluster the rollout workers run on (nothing, and ray never imported,
    without it)."""

    def __init__(self, address: str | None, workers: int) -> None:
        self.address = address
        self.workers = workers

    def collector(self) -> dict:
        """``train``'s ``collector`` argument: rollout workers on the cluster (none locally)."""
        if self.address is None:
            return {}
        from mdrlbt.cluster import ClusterError, connect
        from mdrlbt.cluster.ray_training import collector_on

        try:
            ray = connect(self.address, num_cpus=self.workers)
        except ClusterError as error:
            _fail(str(error))
        return {"collector": collector_on(ray, self.workers)}

    def close(self) -> None:
        if self.address is not None:
            from mdrlbt.cluster.connection import disconnect

            disconnect()


def register(app: typer.Typer) -> None:
    app.command("train")(train_command)
