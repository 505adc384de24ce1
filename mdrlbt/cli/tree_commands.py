"""The commands that read and write tree files: ``validate``, ``show``, ``convert`` and
``schema``. None of them loads torch or mujoco: what they need is imported when they run."""

from __future__ import annotations

import json
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from mdrlbt import exit_codes
from mdrlbt.cli.builtin_commands import is_builtin, tree_path, tree_paths
from mdrlbt.cli.messages import exit_invalid, print_diagnostics, refuse
from mdrlbt.cli.output_files import check_output, same_file, write_output

if TYPE_CHECKING:
    from mdrlbt.dsl.diagnostics import Diagnostic
    from mdrlbt.dsl.model import TreeDocument


class OutputFormat(StrEnum):
    TEXT = "text"
    JSON = "json"


class TreeFormat(StrEnum):
    YAML = "yaml"
    XML = "xml"


def _load(path: Path) -> TreeDocument:
    """The document at ``path``, or its diagnostics on stderr and exit code 2."""
    from mdrlbt.dsl.loader import has_errors, read_document

    doc, diagnostics = read_document(str(path))
    if doc is None or has_errors(diagnostics):
        exit_invalid(diagnostics)
    print_diagnostics(diagnostics)  # warnings
    return doc


def _file_diagnostics(path: str) -> list[Diagnostic]:
    from mdrlbt.dsl.loader import has_errors, read_document

    doc, diagnostics = read_document(path)
    if doc is None or has_errors(diagnostics):
        return diagnostics
    from mdrlbt.compiler import check
    from mdrlbt.compiler.scenario_checks import scenario_checks

    return diagnostics + check(doc) + scenario_checks(doc)


def validate(
    files: Annotated[
        list[Path],
        typer.Argument(help="Tree files (.yaml, .yml, .xml).", callback=tree_paths),
    ],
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
            print_diagnostics(diagnostics, err=False)
            if not has_errors(diagnostics):
                typer.echo(f"{path}: ok")
    if has_errors(found):
        raise typer.Exit(exit_codes.INVALID)


def show(
    file: Annotated[Path, typer.Argument(help="A tree file.", callback=tree_path)],
    dot: Annotated[Path | None, typer.Option("--dot", help="Also write Graphviz DOT here.")] = None,
) -> None:
    """Draw the tree in the terminal, learning nodes highlighted with their brain."""
    from rich.console import Console

    from mdrlbt.cli.tree_drawing import dot_graph, rich_tree
    from mdrlbt.node_kinds import default_registry

    if dot is not None:
        check_output(dot, "--dot")
    doc = _load(file)
    learning = [node_type.name for node_type in default_registry() if node_type.learning]
    Console().print(rich_tree(doc, learning))
    if dot is not None:
        write_output(dot, dot_graph(doc, learning))


def convert(
    file: Annotated[Path, typer.Argument(help="A tree file.", callback=tree_path)],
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
    from mdrlbt.bt.registry import Category
    from mdrlbt.compiler.tree_nodes_model import declared_models, without_generated_models
    from mdrlbt.dsl.convert import write_document
    from mdrlbt.dsl.diagnostics import DiagnosticError
    from mdrlbt.dsl.loader import tree_format
    from mdrlbt.node_kinds import default_registry

    if in_place and is_builtin(file):
        refuse("convert", f"{file} is a built-in tree; copy it first (mdrlbt init {file.stem})")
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
    registry = default_registry()
    if target == "xml":
        models = declared_models(doc, registry)
    else:
        doc, models = without_generated_models(doc, registry), None
    try:
        decorators = registry.names_of(Category.DECORATOR)
        text = write_document(doc, target, decorators, models)
    except DiagnosticError as error:
        exit_invalid(error.diagnostics)
    if out is None:
        typer.echo(text, nl=False)
    else:
        write_output(out, text)


def schema(
    out: Annotated[Path | None, typer.Option("-o", "--output", help="Output file.")] = None,
) -> None:
    """Print the JSON Schema (draft 2020-12) of the YAML tree format for editors."""
    from mdrlbt.compiler.schema import tree_schema
    from mdrlbt.node_kinds import default_registry

    if out is not None:
        check_output(out, "-o")
    text = json.dumps(tree_schema(default_registry()), indent=2) + "\n"
    if out is None:
        typer.echo(text, nl=False)
    else:
        write_output(out, text)


def register(app: typer.Typer) -> None:
    for command in (validate, show, convert, schema):
        app.command()(command)
