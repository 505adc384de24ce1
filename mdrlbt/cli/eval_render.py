"""The ``eval`` and ``render`` commands (wired into ``mdrlbt.cli``'s app by ``register``).

Module level imports only typer; the simulator, numpy and matplotlib load when a command
runs. Bad input (a missing or invalid tree, an unknown scenario or object name) prints
file:line:col diagnostics on stderr, a run, checkpoint or output path that cannot be used
one line, and both exit with code 2 (``mdrlbt.exit_codes``). Output paths are checked
before the episodes run.
"""

from __future__ import annotations

from collections.abc import Callable
from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any

import typer

from mdrlbt.cli import blas_threads  # noqa: F401  (before numpy loads)
from mdrlbt.cli.builtin_commands import tree_path
from mdrlbt.cli.limits import ENVS_MAX, EPISODES_MAX, SEED_MAX
from mdrlbt.cli.messages import exit_invalid, refuse
from mdrlbt.output_paths import ANIMATION_SUFFIXES, IMAGE_SUFFIXES

TREE_OR_RUN_HELP = (
    "A tree file, a training run directory, or one of a run's checkpoint files "
    "(RUN/checkpoints/step_*.pt)."
)
EVAL_TARGET_HELP = (
    "A tree file, a training run directory, one of a run's checkpoint files "
    "(RUN/checkpoints/step_*.pt), or a folder mdrlbt export wrote (with --backend onnx)."
)
CHECKPOINT_HELP = "For a run: its checkpoint at this step, or this checkpoint file."


RAY_HELP = (
    "Run on a Ray cluster: auto (the one this machine joined), HOST:PORT (its head), or "
    "local (a Ray instance for this command alone). Needs the ray extra."
)


class Backend(StrEnum):
    TORCH = "torch"
    ONNX = "onnx"


def run_target(command: str, tree: Path, checkpoint: str | None) -> tuple[str, Path | None]:
    """TREE_OR_RUN and ``--checkpoint`` as (tree file or run directory, checkpoint file)."""
    from mdrlbt.training.run_dir import CONFIG_FILE, RunDirError, choose_checkpoint

    if tree.suffix == ".pt" and tree.is_file():
        run = tree.parent.parent
        if checkpoint is not None:
            refuse(command, f"{tree} is a checkpoint already; leave out --checkpoint")
        if tree.parent.name != "checkpoints" or not (run / CONFIG_FILE).is_file():
            refuse(
                command,
                f"{tree} is a checkpoint outside its run directory; give the run it belongs "
                f"to: mdrlbt {command} RUN --checkpoint {tree}",
            )
        return str(run), tree
    if checkpoint is None:
        return str(tree), None
    if not tree.is_dir():
        refuse(command, f"--checkpoint needs a run directory, and {tree} is not one")
    try:
        return str(tree), choose_checkpoint(tree, checkpoint)
    except RunDirError as error:
        refuse(command, str(error))


def _check_output(
    command: str, path: Path | None, option: str, suffixes: tuple[str, ...] = ()
) -> None:
    from mdrlbt.output_paths import OutputPathError, check_output_file

    if path is None:
        return
    try:
        check_output_file(path, option, suffixes)
    except OutputPathError as error:
        refuse(command, str(error))


def _recording_path(path: str, seed: int, stochastic: bool) -> Path:
    """Where ``eval --record`` writes: the run's ``recordings/`` folder, or beside the
    current folder for a tree file."""
    from mdrlbt.cli.recordings import RECORDINGS_DIR

    name = f"eval-seed{seed}{'-stochastic' if stochastic else ''}.mdrlrec"
    source = Path(path)
    if source.is_dir():
        return source / RECORDINGS_DIR / name
    return Path(f"{source.stem}-{name}")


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


def _exported_folder(tree: Path, backend: Backend, checkpoint: str | None) -> bool:
    """Whether ``tree`` is a folder ``mdrlbt export`` wrote, which only onnxruntime runs."""
    from mdrlbt.export.manifest import MANIFEST_FILE, is_exported_folder

    if not is_exported_folder(tree):
        return False
    if backend is not Backend.ONNX:
        refuse(
            "eval",
            f"{tree} is an exported folder ({MANIFEST_FILE}): its brains run with --backend onnx",
        )
    if checkpoint is not None:
        refuse(
            "eval", f"{tree} is an exported folder: it has no checkpoints; leave out --checkpoint"
        )
    return True


def _prepare_eval(
    path: str, exported: bool, copies: int, seed: int, stochastic: bool, chosen: Path | None,
    backend: Backend,
) -> Any:  # fmt: skip
    """The run ``eval`` plays (``run.prepare``'s ``PreparedRun``), or a one-line refusal.
    An exported folder's imports no torch (run directories and checkpoints would)."""
    from mdrlbt.dsl.diagnostics import DiagnosticError

    if exported:
        from mdrlbt.export.manifest import ExportedFolderError
        from mdrlbt.export.onnx_backend import prepare_exported

        try:
            return prepare_exported(path, copies, seed, deterministic=not stochastic)
        except DiagnosticError as error:
            exit_invalid(error.diagnostics)
        except ExportedFolderError as error:
            refuse("eval", str(error))
    from mdrlbt.evaluation import prepare
    from mdrlbt.rl.errors import CheckpointError
    from mdrlbt.training.run_dir import RunDirError

    try:
        acting = None
        if backend is Backend.ONNX:
            from mdrlbt.export.onnx_backend import onnx_acting

            acting = onnx_acting(path)
        return prepare(
            path, copies, seed, deterministic=not stochastic, checkpoint=chosen, acting=acting
        )
    except DiagnosticError as error:
        exit_invalid(error.diagnostics)
    except (CheckpointError, RunDirError) as error:
        refuse("eval", str(error))


def eval_command(
    tree: Annotated[
        Path, typer.Argument(help=EVAL_TARGET_HELP, metavar="TREE_OR_RUN", callback=tree_path)
    ],
    episodes: Annotated[
        int, typer.Option("--episodes", min=1, max=EPISODES_MAX, help="Episodes to run.")
    ] = 32000,
    seed: Annotated[
        int, typer.Option("--seed", min=0, max=SEED_MAX, help="Seed of every random draw.")
    ] = 0,
    envs: Annotated[
        int, typer.Option("--envs", min=1, max=ENVS_MAX, help="Copies stepped together.")
    ] = 256,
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
    checkpoint: Annotated[
        str | None, typer.Option("--checkpoint", metavar="STEP|FILE", help=CHECKPOINT_HELP)
    ] = None,
    backend: Annotated[
        Backend,
        typer.Option(
            "--backend",
            help="What runs a trained run's brains: torch (the learners) or onnx (each "
            "brain's exported model, as mdrlbt export writes it, in onnxruntime; an "
            "exported folder runs without torch).",
        ),
    ] = Backend.TORCH,
    record: Annotated[
        int,
        typer.Option(
            "--record",
            min=0,
            metavar="N",
            help="Record the first N episodes (for 'mdrlbt view' and 'mdrlbt trace'): into "
            "RUN/recordings/ for a run, else TREE.mdrlrec (or --record-to).",
        ),
    ] = 0,
    record_to: Annotated[
        Path | None, typer.Option("--record-to", help="Where --record writes (.mdrlrec).")
    ] = None,
    ray: Annotated[str | None, typer.Option("--ray", metavar="ADDRESS", help=RAY_HELP)] = None,
    workers: Annotated[
        int,
        typer.Option(
            "--workers", min=1, help="With --ray: worker actors sharing the episodes by index."
        ),
    ] = 2,
) -> None:
    """Run the tree for exactly EPISODES episodes; print mean, std, min and max of score
    and time and the completion rate."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    from mdrlbt.evaluation import EvalSummary, copies_for

    _check_output("eval", plot, "--plot", IMAGE_SUFFIXES)
    exported = _exported_folder(tree, backend, checkpoint)
    path, chosen = (str(tree), None) if exported else run_target("eval", tree, checkpoint)
    if backend is Backend.ONNX and not Path(path).is_dir():
        refuse(
            "eval",
            f"--backend onnx runs a trained run's brains or an exported folder's, and {path} "
            "is neither",
        )
    if ray is not None and record:
        refuse("eval", "--record plays its episodes in this process; leave out --ray")
    recording_out = None
    if record:
        recording_out = record_to or _recording_path(path, seed, stochastic)
        recording_out.parent.mkdir(parents=True, exist_ok=True)
        _check_output("eval", recording_out, "--record-to")
    copies = copies_for(episodes, envs)
    progress = Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        transient=True,
    )
    if ray is not None:
        with progress:
            task = progress.add_task("episodes", total=episodes)
            scenario, log = _eval_on_ray(
                ray, workers, path, exported, episodes, seed, envs, stochastic, chosen, backend,
                lambda done: progress.update(task, completed=done),
            )  # fmt: skip
        summary = EvalSummary.of(log, path, scenario, copies, seed, stochastic)
        _print_summary(summary, log, as_json, plot)
        return
    run = _prepare_eval(path, exported, copies, seed, stochastic, chosen, backend)
    recorder = None
    if record:
        from mdrlbt.evaluation.evaluate import record as record_episodes

        recorder = record_episodes(
            run,
            min(record, episodes),
            path,
            seed,
            stochastic,
            "" if chosen is None else str(chosen),
        )
    with progress:
        task = progress.add_task("episodes", total=episodes)
        log = run.loop.run(episodes, _every_permille(episodes, progress, task))
    if recorder is not None and recording_out is not None:
        from mdrlbt.recording.format import write_recording

        write_recording(recorder.recording(), recording_out)
        typer.echo(f"recorded {min(record, episodes)} episodes in {recording_out}", err=True)
    summary = EvalSummary.of(log, path, run.scenario, copies, seed, stochastic)
    _print_summary(summary, log, as_json, plot)


def _print_summary(summary: Any, log: Any, as_json: bool, plot: Path | None) -> None:
    from rich.console import Console

    from mdrlbt.evaluation.report import plot_distributions, summary_json, summary_table

    if as_json:
        typer.echo(summary_json(summary))
    else:
        Console().print(summary_table(summary))
    if plot is not None:
        plot_distributions(summary, log, plot)


def _eval_on_ray(
    address: str,
    workers: int,
    path: str,
    exported: bool,
    episodes: int,
    seed: int,
    envs: int,
    stochastic: bool,
    checkpoint: Path | None,
    backend: Backend,
    on_progress: Callable[[int], None],
) -> tuple[str, Any]:
    """The episodes played in shards by ``workers`` actors of the cluster at ``address``
    (``on_progress``: episodes done, as shards come back)."""
    from mdrlbt.cluster import ClusterError, connect
    from mdrlbt.cluster.connection import disconnect
    from mdrlbt.cluster.sharded_eval import EvalTarget, evaluate_on_ray
    from mdrlbt.dsl.diagnostics import DiagnosticError
    from mdrlbt.export.manifest import ExportedFolderError
    from mdrlbt.rl.errors import CheckpointError
    from mdrlbt.training.run_dir import RunDirError

    target = EvalTarget(
        str(Path(path).resolve()), seed, envs, not stochastic,
        None if checkpoint is None else str(checkpoint.resolve()), backend is Backend.ONNX,
        exported,
    )  # fmt: skip
    try:
        ray = connect(address, num_cpus=workers)
        return evaluate_on_ray(ray, target, episodes, workers, on_progress)
    except ClusterError as error:
        refuse("eval", str(error))
    except DiagnosticError as error:
        exit_invalid(error.diagnostics)
    except (CheckpointError, RunDirError, ExportedFolderError) as error:
        refuse("eval", str(error))
    finally:
        disconnect()


def render_command(
    tree: Annotated[
        Path, typer.Argument(help=TREE_OR_RUN_HELP, metavar="TREE_OR_RUN", callback=tree_path)
    ],
    out: Annotated[Path, typer.Option("--out", "-o", help="GIF to write.")] = Path("episode.gif"),
    seed: Annotated[
        int,
        typer.Option("--seed", min=0, max=SEED_MAX, help="Seed of the episode's placement."),
    ] = 0,
    checkpoint: Annotated[
        str | None, typer.Option("--checkpoint", metavar="STEP|FILE", help=CHECKPOINT_HELP)
    ] = None,
    record: Annotated[
        Path | None,
        typer.Option("--record", help="Also write the episode as a recording (.mdrlrec)."),
    ] = None,
) -> None:
    """Draw one episode of a tree or a trained run from above as an animated GIF (and with
    --record write it as a recording for 'mdrlbt view')."""
    from mdrlbt.dsl.diagnostics import DiagnosticError
    from mdrlbt.evaluation.episode_gif import render_episode
    from mdrlbt.rl.errors import CheckpointError
    from mdrlbt.training.run_dir import RunDirError

    _check_output("render", out, "--out", ANIMATION_SUFFIXES)
    _check_output("render", record, "--record")
    path, chosen = run_target("render", tree, checkpoint)
    try:
        trace, renderer = render_episode(path, out, seed, chosen, record)
    except DiagnosticError as error:
        exit_invalid(error.diagnostics)
    except (CheckpointError, RunDirError) as error:
        refuse("render", str(error))
    typer.echo(
        f"{out}: {len(trace.times)} frames, {trace.times[-1]:.1f} s, score {trace.score:.1f} "
        f"({renderer})"
    )


def register(app: typer.Typer) -> None:
    app.command("eval")(eval_command)
    app.command("render")(render_command)
