"""Compile a script's syntax tree once into nested closures, shared by every tree instance.

Each closure takes ``slots``, the list of blackboard entries the script names, resolved once
per instance (see :meth:`Script.bind`), so running a script looks nothing up by name.
Semantics follow BT.CPP's ``operators.hpp``: numbers and booleans mix, ``+`` also joins two
strings, ``..`` joins strings and numbers, ``&&``/``||`` evaluate both sides, comparisons
chain and compare floats within float epsilon, a string compared with a number is read as a
number (``'true'``/``'false'`` and enums included). Differences, on purpose: comparisons and
logical operators give Python booleans, integers stay integers until ``/``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from functools import partial
from typing import Any

from mdrlbt.bt.blackboard import UNSET, Blackboard, Entry
from mdrlbt.bt.errors import TickError
from mdrlbt.bt.script import ast

Slots = list[Entry]
Compiled = Callable[[Slots], Any]
_EPS = 1.1920928955078125e-07  # float epsilon, as BT.CPP's IsSame


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float)


def truthy(value: Any) -> bool:
    """A script result as a condition (BT.CPP ``cast<bool>``)."""
    if isinstance(value, str):
        if value in ("true", "1"):
            return True
        if value in ("false", "0"):
            return False
        raise TickError(f"script result {value!r} is not a boolean")
    return bool(value)


def _as_number(value: Any, enums: Mapping[str, int]) -> float:
    if _is_number(value):
        return value
    if value == "true":
        return 1
    if value == "false":
        return 0
    if value in enums:
        return enums[value]
    try:
        return float(value)
    except ValueError:
        raise TickError(f"cannot compare the string {value!r} with a number") from None


def _divide(left: float, right: float) -> float:
    if right == 0:
        return math.nan if left == 0 else math.copysign(math.inf, left) * math.copysign(1, right)
    return left / right


def _arithmetic(operator: str, left: Any, right: Any) -> Any:
    if _is_number(left) and _is_number(right):
        if operator == "+":
            return left + right
        if operator == "-":
            return left - right
        if operator == "*":
            return left * right
        return _divide(left, right)
    if operator == "+" and isinstance(left, str) and isinstance(right, str):
        return left + right
    raise TickError(f"operator {operator!r} is not permitted between {left!r} and {right!r}")


def _text(value: Any) -> str:
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value)


def _concat(left: Any, right: Any) -> str:
    if isinstance(left, str | int | float) and isinstance(right, str | int | float):
        return _text(left) + _text(right)
    raise TickError(f"operator '..' is not permitted between {left!r} and {right!r}")


def _bitwise(operator: str, left: Any, right: Any) -> int:
    if not (_is_number(left) and _is_number(right)) or int(left) != left or int(right) != right:
        raise TickError(f"operator {operator!r} needs integers, got {left!r} and {right!r}")
    if operator == "&":
        return int(left) & int(right)
    if operator == "|":
        return int(left) | int(right)
    return int(left) ^ int(right)


def _compare(operator: str, left: Any, right: Any, enums: Mapping[str, int]) -> bool:
    if isinstance(left, str) != isinstance(right, str):
        left, right = _as_number(left, enums), _as_number(right, enums)
    elif not isinstance(left, str) and not (_is_number(left) and _is_number(right)):
        raise TickError(f"cannot compare {left!r} with {right!r}")
    if operator == "==":
        return abs(left - right) <= _EPS if _is_number(left) else left == right
    if operator == "!=":
        return abs(left - right) > _EPS if _is_number(left) else left != right
    if operator == "<":
        return left < right
    if operator == ">":
        return left > right
    if operator == "<=":
        return left <= right
    return left >= right


class _Compiler:
    def __init__(self, enums: Mapping[str, int]) -> None:
        self.enums = enums
        self.names: list[str] = []

    def slot(self, name: str) -> int:
        if name not in self.names:
            self.names.append(name)
        return self.names.index(name)

    def compile(self, node: ast.Expr) -> Compiled:
        method = getattr(self, "_" + type(node).__name__.lower())
        return method(node)

    def _literal(self, node: ast.Literal) -> Compiled:
        value = node.value
        return lambda slots: value

    def _name(self, node: ast.Name) -> Compiled:
        if node.name in self.enums:
            value = self.enums[node.name]
            return lambda slots: value
        index = self.slot(node.name)
        name = node.name

        def read(slots: Slots) -> Any:
            value = slots[index].value
            if value is UNSET:
                raise TickError(f"script reads {name!r}, which has no value yet")
            return value

        return read

    def _unary(self, node: ast.Unary) -> Compiled:
        operand = self.compile(node.operand)
        operator = node.operator

        def run(slots: Slots) -> Any:
            value = operand(slots)
            if not _is_number(value):
                raise TickError(f"operator {operator!r} is not permitted on {value!r}")
            if operator == "-":
                return -value
            if operator == "!":
                return not value
            if int(value) != value:
                raise TickError(f"operator '~' needs an integer, got {value!r}")
            return ~int(value)

        return run

    def _binary(self, node: ast.Binary) -> Compiled:
        left, right, operator = self.compile(node.left), self.compile(node.right), node.operator
        if operator == "&&":
            return lambda slots: truthy(left(slots)) & truthy(right(slots))
        if operator == "||":
            return lambda slots: truthy(left(slots)) | truthy(right(slots))
        if operator == "..":
            return lambda slots: _concat(left(slots), right(slots))
        if operator in ("&", "|", "^"):
            return lambda slots: _bitwise(operator, left(slots), right(slots))
        return lambda slots: _arithmetic(operator, left(slots), right(slots))

    def _comparison(self, node: ast.Comparison) -> Compiled:
        operands = [self.compile(operand) for operand in node.operands]
        operators = node.operators
        enums = self.enums

        def run(slots: Slots) -> bool:
            left = operands[0](slots)
            for operator, operand in zip(operators, operands[1:], strict=True):
                right = operand(slots)
                if not _compare(operator, left, right, enums):
                    return False
                left = right
            return True

        return run

    def _conditional(self, node: ast.Conditional) -> Compiled:
        condition = self.compile(node.condition)
        then, otherwise = self.compile(node.then), self.compile(node.otherwise)

        def run(slots: Slots) -> Any:
            value = condition(slots)
            chosen = len(value) > 0 if isinstance(value, str) else bool(value)
            return then(slots) if chosen else otherwise(slots)

        return run

    def _assignment(self, node: ast.Assignment) -> Compiled:
        index = self.slot(node.target.name)
        value_of = self.compile(node.value)
        operator, name, enums = node.operator, node.target.name, self.enums

        def run(slots: Slots) -> Any:
            entry = slots[index]
            old = entry.value
            if old is UNSET and operator != ":=":
                if operator == "=":
                    raise TickError(
                        f"blackboard entry {name!r} does not exist yet; use ':=' to create it"
                    )
                raise TickError(f"operator {operator!r} reads {name!r}, which has no value yet")
            value = value_of(slots)
            if operator == ":=" or operator == "=":
                if isinstance(value, str) and _is_number(old) and not isinstance(old, bool):
                    value = _as_number(value, enums)
            else:
                value = _arithmetic(operator[0], old, value)
            entry.value = value
            entry.version += 1
            return value

        return run


class Script:
    """A parsed and compiled script. ``names`` are the blackboard keys it reads or writes."""

    __slots__ = ("source", "names", "_run")

    def __init__(self, source: str, statements: list[ast.Expr], enums: Mapping[str, int]):
        compiler = _Compiler(enums)
        compiled = [compiler.compile(statement) for statement in statements]
        self.source = source
        self.names: tuple[str, ...] = tuple(compiler.names)
        if len(compiled) == 1:
            self._run: Compiled = compiled[0]
        else:

            def run_all(slots: Slots) -> Any:
                result: Any = None
                for statement in compiled:
                    result = statement(slots)
                return result

            self._run = run_all

    def bind(self, blackboard: Blackboard) -> Callable[[], Any]:
        """A zero-argument callable running this script against ``blackboard``."""
        return partial(self._run, [blackboard.entry(name) for name in self.names])

    def __repr__(self) -> str:
        return f"Script({self.source!r})"
