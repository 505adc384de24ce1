"""BehaviorTree.CPP's script language: ``parse_script(text)`` -> :class:`Script`.

A Script is parsed and compiled once (the compiler does it for every ``code`` port and every
``_skipIf``-style attribute) and bound per tree instance with ``script.bind(blackboard)``,
which returns a zero-argument callable. Syntax errors raise :class:`ScriptSyntaxError` with
the 0-based offset in the text; the compiler maps it to file:line:col. Nothing is ``eval``-ed.
"""

from __future__ import annotations

from collections.abc import Mapping

from mdrlbt.bt.script.errors import ScriptSyntaxError
from mdrlbt.bt.script.evaluate import Script, truthy
from mdrlbt.bt.script.parser import MAX_DEPTH, MAX_NESTING, parse

__all__ = ["MAX_DEPTH", "MAX_NESTING", "Script", "ScriptSyntaxError", "parse_script", "truthy"]


def parse_script(text: str, enums: Mapping[str, int] | None = None) -> Script:
    """Parse and compile ``text``; ``enums`` maps names to integer constants."""
    return Script(text, parse(text), enums or {})
