"""``mdrlbt tick``: tick a logic-only tree against a manual clock and report every tick.

The tree's clock starts at 0 and moves ``period_ms`` after each tick, so Sleep, Delay and
Timeout behave the same on every run (tick ``n`` happens at ``(n - 1) * period_ms``). An
error the runtime raises while ticking (:class:`~mdrlbt.bt.errors.TickError`: a script
reading an unset entry, a port holding text of the wrong type, a learning node outside
training) ends the run with a diagnostic at the node that raised it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from mdrlbt import exit_codes
from mdrlbt.cli.builtin_commands import tree_path
from mdrlbt.cli.limits import PERIOD_MS_MAX, TICKS_MAX
from mdrlbt.cli.messages import exit_invalid, print_diagnostics
from mdrlbt.dsl.diagnostics import Diagnostic

if TYPE_CHECKING:
    from mdrlbt.bt.blackboard import Blackboard
    from mdrlbt.bt.tree import Tree
    from mdrlbt.compiler import Blueprint
    from mdrlbt.dsl.model import TreeDocument


@dataclass(frozen=True, slots=True)
class TickRecord:
    index: int
    seconds: float
    status: str

    def __str__(self) -> str:
        return f"tick {self.index} (t={self.seconds:.3f} s): {self.status}"

    def as_json(self) -> dict[str, object]:
        return {"tick": self.index, "time": self.seconds, "status": self.status}


def _error_diagnostic(
    doc: TreeDocument, blueprint: Blueprint, tree: Tree, record: TickRecord, error: Exception
) -> Diagnostic:
    from mdrlbt.bt.error_origin import error_origin

    origin = error_origin(error)
    pos = doc.root.pos if origin is None else blueprint.nodes[tree.nodes.index(origin)].pos
    return Diagnostic(
        pos,
        f"tick {record.index} (t={record.seconds:.3f} s): {error}",
        "the tree stopped here; fix the node or give the entry with --blackboard key=value",
        "tick.runtime",
    )


def world_node_problem(doc: TreeDocument, path: str) -> Diagnostic | None:
    """A diagnostic at the first node the tree builds that needs a simulated world (a
    scenario or learning node), naming the command that runs such a tree."""
    from mdrlbt.compiler.scenario_needs import is_learning_kind, world_nodes

    needing = {id(node) for node in world_nodes(doc)}
    built = [node for node in doc.walk_expanded() if id(node) in needing]
    if not built:
        return None
    first = min(built, key=lambda node: (node.pos.file, node.pos.line, node.pos.column))
    if any(is_learning_kind(node.kind) for node in built):
        hint = f"train it with 'mdrlbt train {path}', then run it with 'mdrlbt eval RUN_DIR'"
    else:
        hint = f"run it in its scenario with 'mdrlbt eval {path}'"
    return Diagnostic(
        first.pos,
        f"{first.kind} needs a scenario: 'mdrlbt tick' runs logic-only trees",
        hint,
        "tick.scenario",
    )


def prepare_ticks(
    path: str,
) -> tuple[TreeDocument | None, Blueprint | None, list[Diagnostic]]:
    """The document and blueprint to tick, with every diagnostic found (warnings too);
    ``None`` for both when the file cannot be ticked."""
    from mdrlbt.compiler import check, compile_tree
    from mdrlbt.dsl.loader import has_errors, read_document

    doc, diagnostics = read_document(path)
    if doc is None or has_errors(diagnostics):
        return None, None, diagnostics
    diagnostics = diagnostics + check(doc)
    if has_errors(diagnostics):
        return None, None, diagnostics
    needs_world = world_node_problem(doc, path)
    if needs_world is not None:
        return None, None, [*diagnostics, needs_world]
    return doc, compile_tree(doc), diagnostics


def run_ticks(
    doc: TreeDocument,
    blueprint: Blueprint,
    blackboard: Blackboard,
    ticks: int,
    period_ms: float,
    record: Path | None = None,
) -> tuple[list[TickRecord], Diagnostic | None]:
    """Tick the main tree ``ticks`` times; the records of the ticks that completed and the
    diagnostic of the runtime error that stopped the run, if one did. With ``record`` the
    ticks are written there as a recording of one episode (a decision per tick)."""
    from mdrlbt.bt.errors import TickError
    from mdrlbt.bt.ports import ConversionError
    from mdrlbt.bt.tree import ManualClock

    clock = ManualClock()
    tree = blueprint.instantiate(blackboard=blackboard, clock=clock, report_origins=True)
    recorder = None
    if record is not None:
        from mdrlbt.recording.tree_recorder import TreeRecorder

        recorder = TreeRecorder(tree)
    records: list[TickRecord] = []
    problem = None
    for index in range(1, ticks + 1):
        clock.now = (index - 1) * period_ms / 1000.0
        if recorder is not None:
            recorder.begin(index - 1)
        try:
            status = tree.tick_once()
        except (TickError, ConversionError) as error:
            failed = TickRecord(index, clock.now, "ERROR")
            problem = _error_diagnostic(doc, blueprint, tree, failed, error)
            break
        finally:
            if recorder is not None:
                recorder.end_decision()
        records.append(TickRecord(index, clock.now, status.name))
    if recorder is not None and record is not None:
        _write_tick_recording(doc, recorder, records, problem, record)
    return records, problem


def _write_tick_recording(
    doc: TreeDocument,
    recorder: Any,
    records: list[TickRecord],
    problem: Diagnostic | None,
    out: Path,
) -> None:
    from mdrlbt.recording.format import write_recording
    from mdrlbt.recording.tree_recorder import tick_recording

    recorder.stop()
    times = [record.seconds for record in records] + ([] if problem is None else [0.0])
    if problem is not None and len(times) > 1:
        times[-1] = times[-2]
    outcome = "error" if problem is not None else (records[-1].status.lower() if records else "")
    write_recording(tick_recording(doc, doc.path, recorder, times, outcome), out)


def _blackboard_entries(entries: list[str]) -> dict[str, object]:
    from mdrlbt.dsl.scalars import construct, resolve_plain

    values: dict[str, object] = {}
    for entry in entries:
        key, sep, text = entry.partition("=")
        if not sep or not key:
            raise typer.BadParameter(f"'{entry}' is not key=value", param_hint="--blackboard")
        values[key] = construct(resolve_plain(text), text)
    return values


def tick_command(
    file: Annotated[Path, typer.Argument(help="A tree of logic-only nodes.", callback=tree_path)],
    ticks: Annotated[
        int, typer.Option("--ticks", min=1, max=TICKS_MAX, help="How many ticks.")
    ] = 1,
    period_ms: Annotated[
        float,
        typer.Option(
            "--period-ms",
            min=0.0,
            max=PERIOD_MS_MAX,
            help="Simulated milliseconds between two ticks.",
        ),
    ] = 100.0,
    blackboard: Annotated[
        list[str] | None,
        typer.Option("--blackboard", "-b", help="Initial entry key=value (YAML scalar rules)."),
    ] = None,
    as_json: Annotated[
        bool, typer.Option("--json", help="Print {ticks: [...], diagnostics: [...]}.")
    ] = False,
    record: Annotated[
        Path | None,
        typer.Option(
            "--record",
            help="Write the ticks as a recording (one episode, a decision per tick), for "
            "'mdrlbt trace' and 'mdrlbt view'.",
        ),
    ] = None,
) -> None:
    """Tick the main tree against a simulated clock; print the root's status after each tick.

    The clock starts at 0 s and moves --period-ms after each tick, so Sleep, Delay and
    Timeout run the same way every time. A runtime error stops the run with exit code 2."""
    from mdrlbt.bt.blackboard import Blackboard
    from mdrlbt.cli.output_files import check_output

    if record is not None:
        check_output(record, "--record")
    entries = _blackboard_entries(blackboard or [])
    doc, blueprint, diagnostics = prepare_ticks(str(file))
    if doc is None or blueprint is None:
        if as_json:
            typer.echo(json.dumps(_tick_report([], diagnostics), indent=2))
            raise typer.Exit(exit_codes.INVALID)
        exit_invalid(diagnostics)
    if not as_json:
        print_diagnostics(diagnostics)  # warnings, before a tick that may not return
    board = Blackboard()
    for key, value in entries.items():
        board.set(key, value)
    records, problem = run_ticks(doc, blueprint, board, ticks, period_ms, record)
    if as_json:
        found = diagnostics if problem is None else [*diagnostics, problem]
        typer.echo(json.dumps(_tick_report(records, found), indent=2))
    else:
        for record in records:
            typer.echo(str(record))
        if problem is not None:
            print_diagnostics([problem])
    if problem is not None:
        raise typer.Exit(exit_codes.INVALID)


def _tick_report(records: list, diagnostics: list[Diagnostic]) -> dict[str, object]:
    return {
        "ticks": [record.as_json() for record in records],
        "diagnostics": [d.as_json() for d in diagnostics],
    }


def register(app: typer.Typer) -> None:
    app.command("tick")(tick_command)
