"""Tokens of BehaviorTree.CPP's script language (``scripting/operators.hpp``, lexy grammar)."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from mdrlbt.bt.script.errors import ScriptSyntaxError


class TokenKind(Enum):
    NUMBER = "number"
    STRING = "string"
    NAME = "name"
    OPERATOR = "operator"
    END = "end of script"


@dataclass(frozen=True, slots=True)
class Token:
    kind: TokenKind
    text: str
    offset: int
    value: object = None


# Longest first, so ":=" wins over ":" and "==" over "=".
_OPERATORS = (
    ":=", "+=", "-=", "*=", "/=", "==", "!=", "<=", ">=", "&&", "||", "..",
    "+", "-", "*", "/", "<", ">", "!", "~", "&", "|", "^", "?", ":", ";", "(", ")", "=",
)  # fmt: skip
_HEX_DIGITS = frozenset("0123456789abcdefABCDEF")
_SPACE = frozenset(" \t\r\n")


def _is_name_start(char: str) -> bool:
    return char.isascii() and (char.isalpha() or char in "_@")


def _is_name_char(char: str) -> bool:
    return char.isascii() and (char.isalnum() or char == "_")


def _number(text: str, start: int) -> Token:
    end = start
    if text.startswith(("0x", "0X"), start):
        end = start + 2
        while end < len(text) and text[end] in _HEX_DIGITS:
            end += 1
        if end == start + 2:
            raise ScriptSyntaxError("a hexadecimal number needs digits after '0x'", start)
        return Token(TokenKind.NUMBER, text[start:end], start, int(text[start:end], 16))
    while end < len(text) and text[end].isdigit():
        end += 1
    is_real = False
    if end + 1 < len(text) and text[end] == "." and text[end + 1].isdigit():
        is_real = True
        end += 1
        while end < len(text) and text[end].isdigit():
            end += 1
    if end < len(text) and text[end] in "eE":
        exponent = end + 1
        if exponent < len(text) and text[exponent] in "+-":
            exponent += 1
        if exponent < len(text) and text[exponent].isdigit():
            is_real = True
            end = exponent
            while end < len(text) and text[end].isdigit():
                end += 1
    literal = text[start:end]
    if end < len(text) and _is_name_char(text[end]):
        raise ScriptSyntaxError(f"invalid number {text[start : end + 1]!r}", start)
    return Token(TokenKind.NUMBER, literal, start, float(literal) if is_real else int(literal))


def tokenize(text: str) -> list[Token]:
    """All tokens of ``text``, ending with an END token; offsets are 0-based."""
    tokens: list[Token] = []
    position = 0
    length = len(text)
    while position < length:
        char = text[position]
        if char in _SPACE:
            position += 1
        elif char.isascii() and char.isdigit():
            token = _number(text, position)
            tokens.append(token)
            position += len(token.text)
        elif _is_name_start(char):
            end = position + 1
            while end < length and _is_name_char(text[end]):
                end += 1
            tokens.append(Token(TokenKind.NAME, text[position:end], position))
            position = end
        elif char == "'":
            end = text.find("'", position + 1)
            if end < 0:
                raise ScriptSyntaxError("unterminated string (strings end with ')", position)
            literal = text[position + 1 : end]
            tokens.append(Token(TokenKind.STRING, text[position : end + 1], position, literal))
            position = end + 1
        else:
            for operator in _OPERATORS:
                if text.startswith(operator, position):
                    tokens.append(Token(TokenKind.OPERATOR, operator, position))
                    position += len(operator)
                    break
            else:
                raise ScriptSyntaxError(f"unexpected character {char!r}", position)
    tokens.append(Token(TokenKind.END, "", length))
    return tokens
