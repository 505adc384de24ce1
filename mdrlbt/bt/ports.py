"""Port values: text -> typed value conversion, and the handles nodes read and write.

A port given as text (``num_attempts="3"``) is converted once, by the compiler, into a
:class:`Constant`. A port given as a blackboard reference (``num_attempts="{tries}"``) becomes
an :class:`EntryInput` bound to that instance's entry; if the entry holds a string it is
converted on read, as BehaviorTree.CPP's ``getInput`` does with ``convertFromString``.
Output ports become :class:`EntryOutput`. Nodes keep the handles (``self.input("msec")``) and
call ``.get()`` / ``.set()`` while ticking, so no key is looked up per tick.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from typing import Any

from mdrlbt.bt.blackboard import UNSET, Entry
from mdrlbt.bt.errors import TickError
from mdrlbt.bt.status import Status

_INT = re.compile(r"[+-]?[0-9]+")
_FLOAT = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?")
_TRUE = frozenset({"true", "True", "TRUE", "1"})
_FALSE = frozenset({"false", "False", "FALSE", "0"})
_STATUS_NAMES = ("SUCCESS", "FAILURE", "RUNNING", "SKIPPED", "IDLE")


class ConversionError(ValueError):
    """``text`` cannot be read as the port's type; ``expected`` says what would be right."""

    def __init__(self, expected: str, text: str) -> None:
        super().__init__(f"expects {expected}, got {text!r}")
        self.expected = expected
        self.text = text


def type_phrase(value_type: type, choices: tuple[str, ...] = ()) -> str:
    """How a message names a port type: ``an integer``, ``a number``, ``one of ...``."""
    if choices:
        return "one of " + ", ".join(repr(c) for c in choices)
    if value_type is bool:
        return "a boolean (true or false)"
    if value_type is int:
        return "an integer"
    if value_type is float:
        return "a number"
    if value_type is Status:
        return "one of " + ", ".join(_STATUS_NAMES[:4])
    return "a string"


def _to_int(text: str) -> int:
    if _INT.fullmatch(text.strip()) is None:
        raise ConversionError(type_phrase(int), text)
    return int(text)


def _to_float(text: str) -> float:
    if _FLOAT.fullmatch(text.strip()) is None:
        raise ConversionError(type_phrase(float), text)
    value = float(text)
    if not math.isfinite(value):  # 1e999: a number too large to hold
        raise ConversionError("a finite number", text)
    return value


def _to_bool(text: str) -> bool:
    stripped = text.strip()
    if stripped in _TRUE:
        return True
    if stripped in _FALSE:
        return False
    raise ConversionError(type_phrase(bool), text)


def _to_status(text: str) -> Status:
    stripped = text.strip()
    if stripped in _STATUS_NAMES[:4]:
        return Status[stripped]
    raise ConversionError(type_phrase(Status), text)


_CONVERTERS: dict[type, Callable[[str], Any]] = {
    int: _to_int,
    float: _to_float,
    bool: _to_bool,
    Status: _to_status,
}


def convert_text(text: str, value_type: type, choices: tuple[str, ...] = ()) -> Any:
    """``text`` as ``value_type``; raises :class:`ConversionError` saying what was expected."""
    if choices and text not in choices:
        raise ConversionError(type_phrase(value_type, choices), text)
    converter = _CONVERTERS.get(value_type)
    return text if converter is None else converter(text)


def coerce(value: Any, value_type: type) -> Any:
    """A blackboard value as ``value_type``: strings are parsed, numbers widened."""
    if isinstance(value, str) and value_type is not str and value_type is not object:
        return convert_text(value, value_type)
    if value_type is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if value_type is int and isinstance(value, float) and value.is_integer():
        return int(value)
    return value


def blackboard_key(text: str) -> str | None:
    """``key`` for ``"{key}"`` (spaces around allowed, as BT.CPP's ``isBlackboardPointer``),
    otherwise None. ``{=}`` is returned as ``"="``: the caller knows the port's own name."""
    stripped = text.strip(" ")
    if len(stripped) >= 3 and stripped[0] == "{" and stripped[-1] == "}":
        return stripped[1:-1]
    return None


class Constant:
    """A port given as a literal: the value, converted by the compiler."""

    __slots__ = ("value",)

    def __init__(self, value: Any) -> None:
        self.value = value

    def get(self) -> Any:
        return self.value

    def __repr__(self) -> str:
        return f"Constant({self.value!r})"


class EntryInput:
    """An input port bound to a blackboard entry; converts strings to the port's type."""

    __slots__ = ("entry", "value_type", "port")

    def __init__(self, entry: Entry, value_type: type, port: str) -> None:
        self.entry = entry
        self.value_type = value_type
        self.port = port

    def get(self) -> Any:
        value = self.entry.value
        if value is UNSET:
            raise TickError(
                f"port {self.port!r} reads blackboard entry {self.entry.key!r}, "
                "which has no value yet"
            )
        if type(value) is self.value_type or self.value_type is object:
            return value
        try:
            return coerce(value, self.value_type)
        except ConversionError as error:
            raise TickError(
                f"port {self.port!r} {error} (from blackboard entry {self.entry.key!r})"
            ) from None

    def __repr__(self) -> str:
        return f"EntryInput({self.entry.key!r})"


class EntryOutput:
    """An output port: writes go straight to the bound entry."""

    __slots__ = ("entry",)

    def __init__(self, entry: Entry) -> None:
        self.entry = entry

    def get(self) -> Any:
        return self.entry.value

    def set(self, value: Any) -> None:
        entry = self.entry
        entry.value = value
        entry.version += 1

    def __repr__(self) -> str:
        return f"EntryOutput({self.entry.key!r})"


PortHandle = Constant | EntryInput | EntryOutput
