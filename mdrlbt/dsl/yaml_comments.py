"""Comments of a YAML file, found in its text (both parsers drop them from their events).

A comment starts at a ``#`` at the start of a line or after a blank, outside every scalar
(the parser's events give each scalar's span, so a ``#`` inside ``"a # b"`` or a block
scalar is text), and runs to the end of its line.

:func:`attach_comments` gives each comment to a place in the document: a comment on a line
of its own belongs to the first place (node, attribute, key) after it, a comment at the end
of a line to the last place that starts on that line.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

from mdrlbt.dsl.diagnostics import SourcePos
from mdrlbt.dsl.source import SourceText


@dataclass(frozen=True, slots=True)
class Comment:
    pos: SourcePos
    text: str
    """Without the ``#`` and one space after it, trailing blanks removed."""
    own_line: bool


def comment_text(raw: str) -> str:
    """``# text`` -> ``text``: the marker and one space after it removed."""
    body = raw[1:] if raw.startswith("#") else raw
    return (body[1:] if body.startswith(" ") else body).rstrip()


def find_comments(source: SourceText, scalar_spans: list[tuple[int, int]]) -> list[Comment]:
    """Every comment of ``source``; ``scalar_spans`` are ``(start, end)`` character offsets
    of the scalars, in file order."""
    text = source.text
    starts = [span[0] for span in scalar_spans]
    comments: list[Comment] = []
    index = text.find("#")
    while index != -1:
        if index == 0 or text[index - 1] in " \t\n\r":
            inside = bisect.bisect_right(starts, index) - 1
            if inside < 0 or index >= scalar_spans[inside][1]:
                line_start = text.rfind("\n", 0, index) + 1
                line_end = text.find("\n", index)
                line_end = len(text) if line_end == -1 else line_end
                own_line = not text[line_start:index].strip()
                comments.append(
                    Comment(source.pos_at(index), comment_text(text[index:line_end]), own_line)
                )
                index = text.find("#", line_end)
                continue
        index = text.find("#", index + 1)
    return comments


def attach_comments(
    comments: list[Comment], places: list[tuple[SourcePos, list[str]]], rest: list[str]
) -> None:
    """Append each comment's text to the list of its place (see the module docstring);
    comments after the last place go to ``rest``. ``places`` need not be sorted."""
    if not comments:
        return
    ordered = sorted(places, key=lambda place: (place[0].line, place[0].column))
    keys = [(pos.line, pos.column) for pos, _ in ordered]
    for comment in comments:
        at = (comment.pos.line, comment.pos.column)
        before = bisect.bisect_left(keys, at) - 1
        if not comment.own_line and before >= 0 and keys[before][0] == at[0]:
            ordered[before][1].append(comment.text)
            continue
        after = before + 1
        if after < len(ordered):
            ordered[after][1].append(comment.text)
        elif before >= 0 and not comment.own_line:
            ordered[before][1].append(comment.text)
        else:
            rest.append(comment.text)
