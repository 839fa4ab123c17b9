"""Safe arithmetic on named parameters, for rover templates.

Expressions are parsed with :mod:`ast` and evaluated node by node; only numbers, names,
``+ - * / **`` and parentheses are accepted, so a template can never run code.
"""

from __future__ import annotations

import ast
import math
import operator
from collections.abc import Callable, Mapping

from rot_ros.errors import ConfigError

MAX_LENGTH = 500
"""Longest expression accepted [characters]."""

_BINARY: dict[type, Callable[[float, float], float]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}
_UNARY: dict[type, Callable[[float], float]] = {ast.UAdd: operator.pos, ast.USub: operator.neg}

CONSTANTS = {"pi": math.pi}
"""Names every expression may use besides the parameters."""


def evaluate(expression: str, names: Mapping[str, float]) -> float:
    """Evaluate an arithmetic expression.

    Args:
        expression: E.g. ``"wheel_radius + 0.08"`` or ``"2700 * (a * b) ** 2 / 12"``.
        names: Values of the names the expression may use (plus :data:`CONSTANTS`).

    Returns:
        The finite value.

    Raises:
        ConfigError: The text is not such an expression, uses an unknown name or another
            construct (calls, attributes, comparisons, ...), or its value is not finite
            (division by zero, overflow, complex power).
    """
    if len(expression) > MAX_LENGTH:
        raise ConfigError(f"expression longer than {MAX_LENGTH} characters: {expression[:40]}...")
    try:
        tree = ast.parse(expression.strip(), mode="eval")
    except SyntaxError:
        raise ConfigError(f"expression {expression!r} is not valid arithmetic") from None
    scope = {**CONSTANTS, **names}
    try:
        value = _value(tree.body, scope, expression)
    except (ZeroDivisionError, OverflowError):
        raise ConfigError(f"expression {expression!r} has no finite value") from None
    if isinstance(value, complex) or not math.isfinite(value):
        raise ConfigError(f"expression {expression!r} has no finite real value")
    return value


def _value(node: ast.AST, scope: Mapping[str, float], expression: str) -> float:
    if isinstance(node, ast.Constant):
        if isinstance(node.value, bool) or not isinstance(node.value, int | float):
            raise ConfigError(f"expression {expression!r}: {node.value!r} is not a number")
        return float(node.value)
    if isinstance(node, ast.Name):
        if node.id not in scope:
            raise ConfigError(
                f"expression {expression!r} uses unknown name {node.id!r}; known: "
                f"{', '.join(sorted(scope))}"
            )
        return float(scope[node.id])
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        left = _value(node.left, scope, expression)
        right = _value(node.right, scope, expression)
        return _BINARY[type(node.op)](left, right)
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
        return _UNARY[type(node.op)](_value(node.operand, scope, expression))
    raise ConfigError(
        f"expression {expression!r} may only use numbers, names, + - * / ** and parentheses"
    )
