"""Brains in XML: ``<Brains><Brain ID=...>`` under ``<root>``, the same data as YAML's ``brains:``.

::

    <Brains>
      <Brain ID="navigator" algorithm="ppo" observations="rays, target, self" actions="move4">
        <hyperparameters batch_size="256" learning_rate="0.0003"/>
        <reward_signals><curiosity strength="0.02"/></reward_signals>
      </Brain>
    </Brains>

A mapping becomes a child element named by its key; every other value is an attribute whose
text is a YAML flow scalar, read with the YAML rules: ``256`` is an int, ``0.0003`` a float,
``true`` a bool, ``null`` nothing, ``'256'`` the string "256", ``[a, b]`` a list. A list
field of the brain settings (``observations``, ``LIST_KEYS``) lists its items without
brackets. So a brain reads back from XML with the very types it had in YAML.
"""

from __future__ import annotations

from typing import Any

from mdrlbt.dsl.diagnostics import Diagnostic, SourcePos
from mdrlbt.dsl.names import is_name
from mdrlbt.dsl.scalars import write_text, write_value
from mdrlbt.dsl.source import SourceText
from mdrlbt.dsl.xml_reader import XAttr, XElement
from mdrlbt.dsl.yaml_events import YSeq, build_yaml_tree, plain_value

BRAIN_ID = "ID"
LIST_KEYS = frozenset({"observations"})
"""The brain keys whose XML attribute lists its items without brackets
(``observations="rays, target, self"``): part of the file format, so reading and writing
agree without the learning settings; a test keeps it equal to the list fields of the
brain settings."""


class BrainWriteError(ValueError):
    """A brain holds data XML cannot carry (a key that is not an XML name, say)."""


def _flow(value: Any) -> str:
    if isinstance(value, dict):
        return "{" + ", ".join(f"{write_text(str(k))}: {_flow(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(_flow(item) for item in value) + "]"
    return write_value(value, single_quotes=True)


def split_settings(
    data: dict[str, Any], top: bool
) -> tuple[list[tuple[str, str]], list[tuple[str, dict[str, Any]]]]:
    """Split settings into attributes (name, text) and child elements (name, mapping).

    ``top`` marks a ``<Brain>`` itself: its list fields drop their brackets and ``ID`` is
    taken by the brain's name.
    """
    attrs: list[tuple[str, str]] = []
    elements: list[tuple[str, dict[str, Any]]] = []
    for key, value in data.items():
        if not is_name(key) or (top and key == BRAIN_ID):
            raise BrainWriteError(f"the key '{key}' cannot be written as an XML name")
        if isinstance(value, dict):
            elements.append((key, value))
        elif top and key in LIST_KEYS:
            if not isinstance(value, list):
                raise BrainWriteError(f"'{key}' must be a list to be written as XML")
            attrs.append((key, ", ".join(_flow(item) for item in value)))
        else:
            attrs.append((key, _flow(value)))
    return attrs, elements


class BrainReader:
    """Reads ``<Brain>`` elements, reporting every problem with its position."""

    def __init__(self, source: SourceText, diagnostics: list[Diagnostic]) -> None:
        self.source = source
        self.diagnostics = diagnostics

    def settings(
        self, element: XElement, prefix: str, key_pos: dict[str, SourcePos], top: bool
    ) -> dict[str, Any]:
        data: dict[str, Any] = {}
        for name, attr in element.attrs.items():
            if top and name == BRAIN_ID:
                continue
            key_pos[prefix + name] = attr.pos
            data[name] = self.value(attr, prefix + name, key_pos, top and name in LIST_KEYS)
        for child in element.children:
            if child.tag in data:
                self.diagnostics.append(
                    Diagnostic(
                        child.pos,
                        f"brain setting '{prefix}{child.tag}' is given twice",
                        "give it once, as an attribute or as an element",
                        "xml.brain_twice",
                    )
                )
                continue
            key_pos[prefix + child.tag] = child.pos
            data[child.tag] = self.settings(child, f"{prefix}{child.tag}.", key_pos, False)
        if element.text_pos is not None:
            self.diagnostics.append(
                Diagnostic(
                    element.text_pos,
                    f"text inside <{element.tag}> is not allowed",
                    'give settings as attributes: <hyperparameters batch_size="256"/>',
                    "xml.text",
                )
            )
        return data

    def value(self, attr: XAttr, path: str, key_pos: dict[str, SourcePos], as_list: bool) -> Any:
        exact = attr.raw == attr.value and attr.value_offset >= 0
        tree, problems = build_yaml_tree(self.source.path, f"[{attr.value}]")
        if problems or not isinstance(tree, YSeq):
            hint = "quote text with single quotes, e.g. init_from=\"'runs/a b'\""
            self.diagnostics.append(
                Diagnostic(attr.pos, f"cannot read brain setting '{path}'", hint, "xml.brain_value")
            )
            return None
        local: dict[str, SourcePos] = {}
        try:
            items = plain_value(tree, "", local)
        except ValueError:
            self.diagnostics.append(
                Diagnostic(attr.pos, f"cannot read the number in '{path}'", "", "xml.brain_value")
            )
            return None
        for sub_path, pos in local.items():
            column = pos.column - 2  # the '[' added around the value
            mapped = (
                self.source.pos_at(attr.value_offset + column)
                if exact and pos.line == 1
                else attr.pos
            )
            if as_list:
                key_pos[f"{path}.{sub_path}"] = mapped
            elif sub_path.startswith("0."):
                key_pos[f"{path}.{sub_path[2:]}"] = mapped
        if as_list:
            return items
        if len(items) > 1:
            self.diagnostics.append(
                Diagnostic(
                    attr.pos,
                    f"brain setting '{path}' holds {len(items)} values",
                    "quote a text with commas ('a, b'), or write a list as [a, b]",
                    "xml.brain_value",
                )
            )
            return None
        return items[0] if items else ""
