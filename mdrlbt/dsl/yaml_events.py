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

Positions are ruamel's 0-based marks made 1-based.
"""

from __future__ import annotations

import io
from dataclasses import dataclass, field
from typing import Any

from ruamel.yaml import YAML
from ruamel.yaml import events as ev
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.nodes import ScalarNode
from ruamel.yaml.reader import ReaderError

from mdrlbt.dsl.diagnostics import Diagnostic, SourcePos
from mdrlbt.dsl.scalars import CORE_TAGS, RESOLVER, STR, TAG_PREFIX, construct

MAX_DEPTH = 200
"""Mappings and sequences nested deeper than this are refused (a tree level is ~3 of them)."""


@dataclass(slots=True)
class YScalar:
    text: str
    tag: str
    pos: SourcePos


@dataclass(slots=True)
class YMap:
    pos: SourcePos
    entries: list[tuple[YScalar, YNode]] = field(default_factory=list)


@dataclass(slots=True)
class YSeq:
    pos: SourcePos
    items: list[YNode] = field(default_factory=list)


YNode = YScalar | YMap | YSeq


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
    def __init__(self, path: str) -> None:
        self.path = path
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

    def feed(self, event: ev.Event) -> None:
        if isinstance(event, ev.ScalarEvent):
            self.check_tag(event)
            tag = _tag_text(event)
            if tag is None:
                tag = str(RESOLVER.resolve(ScalarNode, event.value, event.implicit))
            elif tag not in CORE_TAGS or tag == "!":
                tag = STR
            self.attach(YScalar(event.value, tag, self.pos(event)))
        elif isinstance(event, ev.MappingStartEvent):
            self.check_tag(event)
            self.open(YMap(self.pos(event)), event)
        elif isinstance(event, ev.SequenceStartEvent):
            self.check_tag(event)
            self.open(YSeq(self.pos(event)), event)
        elif isinstance(event, ev.MappingEndEvent | ev.SequenceEndEvent):
            self.close()
        elif isinstance(event, ev.AliasEvent):
            self.error(
                self.pos(event),
                f"alias '*{event.anchor}' is not allowed",
                "aliases can expand without bound; repeat the value or use a subtree",
                "yaml.alias",
            )
            self.attach(YScalar("", STR, self.pos(event)))
        elif isinstance(event, ev.DocumentStartEvent):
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


def build_yaml_tree(path: str, text: str) -> tuple[YNode | None, list[Diagnostic]]:
    """The file's one document as a positioned tree (``None`` if empty or unreadable)."""
    builder = _Builder(path)
    try:
        for event in YAML(typ="rt").parse(io.StringIO(text)):
            builder.feed(event)
    except _Stop:
        return None, builder.diagnostics
    except YAMLError as error:
        builder.diagnostics.append(
            Diagnostic(
                _parse_error_pos(path, text, error),
                _parse_error_message(error),
                "check indentation, quotes and brackets near this place",
                "yaml.syntax",
            )
        )
        return None, builder.diagnostics
    except RecursionError:
        builder.error(SourcePos(path, 1, 1), "nesting too deep", "flatten the tree", "yaml.depth")
        return None, builder.diagnostics
    return builder.root, builder.diagnostics
