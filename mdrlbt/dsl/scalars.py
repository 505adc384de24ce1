"""YAML 1.2 core scalars: reading a scalar's text into a typed value and writing values back.

Tree files keep node attributes as text, but brain settings are typed data (``256`` is an
int, ``3.0e-4`` a float, ``'256'`` a string). Both the YAML loader and the XML ``<Brain>``
codec read scalars with these rules, so a value reads back as the same type from either
format. Writing is conservative: a string is left plain only when it looks like a name and
reads back as a string; everything else is double-quoted.
"""

from __future__ import annotations

import math
import re

from ruamel.yaml.nodes import ScalarNode
from ruamel.yaml.resolver import VersionedResolver

Scalar = str | int | float | bool | None

TAG_PREFIX = "tag:yaml.org,2002:"
STR, INT, FLOAT, BOOL, NULL = (TAG_PREFIX + t for t in ("str", "int", "float", "bool", "null"))
MAP, SEQ = TAG_PREFIX + "map", TAG_PREFIX + "seq"
CORE_TAGS = frozenset({STR, INT, FLOAT, BOOL, NULL, MAP, SEQ, "!"})

RESOLVER = VersionedResolver(version=(1, 2))
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_./+\-]*")
_NUMBER = re.compile(r"-?[0-9]+(?:\.[0-9]+)?(?:[eE][-+]?[0-9]+)?")
_ESCAPES = {"\\": "\\\\", '"': '\\"', "\n": "\\n", "\t": "\\t", "\r": "\\r", "\x00": "\\0"}


def resolve_plain(text: str) -> str:
    """The core tag YAML 1.2 gives ``text`` written as a plain (unquoted) scalar."""
    return str(RESOLVER.resolve(ScalarNode, text, (True, False)))


def construct(tag: str, text: str) -> Scalar:
    """The value of a scalar with a resolved core ``tag``; ``ValueError`` if it has none."""
    if tag == STR:
        return text
    if tag == NULL:
        return None
    if tag == BOOL:
        return text.lower() == "true"
    if tag == INT:
        return _construct_int(text)
    if tag == FLOAT:
        return _construct_float(text)
    raise ValueError(f"a scalar with tag {tag} has no plain value")


def _construct_int(text: str) -> int:
    digits = text.replace("_", "")
    sign = -1 if digits.startswith("-") else 1
    digits = digits.lstrip("+-")
    for prefix, base in (("0x", 16), ("0o", 8), ("0b", 2)):
        if digits.lower().startswith(prefix):
            return sign * int(digits[2:], base)
    return sign * int(digits, 10)


def _construct_float(text: str) -> float:
    lowered = text.replace("_", "").lower()
    if lowered.endswith(".inf"):
        return -math.inf if lowered.startswith("-") else math.inf
    if lowered.endswith(".nan"):
        return math.nan
    return float(lowered)


def _double_quoted(text: str) -> str:
    out = []
    for char in text:
        escaped = _ESCAPES.get(char)
        if escaped is not None:
            out.append(escaped)
        elif char.isprintable() and char not in "\u2028\u2029\ufeff":
            out.append(char)
        else:
            code = ord(char)
            if code < 0x100:
                out.append(f"\\x{code:02x}")
            elif code < 0x10000:
                out.append(f"\\u{code:04x}")
            else:
                out.append(f"\\U{code:08x}")
    return '"' + "".join(out) + '"'


def write_text(text: str) -> str:
    """``text`` as a YAML scalar that reads back as the same text, whatever its type would be.

    For node attributes, which keep their source text: ``3``, ``0.5`` and ``true`` stay plain.
    """
    if (_IDENTIFIER.fullmatch(text) or _NUMBER.fullmatch(text)) and resolve_plain(text) != NULL:
        return text
    return _double_quoted(text)


def _single_quoted(text: str) -> str | None:
    if all(c.isprintable() for c in text):
        return "'" + text.replace("'", "''") + "'"
    return None


def write_value(value: Scalar, *, single_quotes: bool = False) -> str:
    """A typed scalar as YAML text that reads back as an equal value of the same type.

    ``single_quotes`` prefers ``'text'`` to ``"text"`` (for values inside XML attributes).
    """
    if value is None:
        return "null"
    if value is True:
        return "true"
    if value is False:
        return "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)
    if _IDENTIFIER.fullmatch(value) and resolve_plain(value) == STR:
        return value
    quoted = _single_quoted(value) if single_quotes else None
    return quoted if quoted is not None else _double_quoted(value)
