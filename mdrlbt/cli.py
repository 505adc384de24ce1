"""The ``mdrlbt`` command line: validate, show, convert, schema, tick (and commands added by
other modules: train, eval, render, plot, experiment).

Importing this module loads typer and nothing heavy: every command imports what it needs
when it runs, so ``mdrlbt validate`` never loads torch or mujoco.

Adding a command: write a module among ``COMMAND_MODULES`` with a function
``register(app: typer.Typer) -> None`` that adds its commands (``@app.command()``) and
imports torch, mujoco and the like inside the command functions, not at module level.

Exit codes, the same for every command (``mdrlbt.exit_codes``): 0 success, 1 an internal
error (one line; ``--debug`` shows the traceback), 2 invalid input (diagnostics printed) or
usage error, 130 interrupted (Ctrl-C).
"""

from __future__ import annotations

import importlib
import importlib.util
import json
import sys
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from mdrlbt import exit_codes
from mdrlbt.cli_files import check_output, same_file, write_output

if TYPE_CHECKING:
    from mdrlbt.dsl.diagnostics import Diagnostic
    from mdrlbt.dsl.model import TreeDocument

COMMAND_MODULES = (
    "mdrlbt.cli_sim",
    "mdrlbt.commands.train",
    "mdrlbt.commands.evaluate",
    "mdrlbt.commands.render",
    "mdrlbt.commands.plot",
    "mdrlbt.commands.experiment",
)
EXIT_INVALID = exit_codes.INVALID  # the commands of this module say it this way

SCENARIO_HELP = (
    "A tree's 'scenario:' is a built-in scenario's name (fire_rescue_1, fire_rescue_2, "
    "fire_rescue_3, coins_2d) or a path to a scenario of your own: a folder holding "
    "task.yaml and the scene.xml it names (or the task.yaml itself). A path holds a '/' or "
    "starts with '.' (scenario: ./my_arena), and a relative path is read from the tree "
    "file's folder, as includes are; a bare name never means a folder of the working "
    "directory."
)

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


class OutputFormat(StrEnum):
    TEXT = "text"
    JSON = "json"


class TreeFormat(StrEnum):
    YAML = "yaml"
    XML = "xml"


@app.callback()
def _options(
    debug: Annotated[bool, typer.Option("--debug", help="Show tracebacks of errors.")] = False,
) -> None:
    """Behavior trees with deep-RL learning nodes (MDRL-BT), trained in MuJoCo scenes."""


def _print_diagnostics(diagnostics: list[Diagnostic], err: bool) -> None:
    for diagnostic in diagnostics:
        typer.echo(str(diagnostic), err=err)


def _load(path: Path) -> TreeDocument:
    """The document at ``path``, or its diagnostics on stderr and exit code 2."""
    from mdrlbt.dsl.loader import has_errors, read_document

    doc, diagnostics = read_document(str(path))
    if doc is None or has_errors(diagnostics):
        _print_diagnostics(diagnostics, err=True)
        raise typer.Exit(EXIT_INVALID)
    _print_diagnostics(diagnostics, err=True)  # warnings
    return doc


def _file_diagnostics(path: str) -> list[Diagnostic]:
    from mdrlbt.dsl.loader import has_errors, read_document

    doc, diagnostics = read_document(path)
    if doc is None or has_errors(diagnostics):
        return diagnostics
    from mdrlbt.compiler import check
    from mdrlbt.sim.tree_checks import scenario_checks

    return diagnostics + check(doc) + scenario_checks(doc)


@app.command()
def validate(
    files: Annotated[list[Path], typer.Argument(help="Tree files (.yaml, .yml, .xml).")],
    output: Annotated[
        OutputFormat, typer.Option("--format", help="text: file:line:col lines; json: a list.")
    ] = OutputFormat.TEXT,
) -> None:
    """Check tree files: print every problem as file:line:col; exit 2 if any is an error.

    Also checks what each tree reads: its includes, its scenario's task.yaml and scene.xml."""
    from mdrlbt.dsl.loader import has_errors

    # a file is ok only if nothing it reads (its includes, its scenario's files) has an error
    per_file = [_file_diagnostics(str(path)) for path in files]
    found = [d for diagnostics in per_file for d in diagnostics]
    if output is OutputFormat.JSON:
        typer.echo(json.dumps([d.as_json() for d in found], indent=2))
    else:
        for path, diagnostics in zip(files, per_file, strict=True):
            _print_diagnostics(diagnostics, err=False)
            if not has_errors(diagnostics):
                typer.echo(f"{path}: ok")
    if has_errors(found):
        raise typer.Exit(EXIT_INVALID)


@app.command()
def show(
    file: Annotated[Path, typer.Argument(help="A tree file.")],
    dot: Annotated[Path | None, typer.Option("--dot", help="Also write Graphviz DOT here.")] = None,
) -> None:
    """Draw the tree in the terminal, learning nodes highlighted with their brain."""
    from rich.console import Console

    from mdrlbt.display import dot_graph, rich_tree

    if dot is not None:
        check_output(dot, "--dot")
    doc = _load(file)
    Console().print(rich_tree(doc))
    if dot is not None:
        write_output(dot, dot_graph(doc))


@app.command()
def convert(
    file: Annotated[Path, typer.Argument(help="A tree file.")],
    to: Annotated[
        TreeFormat | None, typer.Option("--to", help="Target format (default: from -o).")
    ] = None,
    out: Annotated[Path | None, typer.Option("-o", "--output", help="Output file.")] = None,
    in_place: Annotated[
        bool,
        typer.Option(
            "--in-place", help="Allow writing over the input (without -o: rewrite the input)."
        ),
    ] = False,
) -> None:
    """Convert between YAML and BehaviorTree.CPP XML without loss (includes are inlined).

    The output never replaces a file the tree was read from unless --in-place is given."""
    from mdrlbt.dsl.convert import write_document
    from mdrlbt.dsl.diagnostics import DiagnosticError
    from mdrlbt.dsl.loader import tree_format

    if in_place and out is None:
        out = file
    target = to.value if to is not None else tree_format(str(out)) if out is not None else None
    if target is None:
        raise typer.BadParameter(
            "give --to yaml or --to xml (or -o with a .yaml/.xml name)", param_hint="--to"
        )
    if out is not None:
        check_output(out, "-o")
    doc = _load(file)
    if out is not None:
        sources = [str(file), *doc.includes]
        overwritten = next((source for source in sources if same_file(out, source)), None)
        if overwritten is not None and not in_place:
            raise typer.BadParameter(
                f"{out} is the input file {overwritten}; pass --in-place to write over it",
                param_hint="-o",
            )
        written_format = tree_format(str(out))
        if overwritten is not None and written_format not in (None, target):
            raise typer.BadParameter(
                f"the name {out} says {written_format.upper()}: --in-place would write "
                f"{target.upper()} into it",
                param_hint="--to",
            )
    try:
        text = write_document(doc, target)
    except DiagnosticError as error:
        _print_diagnostics(error.diagnostics, err=True)
        raise typer.Exit(EXIT_INVALID) from None
    if out is None:
        typer.echo(text, nl=False)
    else:
        write_output(out, text)


@app.command()
def schema(
    out: Annotated[Path | None, typer.Option("-o", "--output", help="Output file.")] = None,
) -> None:
    """Print the JSON Schema (draft 2020-12) of the YAML tree format for editors."""
    from mdrlbt.bt.registry import default_registry
    from mdrlbt.dsl.schema import tree_schema

    if out is not None:
        check_output(out, "-o")
    text = json.dumps(tree_schema(default_registry()), indent=2) + "\n"
    if out is None:
        typer.echo(text, nl=False)
    else:
        write_output(out, text)


def _blackboard_entries(entries: list[str]) -> dict[str, object]:
    from mdrlbt.dsl.scalars import construct, resolve_plain

    values: dict[str, object] = {}
    for entry in entries:
        key, sep, text = entry.partition("=")
        if not sep or not key:
            raise typer.BadParameter(f"'{entry}' is not key=value", param_hint="--blackboard")
        values[key] = construct(resolve_plain(text), text)
    return values


@app.command()
def tick(
    file: Annotated[Path, typer.Argument(help="A tree of logic-only nodes.")],
    ticks: Annotated[int, typer.Option("--ticks", min=1, help="How many ticks.")] = 1,
    period_ms: Annotated[
        float,
        typer.Option("--period-ms", min=0.0, help="Simulated milliseconds between two ticks."),
    ] = 100.0,
    blackboard: Annotated[
        list[str] | None,
        typer.Option("--blackboard", "-b", help="Initial entry key=value (YAML scalar rules)."),
    ] = None,
    as_json: Annotated[
        bool, typer.Option("--json", help="Print {ticks: [...], diagnostics: [...]}.")
    ] = False,
) -> None:
    """Tick the main tree against a simulated clock; print the root's status after each tick.

    The clock starts at 0 s and moves --period-ms after each tick, so Sleep, Delay and
    Timeout run the same way every time. A runtime error stops the run with exit code 2."""
    from mdrlbt.bt.blackboard import Blackboard
    from mdrlbt.cli_tick import prepare_ticks, run_ticks

    entries = _blackboard_entries(blackboard or [])
    doc, blueprint, diagnostics = prepare_ticks(str(file))
    if doc is None or blueprint is None:
        if as_json:
            typer.echo(json.dumps(_tick_report([], diagnostics), indent=2))
        else:
            _print_diagnostics(diagnostics, err=True)
        raise typer.Exit(EXIT_INVALID)
    if not as_json:
        _print_diagnostics(diagnostics, err=True)  # warnings, before a tick that may not return
    board = Blackboard()
    for key, value in entries.items():
        board.set(key, value)
    records, problem = run_ticks(doc, blueprint, board, ticks, period_ms)
    if as_json:
        found = diagnostics if problem is None else [*diagnostics, problem]
        typer.echo(json.dumps(_tick_report(records, found), indent=2))
    else:
        for record in records:
            typer.echo(str(record))
        if problem is not None:
            typer.echo(str(problem), err=True)
    if problem is not None:
        raise typer.Exit(EXIT_INVALID)


def _tick_report(records: list, diagnostics: list[Diagnostic]) -> dict[str, object]:
    return {
        "ticks": [record.as_json() for record in records],
        "diagnostics": [d.as_json() for d in diagnostics],
    }


_registered: list[str] = []


def _register_command_modules() -> None:
    if _registered:
        return
    _registered.append("done")
    for name in COMMAND_MODULES:
        try:
            found = importlib.util.find_spec(name)
        except ModuleNotFoundError:
            found = None
        if found is not None:
            importlib.import_module(name).register(app)


def main(argv: list[str] | None = None) -> None:
    """The console script: runs a command and turns every failure into an exit code."""
    from mdrlbt.dsl.diagnostics import DiagnosticError

    args = sys.argv[1:] if argv is None else argv
    debug = "--debug" in args
    try:
        _register_command_modules()
        app(args=args, prog_name="mdrlbt")  # exits itself: 0, 2 for usage, a command's code
    except DiagnosticError as error:
        _print_diagnostics(error.diagnostics, err=True)
        sys.exit(exit_codes.INVALID)
    except KeyboardInterrupt:  # Ctrl-C outside a command's own handling
        typer.echo("mdrlbt: interrupted", err=True)
        sys.exit(exit_codes.INTERRUPTED)
    except Exception as error:  # any failure: one line for users, the traceback with --debug
        if debug:
            raise
        first_line = str(error).splitlines()[0] if str(error) else ""
        typer.echo(f"mdrlbt: error: {type(error).__name__}: {first_line}", err=True)
        typer.echo("(run with --debug to see the traceback)", err=True)
        sys.exit(exit_codes.FAILED)


if __name__ == "__main__":
    main()
