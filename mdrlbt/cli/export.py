"""The ``export`` command: a trained run's brains as ONNX files in ML-Agents' layout, its
tree as BehaviorTree.CPP v4 XML and a ``manifest.json`` (``mdrlbt.export``). onnx, torch
and mujoco load when it runs."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from mdrlbt.cli import blas_threads  # noqa: F401  (before numpy loads)
from mdrlbt.cli.eval_render import CHECKPOINT_HELP, run_target
from mdrlbt.cli.messages import exit_invalid, refuse


def export_command(
    run: Annotated[Path, typer.Argument(help="A training run directory.", metavar="RUN")],
    out: Annotated[Path, typer.Option("--out", "-o", help="The folder to write (new, or empty).")],
    checkpoint: Annotated[
        str | None, typer.Option("--checkpoint", metavar="STEP|FILE", help=CHECKPOINT_HELP)
    ] = None,
) -> None:
    """Write a trained run's brains (one .onnx each, ML-Agents' tensor names and layout,
    normalization folded in), its tree (BehaviorTree.CPP v4 XML) and manifest.json."""
    from mdrlbt.dsl.diagnostics import DiagnosticError
    from mdrlbt.output_paths import OutputPathError, check_output_dir
    from mdrlbt.rl.errors import CheckpointError
    from mdrlbt.training.run_dir import CONFIG_FILE, RunDirError

    path, chosen = run_target("export", run, checkpoint)
    if not (Path(path) / CONFIG_FILE).is_file():
        refuse("export", f"{path} is not a training run directory (no {CONFIG_FILE})")
    try:
        check_output_dir(out, "--out")
    except OutputPathError as error:
        refuse("export", str(error))
    if out.is_dir() and any(out.iterdir()):
        refuse("export", f"--out: {out} is not empty; give a new or empty folder")
    from mdrlbt.export.exporter import export_run

    try:
        exported = export_run(Path(path), out, chosen)
    except DiagnosticError as error:
        exit_invalid(error.diagnostics)
    except (CheckpointError, RunDirError) as error:
        refuse("export", str(error))
    for file in exported.files:
        typer.echo(str(file))


def register(app: typer.Typer) -> None:
    app.command("export")(export_command)
