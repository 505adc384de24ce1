"""``mdrlbt plot``: training curves of one or more runs in one PNG (the paper's Figure 8)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from mdrlbt.cli import blas_threads  # noqa: F401  (before numpy loads)
from mdrlbt.cli.messages import refuse


def plot_command(
    runs: Annotated[list[Path], typer.Argument(help="Run directories (with metrics.csv).")],
    out: Annotated[Path, typer.Option("--out", "-o", help="PNG to write.")] = Path("curves.png"),
) -> None:
    """Plot mean episode score and each brain's mean reward against training steps."""
    from mdrlbt.output_paths import IMAGE_SUFFIXES, OutputPathError, check_output_file
    from mdrlbt.training.curves import MetricsError, plot_curves, read_curves

    try:
        check_output_file(out, "--out", IMAGE_SUFFIXES)
        curves = [read_curves(run) for run in runs]
    except (MetricsError, OutputPathError) as error:
        refuse("plot", str(error))
    plot_curves(curves, out)
    typer.echo(f"{out}: curves of {', '.join(c.label for c in curves)}")


def register(app: typer.Typer) -> None:
    app.command("plot")(plot_command)
