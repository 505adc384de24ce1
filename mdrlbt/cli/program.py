"""The ``mdrlbt`` program: its typer app, where every command's module registers itself,
and :func:`main`, the console script, which turns every failure into an exit code.

Importing this module loads typer and nothing heavy: every command imports what it needs
when it runs, so ``mdrlbt validate`` never loads torch or mujoco.

Adding a command: write a module in this package with a function
``register(app: typer.Typer) -> None`` that adds its commands (``@app.command()``), import
torch, mujoco and the like inside the command functions, not at module level, and add the
module to ``COMMAND_MODULES``.

Exit codes, the same for every command (``mdrlbt.exit_codes``): 0 success, 1 an internal
error (one line; ``--debug`` shows the traceback), 2 invalid input (diagnostics printed) or
usage error, 130 interrupted (Ctrl-C).
"""

from __future__ import annotations

import sys
from typing import Annotated

import typer

from mdrlbt import exit_codes
from mdrlbt.cli import (
    builtin_commands,
    eval_render,
    experiment,
    export,
    plot,
    recordings,
    tick,
    train,
    tree_commands,
)
from mdrlbt.cli.messages import print_diagnostics

SCENARIO_HELP = (
    "A tree's 'scenario:' is a built-in scenario's name (fire_rescue_1, fire_rescue_2, "
    "fire_rescue_3, coins_2d) or a path to a scenario of your own: a folder holding "
    "task.yaml and the scene.xml it names (or the task.yaml itself). A path holds a '/' or "
    "starts with '.' (scenario: ./my_arena), and a relative path is read from the tree "
    "file's folder, as includes are; a bare name never means a folder of the working "
    "directory."
)

COMMAND_MODULES = (
    tree_commands,
    tick,
    eval_render,
    recordings,
    train,
    plot,
    experiment,
    export,
    builtin_commands,
)
"""In the order ``mdrlbt --help`` lists their commands."""

app = typer.Typer(
    name="mdrlbt",
    help="Behavior trees with deep-RL learning nodes (MDRL-BT), trained in MuJoCo scenes.\n\n"
    + SCENARIO_HELP
    + "\n\nExit codes: 0 ok, 1 internal error (--debug shows it), 2 bad input or usage, "
    "130 interrupted.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


@app.callback()
def _options(
    debug: Annotated[bool, typer.Option("--debug", help="Show tracebacks of errors.")] = False,
) -> None:
    """Behavior trees with deep-RL learning nodes (MDRL-BT), trained in MuJoCo scenes."""


for _module in COMMAND_MODULES:
    _module.register(app)


def main(argv: list[str] | None = None) -> None:
    """The console script: runs a command and turns every failure into an exit code."""
    from mdrlbt.dsl.diagnostics import DiagnosticError

    args = sys.argv[1:] if argv is None else argv
    debug = "--debug" in args
    try:
        app(args=args, prog_name="mdrlbt")  # exits itself: 0, 2 for usage, a command's code
    except DiagnosticError as error:
        print_diagnostics(error.diagnostics)
        sys.exit(exit_codes.INVALID)
    except KeyboardInterrupt:  # Ctrl-C outside a command's own handling
        typer.echo("mdrlbt: interrupted", err=True)
        sys.exit(exit_codes.INTERRUPTED)
    except Exception as error:  # any failure: one line for users, the traceback with --debug
        if debug:
            raise
        typer.echo(f"mdrlbt: error: {_one_line(error)}", err=True)
        typer.echo("(run with --debug to see the traceback)", err=True)
        sys.exit(exit_codes.FAILED)


def _one_line(error: Exception) -> str:
    """What failed, in one line: a file the system refused as the path and the system's
    reason (disk full, permission), anything else as its kind and first line."""
    if isinstance(error, OSError) and error.filename is not None and error.strerror:
        return f"{error.filename}: {error.strerror}"
    first_line = str(error).splitlines()[0] if str(error) else ""
    return f"{type(error).__name__}: {first_line}"
