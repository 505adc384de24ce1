"""Output paths checked before a command starts its work, so that an evaluation of an hour
does not end in "No such file or directory". The one home of the rule:
``mdrlbt.cli.output_files`` turns these errors into usage errors, the simulation commands
into one line each.

Imports only the standard library: ``show``, ``convert`` and ``schema`` use it too.
"""

from __future__ import annotations

import os
from pathlib import Path


class OutputPathError(Exception):
    """An output path that cannot be written: ``reason`` says why, the message adds the
    option it was given to."""

    def __init__(self, option: str, reason: str) -> None:
        self.option = option
        self.reason = reason
        super().__init__(f"{option}: {reason}")


def _nearest_existing(path: Path) -> Path:
    for parent in path.absolute().parents:
        if parent.exists():
            return parent
    return Path("/")


IMAGE_SUFFIXES = (".png", ".svg", ".pdf")
"""Names a figure (a plot of curves or distributions) can be written to: matplotlib chooses
the format by the suffix."""
ANIMATION_SUFFIXES = (".gif", ".png", ".webp")
"""Names an episode's animation can be written to: Pillow chooses the format by the suffix
(an animated PNG or WebP besides GIF)."""


def check_output_file(path: Path, option: str, suffixes: tuple[str, ...] = ()) -> None:
    """``path`` is a file this process can create or replace (its folder exists); with
    ``suffixes``, its name ends in one of them (the writer chooses the format by it)."""
    if path.is_dir():
        raise OutputPathError(option, f"{path} is a directory; give a file name")
    if suffixes and path.suffix.lower() not in suffixes:
        listed = ", ".join(suffixes[:-1]) + f" or {suffixes[-1]}"
        raise OutputPathError(option, f"{path} names no format to write; end it in {listed}")
    folder = path.parent
    if not folder.exists():
        raise OutputPathError(option, f"folder {folder} does not exist")
    if not folder.is_dir():
        raise OutputPathError(option, f"{folder} is not a folder")
    if not os.access(path if path.exists() else folder, os.W_OK):
        raise OutputPathError(option, f"{path} cannot be written (permission)")


def check_output_dir(path: Path, option: str) -> None:
    """``path`` is a folder that exists and is writable, or one that can be created."""
    if path.exists():
        if not path.is_dir():
            raise OutputPathError(option, f"{path} is a file, not a folder")
        if not os.access(path, os.W_OK | os.X_OK):
            raise OutputPathError(option, f"{path} cannot be written (permission)")
        return
    existing = _nearest_existing(path)
    if not existing.is_dir():
        raise OutputPathError(option, f"{existing} is a file, not a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise OutputPathError(option, f"{path} cannot be made ({existing} is not writable)")
