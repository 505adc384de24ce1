"""Reading a tree file's (or a scenario file's) text safely: every way a file can be
unreadable becomes a diagnostic.

A tree file is UTF-8 text. Anything else (a directory, a device, a binary file, a file of
more than ``MAX_FILE_BYTES``, bytes that are not UTF-8) is refused before any parser sees it, so a
parser never hangs on ``/dev/zero`` or spends minutes on a log file given by mistake.
"""

from __future__ import annotations

import bisect
import os
import stat
from dataclasses import dataclass, field
from typing import NoReturn

from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, SourcePos

MAX_FILE_BYTES = 16 * 1024 * 1024
"""Tree files are a few KiB, a big generated one a few MiB. libyaml's C parser reads YAML at
~2.5 MiB/s and expat XML faster, so a file at this bound reads in seconds; anything larger is
a file given by mistake. (Without ``ruamel.yaml.clib`` the pure YAML parser reads ~50 KiB/s:
see :mod:`mdrlbt.dsl.yaml_parse`.)"""

UTF8_BOM = "\ufeff"


@dataclass(slots=True)
class SourceText:
    """A file's decoded text with a table of line starts, to turn offsets into positions."""

    path: str
    text: str
    line_starts: list[int] = field(default_factory=list)

    def __post_init__(self) -> None:
        if not self.line_starts:
            starts = [0]
            find = self.text.find
            index = find("\n")
            while index != -1:
                starts.append(index + 1)
                index = find("\n", index + 1)
            self.line_starts = starts

    def pos_at(self, offset: int) -> SourcePos:
        """The 1-based line and column of character ``offset``."""
        offset = max(0, min(offset, len(self.text)))
        line = bisect.bisect_right(self.line_starts, offset) - 1
        return SourcePos(self.path, line + 1, offset - self.line_starts[line] + 1)

    def offset_of(self, line: int, column: int) -> int:
        """The offset of a 1-based ``line`` and ``column``."""
        line = max(1, min(line, len(self.line_starts)))
        return min(self.line_starts[line - 1] + column - 1, len(self.text))


def _fail(where: str | SourcePos, message: str, hint: str, code: str) -> NoReturn:
    pos = where if isinstance(where, SourcePos) else SourcePos(where, 1, 1)
    raise DiagnosticError([Diagnostic(pos, message, hint, code)])


def _pos_after(path: str, good_prefix: bytes) -> SourcePos:
    prefix = good_prefix.decode("utf-8", errors="replace")
    return SourceText(path, prefix).pos_at(len(prefix))


@dataclass(frozen=True, slots=True)
class FileKind:
    """How hints name the files being read: ``TREE_FILES``, a scenario's task or scene."""

    singular: str
    plural: str
    suffixes: str
    expected: str


TREE_FILES = FileKind(
    "a tree file", "tree files", ".yaml, .yml or .xml", "a .yaml, .yml or .xml file"
)


def decode_source(path: str, data: bytes, kind: FileKind = TREE_FILES) -> SourceText:
    """Decode ``data`` as UTF-8 (a leading byte-order mark is dropped) or raise."""
    if b"\x00" in data:
        pos = _pos_after(path, data[: data.index(b"\x00")])
        _fail(
            pos,
            "binary file: it contains a NUL byte",
            f"{kind.plural} are UTF-8 text ({kind.suffixes})",
            "source.binary",
        )
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        _fail(
            _pos_after(path, data[: error.start]),
            f"invalid UTF-8: byte 0x{data[error.start]:02x} cannot start or continue a character",
            "save the file as UTF-8",
            "source.encoding",
        )
    if text.startswith(UTF8_BOM):
        text = text[1:]
    return SourceText(path, text)


def read_source(path: str, kind: FileKind = TREE_FILES) -> SourceText:
    """Read and decode the file at ``path``; raise ``DiagnosticError`` if it cannot be used."""
    try:
        info = os.stat(path)
    except FileNotFoundError:
        _fail(path, "file not found", "check the path", "source.missing")
    except OSError as error:
        _fail(
            path, f"cannot read the file: {error.strerror}", "check the path", "source.unreadable"
        )
    if stat.S_ISDIR(info.st_mode):
        _fail(
            path,
            f"is a directory, not {kind.singular}",
            f"give {kind.expected}",
            "source.dir",
        )
    if not stat.S_ISREG(info.st_mode):
        _fail(path, "not a regular file", f"give {kind.expected}", "source.special")
    if info.st_size > MAX_FILE_BYTES:
        _fail(
            path,
            f"file too large: {info.st_size} bytes",
            f"{kind.plural} are limited to {MAX_FILE_BYTES} bytes",
            "source.size",
        )
    try:
        with open(path, "rb") as handle:
            data = handle.read(MAX_FILE_BYTES + 1)
    except OSError as error:
        _fail(
            path, f"cannot read the file: {error.strerror}", "check the path", "source.unreadable"
        )
    if len(data) > MAX_FILE_BYTES:
        _fail(
            path,
            "file too large: more than the limit",
            f"{kind.plural} are limited to {MAX_FILE_BYTES} bytes",
            "source.size",
        )
    return decode_source(path, data, kind)
