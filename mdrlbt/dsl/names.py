"""Names in tree and settings files (node kinds, attributes, tree and brain IDs, keys) and
the one "did you mean" hint every diagnostic gives."""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable

NAME_PATTERN = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-]*")
"""BT.CPP IDs and ports are XML names; this is the portable subset both formats can hold."""

# Characters XML 1.0 cannot carry, even as character references.
_NOT_IN_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")


def is_name(text: str) -> bool:
    return NAME_PATTERN.fullmatch(text) is not None


def name_problem(text: str) -> str | None:
    """Why ``text`` is not a valid name, or ``None`` if it is one."""
    if not text:
        return "is empty"
    if is_name(text):
        return None
    return "must start with a letter or '_' and hold only letters, digits, '_', '.' and '-'"


def unwritable_character(text: str) -> str | None:
    """The first character XML cannot hold, as ``U+XXXX``, or ``None``."""
    found = _NOT_IN_XML.search(text)
    return None if found is None else f"U+{ord(found.group()):04X}"


def closest(word: str, choices: Iterable[str]) -> str | None:
    """The choice closest to ``word`` (difflib's ratio of at least 0.6, then the same
    ignoring case), or ``None`` when none is close."""
    options = list(choices)
    close = difflib.get_close_matches(word, options, n=1, cutoff=0.6)
    if not close:
        lowered = {o.lower(): o for o in options}
        hits = difflib.get_close_matches(word.lower(), list(lowered), n=1, cutoff=0.6)
        close = [lowered[h] for h in hits]
    return close[0] if close else None


def choices_hint(
    word: str,
    choices: Iterable[str],
    noun: str = "valid",
    *,
    quoted: bool = False,
    sort: bool = False,
) -> str:
    """``did you mean 'x'? valid: a, b, c`` — the closest choice and all of them, under
    ``noun`` (``trees in this file: 'a', 'b'`` when ``quoted``), in the order given or
    sorted; ``valid: none`` when there are none."""
    options = sorted(choices) if sort else list(choices)
    shown = [f"'{option}'" for option in options] if quoted else options
    listing = f"{noun}: " + (", ".join(shown) if shown else "none")
    close = closest(word, options)
    return listing if close is None else f"did you mean '{close}'? {listing}"
