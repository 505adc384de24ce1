"""XML text to a small tree of positioned elements, parsed with defusedxml.

Security: the parser refuses any ``<!DOCTYPE>``, so no entity can be declared (no "billion
laughs" expansion) and no external entity or DTD is fetched. Nesting deeper than
``MAX_DEPTH`` is refused.

Positions: expat reports where each element starts (its ``<``); the column of every
attribute, and of its value, is found by scanning the element's start tag in the source
text, so a diagnostic about an attribute points at the attribute itself. Where a value's
text differs from the value (``&amp;``, ``&#10;``), every character is mapped back to the
source (:mod:`mdrlbt.dsl.value_map`).

Comments (``<!-- ... -->``) and processing instructions (``<?target data?>``, kept as
:class:`~mdrlbt.dsl.model.ProcessingInstruction` among the comments) are kept with the
element that follows them; those after the last child of an element are kept as its
``end_comments``.
"""

from __future__ import annotations

import re
import textwrap
import xml.sax
import xml.sax.handler
from dataclasses import dataclass, field

from defusedxml.common import DefusedXmlException, DTDForbidden
from defusedxml.expatreader import DefusedExpatParser

from mdrlbt.dsl.diagnostics import Diagnostic, SourcePos
from mdrlbt.dsl.model import ProcessingInstruction
from mdrlbt.dsl.source import SourceText
from mdrlbt.dsl.value_map import Anchors, value_positions, xml_value_offsets

MAX_DEPTH = 100
_DECLARED_ENCODING = re.compile(r"""<\?xml[^>]*?encoding\s*=\s*["']([^"']*)["']""")
_ATTRIBUTE = re.compile(r"""\s+([^\s=/>]+)\s*=\s*(?:"([^"]*)"|'([^']*)')""")


@dataclass(slots=True)
class XAttr:
    """An attribute: its value, where its name is, and the raw source text of its value
    (``None`` when it cannot be located, so item columns fall back to ``pos``)."""

    value: str
    pos: SourcePos
    raw: str | None = None
    value_offset: int = -1
    value_pos: SourcePos | None = None
    anchors: Anchors = ()


@dataclass(slots=True)
class XElement:
    tag: str
    pos: SourcePos
    attrs: dict[str, XAttr] = field(default_factory=dict)
    children: list[XElement] = field(default_factory=list)
    text: str = ""
    text_pos: SourcePos | None = None
    comments: list[str] = field(default_factory=list)
    end_comments: list[str] = field(default_factory=list)
    """Comments after the element's last child, before its end tag (or after ``</root>``)."""


class _Stop(Exception):
    pass


class _Handler(xml.sax.handler.ContentHandler):
    def __init__(self, source: SourceText, parser: DefusedExpatParser) -> None:
        super().__init__()
        self.source = source
        self.parser = parser
        self.stack: list[XElement] = []
        self.root: XElement | None = None
        self.diagnostics: list[Diagnostic] = []
        self.pending_comments: list[str] = []

    def here(self) -> SourcePos:
        return SourcePos(
            self.source.path, self.parser.getLineNumber(), self.parser.getColumnNumber() + 1
        )

    def startElement(self, name: str, attrs: xml.sax.xmlreader.AttributesImpl) -> None:  # noqa: N802
        pos = self.here()
        if len(self.stack) >= MAX_DEPTH:
            self.diagnostics.append(
                Diagnostic(
                    pos,
                    f"elements nested deeper than {MAX_DEPTH} levels",
                    "flatten the tree with <SubTree>",
                    "xml.depth",
                )
            )
            raise _Stop
        element = XElement(name, pos)
        located = _locate_attributes(self.source, pos, name)
        for key in attrs.getNames():
            where = located.get(key)
            if where is None:
                element.attrs[key] = XAttr(attrs.getValue(key), pos)
            else:
                element.attrs[key] = self.located(attrs.getValue(key), where)
        element.comments, self.pending_comments = self.pending_comments, []
        if self.stack:
            self.stack[-1].children.append(element)
        else:
            self.root = element
        self.stack.append(element)

    def located(self, value: str, where: tuple[int, int, str]) -> XAttr:
        name_offset, value_offset, raw = where
        if raw == value:
            value_pos, anchors = self.source.pos_at(value_offset), ()
        else:
            offsets = xml_value_offsets(raw, value_offset)
            if len(offsets) == len(value):
                value_pos, anchors = value_positions(self.source, offsets, value_offset)
            else:
                value_pos, anchors = self.source.pos_at(value_offset), ()
        pos = self.source.pos_at(name_offset)
        return XAttr(value, pos, raw, value_offset, value_pos, anchors)

    def endElement(self, name: str) -> None:  # noqa: N802
        element = self.stack.pop()
        element.end_comments, self.pending_comments = self.pending_comments, []

    def comment(self, content: str) -> None:
        self.pending_comments.extend(comment_lines(content))

    def processingInstruction(self, target: str, data: str) -> None:  # noqa: N802
        self.pending_comments.append(ProcessingInstruction.of(target, data))

    def startDTD(self, name: str, public_id: str | None, system_id: str | None) -> None:  # noqa: N802
        pass

    def endDTD(self) -> None:  # noqa: N802
        pass

    def startCDATA(self) -> None:  # noqa: N802
        pass

    def endCDATA(self) -> None:  # noqa: N802
        pass

    def characters(self, content: str) -> None:
        if self.stack:
            element = self.stack[-1]
            if element.text_pos is None and content.strip():
                element.text_pos = self.here()
            element.text += content


def comment_lines(content: str) -> list[str]:
    """The lines of a comment's text: one space after ``<!--`` and before ``-->`` dropped,
    the indentation the lines after the first share removed, the rest of every line's
    leading spaces kept (``<!--   indented -->`` stays indented)."""
    lines = [line.rstrip() for line in content.split("\n")]
    lines[0] = lines[0][1:] if lines[0].startswith(" ") else lines[0]
    rest = textwrap.dedent("\n".join(lines[1:])).split("\n") if len(lines) > 1 else []
    found = [lines[0], *rest]
    while len(found) > 1 and not found[0].strip():
        found.pop(0)
    while len(found) > 1 and not found[-1].strip():
        found.pop()
    return found


def nested_comments(element: XElement) -> list[str]:
    """The comments of ``element`` and of every element inside it, in file order."""
    found: list[str] = []
    stack: list[XElement | list[str]] = [element]
    while stack:
        current = stack.pop()
        if isinstance(current, list):
            found.extend(current)  # the end comments of an element whose children are done
            continue
        found.extend(current.comments)
        stack.append(current.end_comments)
        stack.extend(reversed(current.children))
    return found


def _locate_attributes(
    source: SourceText, pos: SourcePos, tag: str
) -> dict[str, tuple[int, int, str]]:
    """Attribute name -> (offset of the name, offset of the value, raw value text)."""
    start = source.offset_of(pos.line, pos.column)
    text = source.text
    if not text.startswith("<" + tag, start):
        return {}
    found: dict[str, tuple[int, int, str]] = {}
    cursor = start + 1 + len(tag)
    while True:
        match = _ATTRIBUTE.match(text, cursor)
        if match is None:
            return found
        quoted = 2 if match.group(2) is not None else 3
        found[match.group(1)] = (match.start(1), match.start(quoted), match.group(quoted))
        cursor = match.end()


def _encoding_problem(source: SourceText) -> Diagnostic | None:
    declared = _DECLARED_ENCODING.match(source.text)
    if declared is None or declared.group(1).lower().replace("_", "-") in ("utf-8", "utf8"):
        return None
    return Diagnostic(
        source.pos_at(declared.start(1)),
        f"encoding '{declared.group(1)}' is not supported",
        'tree files are UTF-8: write encoding="UTF-8" and save the file as UTF-8',
        "xml.encoding",
    )


def parse_xml(source: SourceText) -> tuple[XElement | None, list[Diagnostic]]:
    """The file's root element as a positioned tree (``None`` if it cannot be parsed)."""
    problem = _encoding_problem(source)
    if problem is not None:
        return None, [problem]
    parser = DefusedExpatParser(forbid_dtd=True, forbid_entities=True, forbid_external=True)
    handler = _Handler(source, parser)
    parser.setContentHandler(handler)
    parser.setProperty(xml.sax.handler.property_lexical_handler, handler)
    try:
        parser.feed(source.text.encode("utf-8"))
        parser.close()
    except _Stop:
        return None, handler.diagnostics
    except xml.sax.SAXParseException as error:
        pos = SourcePos(source.path, error.getLineNumber(), error.getColumnNumber() + 1)
        message = error.getMessage()
        if message == "no element found" and not source.text.strip():
            return None, [
                Diagnostic(pos, "empty file", 'start with <root BTCPP_format="4">', "xml.empty")
            ]
        return None, [
            Diagnostic(
                pos,
                f"invalid XML: {message}",
                "check the tags, quotes and '&' (write &amp;) near this place",
                "xml.syntax",
            )
        ]
    except DTDForbidden:
        doctype = source.text.find("<!DOCTYPE")
        return None, [
            Diagnostic(
                source.pos_at(doctype) if doctype >= 0 else handler.here(),
                "a <!DOCTYPE> is not allowed",
                "tree files cannot declare entities or load external files; remove the DOCTYPE",
                "xml.dtd",
            )
        ]
    except DefusedXmlException as error:
        return None, [
            Diagnostic(
                handler.here(),
                f"refused: {type(error).__name__}",
                "tree files cannot declare entities or load external files",
                "xml.entity",
            )
        ]
    if handler.root is not None:
        handler.root.end_comments.extend(handler.pending_comments)  # after </root>
    return handler.root, handler.diagnostics
