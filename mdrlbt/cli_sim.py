"""The ``eval`` and ``render`` commands (wired into ``mdrlbt.cli``'s app by ``register``).

Module level imports only typer; the simulator, numpy and matplotlib load when a command
runs. Bad input (a missing or invalid tree, an unknown scenario or object name) prints
file:line:col diagnostics on stderr and exits with code 2.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer

EXIT_INVALID = 2


def _invalid(diagnostics: list) -> NoReturn:
    for diagnostic in diagnostics:
        typer.echo(str(diagnostic), err=True)
    raise typer.Exit(EXIT_INVALID)


def _every_permille(total: int, progress: Any, task: Any) -> Callable[[int], None]:
    """A progress callback that redraws once per thousandth of ``total`` episodes (episodes
    end a few at a time, thousands of times per run)."""
    step = max(1, total // 1000)
    shown = [0]

    def update(done: int) -> None:
        if done - shown[0] >= step or done == total:
            shown[0] = done
            progress.update(task, completed=done)

    return update


def eval_command(
    tree: Annotated[
        Path, typer.Argument(help="A tree file, or a training run directory.", metavar="TREE")
    ],
    episodes: Annotated[int, typer.Option("--episodes", min=1, help="Episodes to run.")] = 32000,
    seed: Annotated[int, typer.Option("--seed", help="Seed of every random draw.")] = 0,
    envs: Annotated[int, typer.Option("--envs", min=1, help="Copies stepped together.")] = 256,
    as_json: Annotated[bool, typer.Option("--json", help="Print the results as JSON.")] = False,
    plot: Annotated[
        Path | None, typer.Option("--plot", help="Write score and time histograms (PNG).")
    ] = None,
    stochastic: Annotated[
        bool,
        typer.Option(
            "--stochastic", help="Sample the trained policies' actions (default: greedy)."
        ),
    ] = False,
) -> None:
    """Run the tree for exactly EPISODES episodes; print mean, std, min and max of score
    and time and the completion rate."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    from mdrlbt.dsl.diagnostics import DiagnosticError
    from mdrlbt.evaluate import EvalSummary, copies_for, prepare
    from mdrlbt.report import plot_distributions, summary_json, summary_table

    copies = copies_for(episodes, envs)
    try:
        run = prepare(str(tree), copies, seed, deterministic=not stochastic)
    except DiagnosticError as error:
        _invalid(error.diagnostics)
    progress = Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        transient=True,
    )
    with progress:
        task = progress.add_task("episodes", total=episodes)
        log = run.loop.run(episodes, _every_permille(episodes, progress, task))
    summary = EvalSummary.of(log, str(tree), run.scenario, copies, seed, stochastic)
    if as_json:
        typer.echo(summary_json(summary))
    else:
        Console().print(summary_table(summary))
    if plot is not None:
        plot_distributions(summary, log, plot)


def render_command(
    tree: Annotated[Path, typer.Argument(help="A tree file.", metavar="TREE")],
    out: Annotated[Path, typer.Option("--out", "-o", help="GIF to write.")] = Path("episode.gif"),
    seed: Annotated[int, typer.Option("--seed", help="Seed of the episode's placement.")] = 0,
) -> None:
    """Draw one episode from above as an animated GIF."""
    from mdrlbt.dsl.diagnostics import DiagnosticError
    from mdrlbt.render import render_episode

    try:
        trace, renderer = render_episode(str(tree), out, seed)
    except DiagnosticError as error:
        _invalid(error.diagnostics)
    typer.echo(
        f"{out}: {len(trace.times)} frames, {trace.times[-1]:.1f} s, score {trace.score:.1f} "
        f"({renderer})"
    )


def register(app: typer.Typer) -> None:
    app.command("eval")(eval_command)
    app.command("render")(render_command)
