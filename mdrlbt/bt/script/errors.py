"""Script errors: syntax errors carry the 0-based offset inside the script text."""

from __future__ import annotations


class ScriptSyntaxError(ValueError):
    """``message`` at ``offset`` (0-based) in the script; ``column`` is 1-based."""

    def __init__(self, message: str, offset: int) -> None:
        super().__init__(message)
        self.message = message
        self.offset = offset

    @property
    def column(self) -> int:
        return self.offset + 1

    def __str__(self) -> str:
        return f"{self.message} (column {self.column})"
