"""Output files of the ``mdrlbt`` commands: checked before any work, written whole.

A path that cannot be written (a directory, a folder that does not exist) is a usage error
before the command starts; a write that fails midway leaves the old file whole (the text
goes to a temporary file beside it first), and is one line with exit code 2.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import typer

from mdrlbt import exit_codes
from mdrlbt.output_paths import OutputPathError, check_output_file


def same_file(a: Path, b: str | Path) -> bool:
    """Whether two paths name one file (through links, ``..`` or another spelling)."""
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist (yet)
        return a.resolve() == Path(b).resolve()


def check_output(path: Path, option: str) -> None:
    """A usage error, before any work, for an output path that cannot be written."""
    try:
        check_output_file(path, option)
    except OutputPathError as error:
        raise typer.BadParameter(error.reason, param_hint=option) from None


def write_output(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file beside it, so that a failed
    write leaves the old file whole (``convert --in-place`` writes over its input); a
    device or a pipe (``-o /dev/stdout``) is written into, never replaced. A failure is one
    line and exit code 2."""
    try:
        if path.exists() and not path.is_file():  # /dev/stdout, a pipe: write into it
            with open(path, "w", encoding="utf-8") as stream:
                stream.write(text)
            return
        target = path.resolve() if path.is_symlink() else path  # a link keeps pointing there
        handle, temporary = tempfile.mkstemp(
            dir=target.parent, prefix=f".{target.name}.", suffix=".tmp"
        )
        try:
            with os.fdopen(handle, "w", encoding="utf-8") as stream:
                stream.write(text)
            if target.exists():
                os.chmod(temporary, target.stat().st_mode & 0o7777)
            os.replace(temporary, target)
        except BaseException:
            Path(temporary).unlink(missing_ok=True)
            raise
    except OSError as error:
        typer.echo(f"mdrlbt: error: cannot write {path}: {error.strerror or error}", err=True)
        raise typer.Exit(exit_codes.INVALID) from None
