"""Where each character of an attribute's value is in the user's file.

A value is often a verbatim copy of one stretch of one line (``code: "x == 1"``): then its
start (``Attribute.value_pos``) is all a diagnostic needs. When it is not (XML entities like
``&amp;&amp;`` or ``&#10;``, YAML escapes like ``\\t`` or ``''``, a YAML value folded over
several lines), the loaders map every character of the value to its offset in the source and
keep one anchor per run of characters that follow each other on one line
(``Attribute.value_anchors``), so ``Attribute.pos_at`` finds the exact column of a token.
"""

from __future__ import annotations

from mdrlbt.dsl.diagnostics import SourcePos
from mdrlbt.dsl.source import SourceText

Anchors = tuple[tuple[int, SourcePos], ...]

_YAML_ESCAPE_LENGTHS = {"x": 4, "u": 6, "U": 10}
_BLANKS = " \t\r\n"


def value_positions(
    source: SourceText, offsets: list[int], start: int
) -> tuple[SourcePos, Anchors]:
    """``value_pos`` and ``value_anchors`` from the source offset of every value character
    (``start`` is where the value's text starts, used when the value is empty)."""
    if not offsets:
        return source.pos_at(start), ()
    text = source.text
    runs: list[tuple[int, SourcePos]] = []
    previous = -2
    for index, offset in enumerate(offsets):
        if offset != previous + 1 or text[previous] == "\n":
            runs.append((index, source.pos_at(offset)))
        previous = offset
    if len(runs) == 1:
        return runs[0][1], ()
    return runs[0][1], tuple(runs)


def xml_value_offsets(raw: str, raw_start: int) -> list[int]:
    """The source offset of each character an XML parser makes of the attribute text ``raw``
    (which starts at ``raw_start``): an entity or character reference is one character, and
    so is a CR LF pair (XML's line-end normalization)."""
    offsets: list[int] = []
    index = 0
    while index < len(raw):
        offsets.append(raw_start + index)
        if raw[index] == "&":
            end = raw.find(";", index)
            index = end + 1 if end != -1 else index + 1
        elif raw.startswith("\r\n", index):
            index += 2
        else:
            index += 1
    return offsets


def yaml_value_offsets(source: str, start: int, end: int, style: str, value: str) -> list[int]:
    """The source offset of each character of a YAML scalar ``value`` whose text (without
    quotes or block header) is ``source[start:end]``, written in ``style`` (``'"'``, ``"'"``,
    ``'|'``, ``'>'`` or plain).

    Characters are matched in order; escapes and doubled single quotes stand for one
    character; line breaks and indentation the scalar folds away are skipped; a character
    folding makes (a space for a line break) is placed where the next line's text starts.
    """
    offsets: list[int] = []
    j = start
    for char in value:
        while True:
            if j >= end:
                offsets.append(max(start, end - 1) if end > start else start)
                break
            found = source[j]
            if style == '"' and found == "\\":
                following = source[j + 1] if j + 1 < end else ""
                if following in ("\n", "\r"):
                    j += 2
                    continue
                offsets.append(j)
                j += _YAML_ESCAPE_LENGTHS.get(following, 2)
                break
            if style == "'" and found == "'" and source.startswith("''", j):
                offsets.append(j)
                j += 2
                break
            if found == char:
                offsets.append(j)
                j += 1
                break
            if found in _BLANKS:
                j += 1
                continue
            offsets.append(j)  # a character folding made
            break
    return offsets
