"""``mdrlbt trace`` and ``mdrlbt view``: what was recorded (``eval --record``, ``render``,
``tick --record``), as a Groot2 trace or as a page for the browser.

Both read only the recording (numpy and the standard library): neither imports torch nor
mujoco. A file that is not a recording, or an episode it does not hold, is one line and
exit code 2.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from mdrlbt.cli.messages import refuse
from mdrlbt.cli.output_files import check_output

if TYPE_CHECKING:
    from mdrlbt.recording.format import Recording

RECORDINGS_DIR = "recordings"
"""Where ``eval --record`` writes in a run directory."""


def find_recording(command: str, source: Path) -> Path:
    """``source`` itself, or for a run directory its newest recording."""
    from mdrlbt.recording.format import SUFFIX

    if not source.is_dir():
        if not source.exists():
            refuse(command, f"{source} does not exist")
        return source
    found = sorted(
        (source / RECORDINGS_DIR).glob(f"*{SUFFIX}"), key=lambda path: path.stat().st_mtime
    )
    if not found:
        refuse(
            command,
            f"{source} holds no recording ({RECORDINGS_DIR}/*{SUFFIX}); make one with "
            f"'mdrlbt eval {source} --record 16'",
        )
    return found[-1]


def _read(command: str, path: Path) -> Recording:
    from mdrlbt.recording.format import RecordingError, read_recording

    try:
        return read_recording(path)
    except RecordingError as error:
        refuse(command, str(error))


def trace_command(
    recording: Annotated[Path, typer.Argument(help="A recording (.mdrlrec) or a run directory.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="The trace to write (.btlog).")],
    episode: Annotated[
        int | None,
        typer.Option("--episode", help="The evaluation episode (default: the first recorded)."),
    ] = None,
) -> None:
    """Write one recorded episode as a BehaviorTree.CPP FileLogger2 trace (.btlog), which
    Groot2 replays."""
    from mdrlbt.recording.btlog import write_btlog
    from mdrlbt.recording.format import RecordingError

    if out.suffix != ".btlog":
        raise typer.BadParameter("Groot2 opens only files ending in .btlog", param_hint="--out")
    check_output(out, "--out")
    path = find_recording("trace", recording)
    loaded = _read("trace", path)
    if not loaded.episodes:
        refuse("trace", f"{path} holds no episode")
    try:
        chosen = loaded.episodes[0] if episode is None else loaded.episode(episode)
    except RecordingError as error:
        refuse("trace", f"{path}: {error}")
    write_btlog(loaded, chosen, out)
    typer.echo(
        f"wrote {out}: episode {chosen.index}, {chosen.tr_uid.shape[0]} transitions of "
        f"{len(loaded.nodes)} nodes"
    )


def view_command(
    recording: Annotated[Path, typer.Argument(help="A recording (.mdrlrec) or a run directory.")],
    out: Annotated[
        Path, typer.Option("--out", "-o", help="The page to write (one HTML file).")
    ] = Path("view.html"),
) -> None:
    """Write the recorded episodes as one HTML page that opens from disk (no server, no
    network): the tree coloured by status, the arena, a timeline and each node's brain."""
    from mdrlbt.recording.viewer import write_view

    check_output(out, "--out")
    path = find_recording("view", recording)
    loaded = _read("view", path)
    if not loaded.episodes:
        refuse("view", f"{path} holds no episode")
    write_view(loaded, out)
    typer.echo(
        f"wrote {out}: {len(loaded.episodes)} episodes of {loaded.tree}; open it in a browser"
    )


def register(app: typer.Typer) -> None:
    app.command("trace")(trace_command)
    app.command("view")(view_command)
