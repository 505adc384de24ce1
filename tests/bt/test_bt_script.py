"""BT.CPP's script language: values, precedence, assignment, errors with their columns."""

from __future__ import annotations

import math
import re

import pytest

from mdrlbt.bt.blackboard import Blackboard
from mdrlbt.bt.errors import TickError
from mdrlbt.bt.script import MAX_DEPTH, MAX_NESTING, ScriptSyntaxError, parse_script


def run(source: str, **entries: object) -> tuple[object, dict[str, object]]:
    board = Blackboard()
    for key, value in entries.items():
        board[key] = value
    return parse_script(source).bind(board)(), board.as_dict()


VALUES = [
    ("1 + 2 * 3", 7),
    ("(1 + 2) * 3", 9),
    ("10 - 4 - 3", 3),
    ("7 / 2", 3.5),
    ("-2 * 3", -6),
    ("2 * -3", -6),
    ("0x1F", 31),
    ("1.5e2", 150.0),
    ("'ab' + 'cd'", "abcd"),
    ("'n=' .. 3", "n=3"),
    ("1 + 2 .. 'x'", "3x"),
    ("6 & 3", 2),
    ("6 | 3", 7),
    ("6 ^ 3", 5),
    ("~0", -1),
    ("!true", False),
    ("!0", True),
    ("1 < 2", True),
    ("1 < 2 < 3", True),
    ("3 > 2 > 2", False),
    ("0.1 + 0.2 == 0.3", True),
    ("'a' == 'a'", True),
    ("'2' == 2", True),
    ("'true' == 1", True),
    ("true && false", False),
    ("true || false && false", False),  # one level, left to right, as in BT.CPP
    ("false && true || true", True),
    ("2 > 1 ? 'yes' : 'no'", "yes"),
    ("0 ? 'yes' : 'no'", "no"),
    ("'' ? 1 : 2", 2),
    ("1; 2; 3", 3),
    ("1;", 1),
]


@pytest.mark.parametrize(("source", "expected"), VALUES)
def test_values(source: str, expected: object) -> None:
    value, _board = run(source)
    assert value == expected
    assert type(value) is type(expected)


ASSIGNMENTS = [
    ("x := 3", {}, {"x": 3}),
    ("x := 1; x += 4; x *= 3; x -= 1; x /= 2", {}, {"x": 7.0}),
    ("s := 'a'; s += 'b'", {}, {"s": "ab"}),
    ("x = 5", {"x": 1}, {"x": 5}),
    ("x = '5'", {"x": 1}, {"x": 5.0}),  # a string assigned to a number entry is read as one
    ("y := x > 2 ? x : 0", {"x": 4}, {"x": 4, "y": 4}),
    ("a := b := 1", None, None),
]


@pytest.mark.parametrize(("source", "before", "after"), ASSIGNMENTS[:-1])
def test_assignments(source: str, before: dict, after: dict) -> None:
    _value, board = run(source, **before)
    assert board == after


def test_division_by_zero_follows_ieee() -> None:
    assert run("1 / 0")[0] == math.inf
    assert math.isnan(run("0 / 0")[0])


SYNTAX_ERRORS = [
    ("x := ", "expected a value, a name or '(', found end of script", 6),
    ("(1 + 2", "expected ')', found end of script", 7),
    ("'abc", "unterminated string (strings end with ')", 1),
    ("1 + * 2", "expected a value, a name or '(', found '*'", 5),
    ("x + 1 & 2", "cannot mix arithmetic and bitwise operators without parentheses", 7),
    ("!x + 1", "cannot mix arithmetic and bitwise operators without parentheses", 4),
    ("'a' .. 1 | 2", "cannot mix bitwise and string '..' operators without parentheses", 10),
    ("3 = 4", "the left side of '=' must be a blackboard entry name", 1),
    ("a := b := 1", "expected ';' between statements, found ':='", 8),
    ("a ? b : c ? d : e", "expected ';' between statements, found '?'", 11),
    ("x $ 1", "unexpected character '$'", 3),
    ("12abc", "invalid number '12a'", 1),
    ("1 2", "expected ';' between statements, found '2'", 3),
    ("a ? b", "expected ':' of the '?' operator, found end of script", 6),
]


@pytest.mark.parametrize(("source", "message", "column"), SYNTAX_ERRORS)
def test_syntax_errors(source: str, message: str, column: int) -> None:
    with pytest.raises(ScriptSyntaxError, match=f"^{re.escape(message)} \\(column {column}\\)$"):
        parse_script(source)
    try:
        parse_script(source)
    except ScriptSyntaxError as error:
        assert (error.message, error.column) == (message, column)


@pytest.mark.parametrize(
    ("source", "message", "column"),
    [
        (
            "(" * 100 + "1" + ")" * 100,
            f"expression nested too deeply (more than {MAX_NESTING} levels)",
            66,
        ),
        ("-" * 100 + "1", f"expression nested too deeply (more than {MAX_NESTING} levels)", 65),
        (
            "+".join(["1"] * 10_000),
            f"expression nested too deeply (more than {MAX_DEPTH} levels)",
            400,
        ),
        (
            "||".join(["1"] * 10_000),
            f"expression nested too deeply (more than {MAX_DEPTH} levels)",
            599,
        ),
    ],
)
def test_deep_input_is_a_syntax_error_not_a_recursion_error(
    source: str, message: str, column: int
) -> None:
    with pytest.raises(ScriptSyntaxError) as caught:
        parse_script(source)
    assert (caught.value.message, caught.value.column) == (message, column)


def test_nesting_up_to_the_limit_evaluates() -> None:
    assert run("(" * MAX_NESTING + "1" + ")" * MAX_NESTING)[0] == 1
    assert run("+".join(["1"] * MAX_DEPTH))[0] == MAX_DEPTH


RUNTIME_ERRORS = [
    ("y + 1", "script reads 'y', which has no value yet"),
    ("y = 1", "blackboard entry 'y' does not exist yet; use ':=' to create it"),
    ("y += 1", "operator '+=' reads 'y', which has no value yet"),
    ("'a' - 1", "operator '-' is not permitted between 'a' and 1"),
    ("1.5 & 1", "operator '&' needs integers, got 1.5 and 1"),
    ("'abc' < 1", "cannot compare the string 'abc' with a number"),
    ("-'a'", "operator '-' is not permitted on 'a'"),
]


@pytest.mark.parametrize(("source", "message"), RUNTIME_ERRORS)
def test_runtime_errors(source: str, message: str) -> None:
    with pytest.raises(TickError, match=f"^{re.escape(message)}$"):
        run(source)


def test_names_are_bound_once_to_entries() -> None:
    board = Blackboard()
    script = parse_script("count := 0; count += step").bind(board)
    board["step"] = 2
    script()
    board["step"] = 5
    script()
    assert board["count"] == 5
    assert parse_script("count += step").names == ("count", "step")


def test_enums_are_constants() -> None:
    script = parse_script("state := RUNNING; state == 1", enums={"RUNNING": 1})
    assert script.names == ("state",)
    assert script.bind(Blackboard())() is True
