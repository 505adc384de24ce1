"""Syntax tree of a script. ``offset`` is where the node starts in the script text."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Literal:
    value: object
    offset: int


@dataclass(frozen=True, slots=True)
class Name:
    name: str
    offset: int


@dataclass(frozen=True, slots=True)
class Unary:
    operator: str
    operand: Expr
    offset: int


@dataclass(frozen=True, slots=True)
class Binary:
    operator: str
    left: Expr
    right: Expr
    offset: int


@dataclass(frozen=True, slots=True)
class Comparison:
    """A chain ``a < b <= c``: true when every adjacent pair holds (BT.CPP's list operator)."""

    operators: tuple[str, ...]
    operands: tuple[Expr, ...]
    offset: int


@dataclass(frozen=True, slots=True)
class Conditional:
    condition: Expr
    then: Expr
    otherwise: Expr
    offset: int


@dataclass(frozen=True, slots=True)
class Assignment:
    operator: str
    target: Name
    value: Expr
    offset: int


Expr = Literal | Name | Unary | Binary | Comparison | Conditional | Assignment
