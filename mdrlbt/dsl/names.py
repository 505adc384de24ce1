"""Names in tree files (node kinds, attributes, tree and brain IDs) and "did you mean" hints."""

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


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """A hint naming the closest choice, or listing the choices when none is close."""
    options = list(choices)
    close = difflib.get_close_matches(word, options, n=1, cutoff=0.6)
    if not close:
        lowered = {o.lower(): o for o in options}
        hits = difflib.get_close_matches(word.lower(), list(lowered), n=1, cutoff=0.6)
        close = [lowered[h] for h in hits]
    if close:
        return f"did you mean '{close[0]}'?"
    return "valid: " + ", ".join(options) if options else ""


def choices_hint(word: str, choices: Iterable[str]) -> str:
    """``did you mean 'x'? valid: a, b, c`` — the closest choice and all of them."""
    options = list(choices)
    listing = "valid: " + ", ".join(options)
    close = did_you_mean(word, options)
    return f"{close} {listing}" if close.startswith("did you mean") else listing
