"""Recursive-descent parser for BehaviorTree.CPP's script grammar (``operators.hpp``).

Levels, loosest first, as in BT.CPP's lexy ``Expression``:

    statements   expr (';' expr)*               a trailing ';' is allowed
    assignment   conditional [(':=' | '=' | '+=' | '-=' | '*=' | '/=') conditional]
    conditional  logical ['?' assignment ':' logical]
    logical      comparison (('&&' | '||') comparison)*   one level, left to right
    comparison   operand (('==' | '!=' | '<' | '>' | '<=' | '>=') operand)*   chained
    operand      one group, never mixed without parentheses:
                   math    '-'x, '*' '/', '+' '-', and '..' over math terms
                   bitwise '!'x '~'x, '&', '|' '^'
    atom         '(' assignment ')' | true | false | name | number | 'string'

Like BT.CPP, ``&&`` and ``||`` bind equally (``a || b && c`` is ``(a || b) && c``) and
``x ? y : z`` and assignments do not chain without parentheses. Nesting deeper than
``MAX_NESTING`` (parentheses) or ``MAX_DEPTH``
(operators) is a syntax error, so no input can exhaust Python's stack.
"""

from __future__ import annotations

from mdrlbt.bt.script import ast
from mdrlbt.bt.script.errors import ScriptSyntaxError
from mdrlbt.bt.script.lexer import Token, TokenKind, tokenize

MAX_DEPTH = 200
"""Most levels a script's syntax tree may have (operators inside operators)."""
MAX_NESTING = 64
"""Most parentheses and prefix operators one inside the other."""

_ASSIGN = frozenset({":=", "=", "+=", "-=", "*=", "/="})
_LOGICAL = frozenset({"&&", "||"})
_COMPARE = frozenset({"==", "!=", "<", ">", "<=", ">="})
# Binary operators of the operand level: binding power and group.
_OPERAND_OPS: dict[str, tuple[int, str]] = {
    "..": (1, "concat"),
    "+": (2, "math"),
    "-": (2, "math"),
    "*": (3, "math"),
    "/": (3, "math"),
    "|": (1, "bits"),
    "^": (1, "bits"),
    "&": (2, "bits"),
}
_PREFIX_GROUP = {"-": "math", "!": "bits", "~": "bits"}
_GROUP_WORDS = {"math": "arithmetic", "bits": "bitwise", "concat": "string '..'"}


def _compatible(outer: str, inner: str | None) -> bool:
    return inner is None or inner == outer or (outer == "concat" and inner == "math")


class _Parser:
    def __init__(self, text: str) -> None:
        self.tokens = tokenize(text)
        self.index = 0
        self.depth = -1  # the top-level statement is not nesting
        # Height of every node built so far (by id), so evaluating the tree stays shallow.
        self.heights: dict[int, int] = {}

    # -- token helpers ---------------------------------------------------------------
    @property
    def current(self) -> Token:
        return self.tokens[self.index]

    def at(self, text: str) -> bool:
        token = self.tokens[self.index]
        return token.kind is TokenKind.OPERATOR and token.text == text

    def advance(self) -> Token:
        token = self.tokens[self.index]
        self.index += 1
        return token

    def expect(self, text: str, what: str) -> Token:
        if not self.at(text):
            raise self.unexpected(f"expected {what}")
        return self.advance()

    def unexpected(self, expectation: str) -> ScriptSyntaxError:
        token = self.current
        found = "end of script" if token.kind is TokenKind.END else repr(token.text)
        return ScriptSyntaxError(f"{expectation}, found {found}", token.offset)

    def nest(self, offset: int) -> None:
        self.depth += 1
        if self.depth > MAX_NESTING:
            raise ScriptSyntaxError(
                f"expression nested too deeply (more than {MAX_NESTING} levels)", offset
            )

    def track(self, node: ast.Expr, *children: ast.Expr) -> ast.Expr:
        height = 1 + max(self.heights.get(id(child), 1) for child in children)
        if height > MAX_DEPTH:
            raise ScriptSyntaxError(
                f"expression nested too deeply (more than {MAX_DEPTH} levels)", node.offset
            )
        self.heights[id(node)] = height
        return node

    # -- grammar ---------------------------------------------------------------------
    def statements(self) -> list[ast.Expr]:
        result: list[ast.Expr] = []
        while self.current.kind is not TokenKind.END:
            result.append(self.assignment())
            if self.current.kind is TokenKind.END:
                break
            self.expect(";", "';' between statements")
        return result

    def assignment(self) -> ast.Expr:
        start = self.current.offset
        self.nest(start)
        left = self.conditional()
        if self.current.kind is TokenKind.OPERATOR and self.current.text in _ASSIGN:
            operator = self.advance()
            if not isinstance(left, ast.Name):
                raise ScriptSyntaxError(
                    f"the left side of {operator.text!r} must be a blackboard entry name",
                    start,
                )
            value = self.conditional()
            left = self.track(ast.Assignment(operator.text, left, value, operator.offset), value)
        self.depth -= 1
        return left

    def conditional(self) -> ast.Expr:
        condition = self.logical()
        if not self.at("?"):
            return condition
        question = self.advance()
        then = self.assignment()
        self.expect(":", "':' of the '?' operator")
        otherwise = self.logical()
        node = ast.Conditional(condition, then, otherwise, question.offset)
        return self.track(node, condition, then, otherwise)

    def logical(self) -> ast.Expr:
        left = self.comparison()
        while self.current.kind is TokenKind.OPERATOR and self.current.text in _LOGICAL:
            operator = self.advance()
            right = self.comparison()
            left = self.track(ast.Binary(operator.text, left, right, operator.offset), left, right)
        return left

    def comparison(self) -> ast.Expr:
        start = self.current.offset
        operands = [self.operand()]
        operators: list[str] = []
        while self.current.kind is TokenKind.OPERATOR and self.current.text in _COMPARE:
            operators.append(self.advance().text)
            operands.append(self.operand())
        if not operators:
            return operands[0]
        return self.track(ast.Comparison(tuple(operators), tuple(operands), start), *operands)

    def operand(self) -> ast.Expr:
        expr, _group = self.binary(0)
        return expr

    def binary(self, min_power: int) -> tuple[ast.Expr, str | None]:
        """Precedence climbing over the operand-level operators, checking BT.CPP's groups."""
        left, left_group = self.prefix()
        while True:
            token = self.current
            spec = _OPERAND_OPS.get(token.text) if token.kind is TokenKind.OPERATOR else None
            if spec is None or spec[0] <= min_power:
                return left, left_group
            power, group = spec
            if not _compatible(group, left_group):
                raise self.mixed(left_group, group, token.offset)
            self.advance()
            right, right_group = self.binary(power)
            if not _compatible(group, right_group):
                raise self.mixed(right_group, group, token.offset)
            left = self.track(ast.Binary(token.text, left, right, token.offset), left, right)
            left_group = group

    @staticmethod
    def mixed(inner: str | None, outer: str, offset: int) -> ScriptSyntaxError:
        words = sorted({_GROUP_WORDS[inner or outer], _GROUP_WORDS[outer]})
        return ScriptSyntaxError(
            f"cannot mix {words[0]} and {words[-1]} operators without parentheses", offset
        )

    def prefix(self) -> tuple[ast.Expr, str | None]:
        token = self.current
        if token.kind is TokenKind.OPERATOR and token.text in _PREFIX_GROUP:
            self.advance()
            self.nest(token.offset)
            group = _PREFIX_GROUP[token.text]
            operand, inner = self.prefix()
            self.depth -= 1
            if inner is not None and inner != group:
                raise self.mixed(inner, group, token.offset)
            return self.track(ast.Unary(token.text, operand, token.offset), operand), group
        return self.atom(), None

    def atom(self) -> ast.Expr:
        token = self.current
        if token.kind is TokenKind.NUMBER or token.kind is TokenKind.STRING:
            self.advance()
            return ast.Literal(token.value, token.offset)
        if token.kind is TokenKind.NAME:
            self.advance()
            if token.text in ("true", "false"):
                return ast.Literal(token.text == "true", token.offset)
            return ast.Name(token.text, token.offset)
        if self.at("("):
            self.advance()
            inner = self.assignment()
            self.expect(")", "')'")
            return inner
        raise self.unexpected("expected a value, a name or '('")


def parse(text: str) -> list[ast.Expr]:
    """The statements of ``text``; raises :class:`ScriptSyntaxError` with the offset."""
    return _Parser(text).statements()
