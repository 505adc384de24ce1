"""What the commands print when they stop on bad input, in one place: file:line:col
diagnostics, or one line ``mdrlbt COMMAND: what is wrong``, both with exit code 2 unless a
command says otherwise (``mdrlbt.exit_codes``)."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, NoReturn

import typer

from mdrlbt import exit_codes

if TYPE_CHECKING:
    from mdrlbt.dsl.diagnostics import Diagnostic


def print_diagnostics(diagnostics: Iterable[Diagnostic], err: bool = True) -> None:
    """One line per diagnostic (``file:line:col: severity: message``), on stderr unless a
    command reports them as its output (``validate``)."""
    for diagnostic in diagnostics:
        typer.echo(str(diagnostic), err=err)


def exit_invalid(diagnostics: Iterable[Diagnostic]) -> NoReturn:
    """Print the diagnostics on stderr and stop with exit code 2."""
    print_diagnostics(diagnostics)
    raise typer.Exit(exit_codes.INVALID)


def refuse(command: str, message: str, code: int = exit_codes.INVALID) -> NoReturn:
    """Stop ``mdrlbt COMMAND`` with one line on stderr (exit code 2 unless ``code``)."""
    typer.echo(f"mdrlbt {command}: {message}", err=True)
    raise typer.Exit(code)
