"""YAML text to a small tree of positioned nodes, built from ruamel's round-trip event stream.

The tree is built from events with an explicit stack, not by ruamel's recursive composer and
constructor, so that every check happens here, once, before any value exists:

* only YAML core tags (``!!str``, ``!!int``, ...): ``!!python/object`` and local tags are
  refused, so nothing in a file can name code;
* no aliases (``*name``): an alias bomb ("billion laughs") cannot expand;
* nesting deeper than ``MAX_DEPTH`` is refused: 10 000 nested ``[`` end in a diagnostic, not
  a ``RecursionError``;
* duplicate keys are reported at the second key;
* one document per file.

Positions are the parser's 0-based marks made 1-based. Every scalar keeps where its text
starts (after the quote, if quoted) and, when it is not a verbatim copy of one line, an
anchor per run of characters (:mod:`mdrlbt.dsl.value_map`), so a diagnostic about a token
inside a value points at the token. Events come from :mod:`mdrlbt.dsl.yaml_parse` (the C
parser when it is installed); comments are found in the text outside every scalar
(:mod:`mdrlbt.dsl.yaml_comments`).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

from ruamel.yaml import events as ev
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.reader import ReaderError

from mdrlbt.dsl.diagnostics import Diagnostic, SourcePos
from mdrlbt.dsl.scalars import CORE_TAGS, STR, TAG_PREFIX, construct, resolve_plain
from mdrlbt.dsl.source import SourceText
from mdrlbt.dsl.value_map import Anchors, value_positions, yaml_value_offsets
from mdrlbt.dsl.yaml_comments import Comment, find_comments
from mdrlbt.dsl.yaml_parse import c_events, has_c_parser, pure_error_near, pure_events

MAX_DEPTH = 200
"""Mappings and sequences nested deeper than this are refused (a tree level is ~3 of them)."""


@dataclass(slots=True)
class YScalar:
    text: str
    tag: str
    pos: SourcePos
    value_pos: SourcePos | None = None
    anchors: Anchors = ()


@dataclass(slots=True)
class YMap:
    pos: SourcePos
    entries: list[tuple[YScalar, YNode]] = field(default_factory=list)


@dataclass(slots=True)
class YSeq:
    pos: SourcePos
    items: list[YNode] = field(default_factory=list)


YNode = YScalar | YMap | YSeq


@dataclass(slots=True)
class YamlTree:
    """A parsed file: its one document (``None`` if empty or unusable), the problems found,
    and its comments in file order."""

    root: YNode | None
    diagnostics: list[Diagnostic]
    comments: list[Comment] = field(default_factory=list)


_cached_resolve = lru_cache(maxsize=4096)(resolve_plain)


def plain_value(node: YNode, prefix: str, key_pos: dict[str, SourcePos]) -> Any:
    """Typed plain data (dict, list, str, int, float, bool, None), recording where every
    nested key and list item is under its dotted path (``hyperparameters.batch_size``,
    ``observations.1``). A malformed number raises ``ValueError``."""
    if isinstance(node, YMap):
        data: dict[str, Any] = {}
        for key, value in node.entries:
            key_pos[prefix + key.text] = key.pos
            data[key.text] = plain_value(value, f"{prefix}{key.text}.", key_pos)
        return data
    if isinstance(node, YSeq):
        items = []
        for index, item in enumerate(node.items):
            key_pos[f"{prefix}{index}"] = item.pos
            items.append(plain_value(item, f"{prefix}{index}.", key_pos))
        return items
    return construct(node.tag, node.text)


class _Stop(Exception):
    """Parsing cannot go on; the reason is already among the diagnostics."""


def _tag_text(event: ev.Event) -> str | None:
    tag = getattr(event, "tag", None)
    return None if tag is None else str(tag)


def _short_tag(tag: str) -> str:
    return "!!" + tag[len(TAG_PREFIX) :] if tag.startswith(TAG_PREFIX) else tag


class _Builder:
    def __init__(self, source: SourceText) -> None:
        self.source = source
        self.path = source.path
        self.scalar_spans: list[tuple[int, int]] = []
        self.track_spans = "#" in source.text  # spans serve only to tell comments from text
        self.diagnostics: list[Diagnostic] = []
        self.stack: list[YMap | YSeq] = []
        self.pending_keys: list[YScalar | None] = []
        self.seen_keys: list[dict[str, YScalar]] = []
        self.root: YNode | None = None
        self.documents = 0

    def pos(self, event: ev.Event) -> SourcePos:
        mark = event.start_mark
        return SourcePos(self.path, mark.line + 1, mark.column + 1)

    def error(self, pos: SourcePos, message: str, hint: str, code: str) -> None:
        self.diagnostics.append(Diagnostic(pos, message, hint, code))

    def check_tag(self, event: ev.NodeEvent) -> None:
        tag = _tag_text(event)
        if tag is not None and tag not in CORE_TAGS:
            self.error(
                self.pos(event),
                f"tag '{_short_tag(tag)}' is not allowed",
                "tree files hold plain data: use YAML core tags only (!!str, !!int, !!float,"
                " !!bool, !!null, !!map, !!seq) or none",
                "yaml.tag",
            )

    def attach(self, node: YNode) -> None:
        if not self.stack:
            self.root = node
            return
        parent = self.stack[-1]
        if isinstance(parent, YSeq):
            parent.items.append(node)
            return
        key = self.pending_keys[-1]
        if key is None:
            if not isinstance(node, YScalar):
                self.error(
                    node.pos,
                    "a mapping key must be a plain name",
                    "keys are node kinds, attribute or setting names",
                    "yaml.complex_key",
                )
                node = YScalar("?", STR, node.pos)
            self.pending_keys[-1] = node
            return
        self.pending_keys[-1] = None
        first = self.seen_keys[-1].get(key.text)
        if first is not None:
            self.error(
                key.pos,
                f"duplicate key '{key.text}'",
                f"it was first given at line {first.pos.line}, column {first.pos.column}",
                "yaml.duplicate_key",
            )
            return
        self.seen_keys[-1][key.text] = key
        parent.entries.append((key, node))

    def open(self, container: YMap | YSeq, event: ev.Event) -> None:
        if len(self.stack) >= MAX_DEPTH:
            self.error(
                container.pos,
                f"nesting deeper than {MAX_DEPTH} levels",
                "flatten the tree with subtrees",
                "yaml.depth",
            )
            raise _Stop
        self.stack.append(container)
        self.pending_keys.append(None)
        self.seen_keys.append({})

    def close(self) -> None:
        node = self.stack.pop()
        self.pending_keys.pop()
        self.seen_keys.pop()
        self.attach(node)

    def scalar(self, event: ev.ScalarEvent) -> YScalar:
        start, end = event.start_mark, event.end_mark
        value: str = event.value
        pos = SourcePos(self.path, start.line + 1, start.column + 1)
        tag = event.tag
        if tag is None:
            tag = _cached_resolve(value) if event.implicit[0] else STR
        else:
            self.check_tag(event)
            tag = str(tag)
            if tag not in CORE_TAGS or tag == "!":
                tag = STR
        style = event.style or ""
        if style == "" and start.index == end.index:
            pos = self.empty_value_pos(pos)
        if self.track_spans:
            self.scalar_spans.append((start.index, end.index))
        if style == "":
            if start.line == end.line:
                return YScalar(value, tag, pos, pos)
            text_start, text_end = start.index, end.index
        elif style in "\"'":
            text_start, text_end = start.index + 1, end.index - 1
            same_line = start.line == end.line and text_end - text_start == len(value)
            if same_line and self.source.text.startswith(value, text_start):
                value_pos = SourcePos(self.path, pos.line, pos.column + 1)
                return YScalar(value, tag, pos, value_pos)
        else:  # a block scalar: its text starts on the line after the header
            header_end = self.source.text.find("\n", start.index, end.index)
            text_start, text_end = (end.index if header_end == -1 else header_end + 1), end.index
        offsets = yaml_value_offsets(self.source.text, text_start, text_end, style, value)
        value_pos, anchors = value_positions(self.source, offsets, text_start)
        return YScalar(value, tag, pos, value_pos, anchors)

    def empty_value_pos(self, mark_pos: SourcePos) -> SourcePos:
        """An empty mapping value sits just after its key's ``:``. (The parsers place it
        differently: libyaml at the next token or line end, ruamel's at the next blank.)"""
        if not self.stack or isinstance(self.stack[-1], YSeq) or self.pending_keys[-1] is None:
            return mark_pos
        text = self.source.text
        key = self.pending_keys[-1]
        index = self.source.offset_of(key.pos.line, key.pos.column) + len(key.text)
        while index < len(text) and text[index] in " \t":
            index += 1
        if index < len(text) and text[index] == ":":
            return self.source.pos_at(index + 1)
        return mark_pos

    def feed(self, event: ev.Event) -> None:
        kind = type(event)
        if kind is ev.ScalarEvent:
            self.attach(self.scalar(event))  # type: ignore[arg-type]
        elif kind is ev.MappingStartEvent:
            self.check_tag(event)  # type: ignore[arg-type]
            self.open(YMap(self.pos(event)), event)
        elif kind is ev.SequenceStartEvent:
            self.check_tag(event)  # type: ignore[arg-type]
            self.open(YSeq(self.pos(event)), event)
        elif kind is ev.MappingEndEvent or kind is ev.SequenceEndEvent:
            self.close()
        elif kind is ev.AliasEvent:
            self.error(
                self.pos(event),
                f"alias '*{event.anchor}' is not allowed",  # type: ignore[attr-defined]
                "aliases can expand without bound; repeat the value or use a subtree",
                "yaml.alias",
            )
            self.attach(YScalar("", STR, self.pos(event)))
        elif kind is ev.DocumentStartEvent:
            self.documents += 1
            if self.documents > 1:
                self.error(
                    self.pos(event),
                    "a second YAML document",
                    "a tree file holds one document; remove the '---' line or split the file",
                    "yaml.documents",
                )
                raise _Stop


def _parse_error_pos(path: str, text: str, error: YAMLError) -> SourcePos:
    mark = getattr(error, "problem_mark", None) or getattr(error, "context_mark", None)
    if mark is not None:
        return SourcePos(path, mark.line + 1, mark.column + 1)
    if isinstance(error, ReaderError):
        before = text[: error.position]
        return SourcePos(
            path, before.count("\n") + 1, error.position - (before.rfind("\n") + 1) + 1
        )
    return SourcePos(path, 1, 1)


def _parse_error_message(error: YAMLError) -> str:
    if isinstance(error, MarkedYAMLError):
        parts = [p for p in (error.context, error.problem) if p]
        return "invalid YAML: " + (", ".join(parts) if parts else "cannot parse")
    if isinstance(error, ReaderError):
        char = error.character
        code = char if isinstance(char, int) else ord(char)
        return f"invalid YAML: character U+{code:04X} is not allowed"
    return "invalid YAML: " + str(error).splitlines()[0]


def _syntax_error(path: str, text: str, error: YAMLError) -> Diagnostic:
    return Diagnostic(
        _parse_error_pos(path, text, error),
        _parse_error_message(error),
        "check indentation, quotes and brackets near this place",
        "yaml.syntax",
    )


def _read(builder: _Builder, events: Iterator[ev.Event]) -> YNode | None:
    """Feed every event to ``builder``; its root, or ``None`` if it had to stop."""
    try:
        for event in events:
            builder.feed(event)
    except _Stop:
        return None
    return builder.root


def read_yaml_tree(source: SourceText) -> YamlTree:
    """The file's one document as a positioned tree, its problems and its comments."""
    path, text = source.path, source.text
    builder = _Builder(source)
    try:
        if has_c_parser():
            try:
                root = _read(builder, c_events(text))
            except YAMLError as c_error:
                found = pure_error_near(text, c_error)
                if found is not None:
                    raise found from None
                builder = _Builder(source)
                root = _read(builder, pure_events(text))
        else:
            root = _read(builder, pure_events(text))
    except YAMLError as error:
        return YamlTree(None, builder.diagnostics + [_syntax_error(path, text, error)])
    except RecursionError:
        builder.error(SourcePos(path, 1, 1), "nesting too deep", "flatten the tree", "yaml.depth")
        return YamlTree(None, builder.diagnostics)
    if root is None:
        return YamlTree(None, builder.diagnostics)
    comments = find_comments(source, builder.scalar_spans)
    return YamlTree(root, builder.diagnostics, comments)


def build_yaml_tree(path: str, text: str) -> tuple[YNode | None, list[Diagnostic]]:
    """The text's one document as a positioned tree (``None`` if empty or unreadable)."""
    tree = read_yaml_tree(SourceText(path, text))
    return tree.root, tree.diagnostics
