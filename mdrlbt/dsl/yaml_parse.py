"""YAML text to events: libyaml's C parser when it is installed, ruamel's pure one otherwise.

Both emit the same events with the same start and end marks (0-based line, column and
character index). The C parser (``ruamel.yaml.clib``) reads ~2.5 MiB/s here, the pure one
~50 KiB/s, so a designer's big tree needs the C one. Their error messages differ, and the
pure parser's are the better ones ("expected ',' or ']', but got '}'" where libyaml says
"did not find expected ',' or ']'"): when the C parser stops at an error, the pure parser
reads the text up to the line after it, and its error is reported when it finds one there
(the same diagnostic as without the C parser). When the pure parser finds no error there,
the two parsers disagree about the file and the pure parser reads all of it.
"""

from __future__ import annotations

import io
from collections.abc import Iterator

from ruamel.yaml import YAML
from ruamel.yaml import events as ev
from ruamel.yaml.error import YAMLError

try:
    from ruamel.yaml.cyaml import CParser
except ImportError:  # ruamel.yaml.clib is not installed
    CParser = None


def has_c_parser() -> bool:
    return CParser is not None


def pure_events(text: str) -> Iterator[ev.Event]:
    return iter(YAML(typ="rt").parse(io.StringIO(text)))


def c_events(text: str) -> Iterator[ev.Event]:
    next_event = CParser(text).get_event
    while True:
        event = next_event()
        yield event
        if type(event) is ev.StreamEndEvent:
            return


def error_line(error: YAMLError) -> int | None:
    """The 0-based line of a parse error, when the error has a mark."""
    mark = getattr(error, "problem_mark", None) or getattr(error, "context_mark", None)
    return None if mark is None else int(mark.line)


def _end_of_line(text: str, line: int) -> int:
    index = 0
    for _ in range(line + 1):
        index = text.find("\n", index)
        if index == -1:
            return len(text)
        index += 1
    return index


def pure_error_near(text: str, c_error: YAMLError) -> YAMLError | None:
    """The pure parser's error for the place where the C parser stopped, or ``None`` if
    the pure parser reads that far without one."""
    line = error_line(c_error)
    prefix = text if line is None else text[: _end_of_line(text, line + 1)]
    try:
        for _ in pure_events(prefix):
            pass
    except YAMLError as error:
        found = error_line(error)
        if line is None or found is None or found <= line:
            return error
    return None
