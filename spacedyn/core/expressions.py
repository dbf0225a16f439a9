"""Whitelisted arithmetic for robot-file fields.

A field such as ``L1/2`` or ``-pi/2`` is parsed with :mod:`ast` and rebuilt as a
sympy expression node by node. Only numbers, known parameter names, the
constants ``pi`` and ``e``, the operators ``+ - * / **`` and the functions
``sin cos tan sqrt`` are accepted; anything else (attribute access, other calls,
strings, comprehensions, ...) is refused before sympy sees it. Nothing from a
file is ever passed to ``eval`` or ``sympify``.
"""

from __future__ import annotations

import ast
import math
import numbers
import operator
import re

import numpy as np
import sympy as sp

MAX_LENGTH = 200
MAX_DEPTH = 32
MAX_EXPONENT = 16
MAX_MAGNITUDE = 1e300  # larger constants are refused: they are typos, and exact powers of them never finish

CONSTANTS = {"pi": sp.pi, "e": sp.E}
FUNCTIONS = {"sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "sqrt": sp.sqrt}
RESERVED = frozenset(CONSTANTS) | frozenset(FUNCTIONS)
_DEGREES = re.compile(r"\d\s*(deg|°)", re.IGNORECASE)

_BINARY = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}
_UNARY = {ast.USub: operator.neg, ast.UAdd: operator.pos}


class ExpressionError(ValueError):
    """The text is not an accepted expression; the message says why."""


def number(value: int | float) -> sp.Expr:
    """A YAML number as an exact sympy number (int -> Integer, float -> Float)."""
    if isinstance(value, bool):
        raise ExpressionError(f"expected a number, got the boolean {value!r}")
    if not isinstance(value, numbers.Real):
        raise ExpressionError(f"expected a number, got {value!r}")
    if isinstance(value, numbers.Integral):
        if abs(value) > MAX_MAGNITUDE:
            raise ExpressionError(f"the number has {len(str(abs(value)))} digits; at most 1e300 is accepted")
        return sp.Integer(int(value))
    if not math.isfinite(value):
        raise ExpressionError(f"must be finite, got {value!r}")
    return sp.Float(float(value))


def as_expr(value) -> sp.Expr:
    """A sympy object or a Python/numpy number as a sympy expression; text is refused.

    Used wherever a value may be a plain number, instead of ``sympify``, which
    would parse a string.
    """
    if isinstance(value, (sp.Basic, sp.MatrixBase)):
        return value
    if isinstance(value, str):
        shown = repr(value) if len(value) <= 60 else repr(value[:57]) + "..."
        raise TypeError(f"expected a number or a sympy expression, got the text {shown}; text is never "
                        "evaluated (to read a formula, use spacedyn.core.expressions.parse_expression(text, "
                        "robot.symbols), the robot file's whitelist)")
    return number(value)


def as_matrix(value) -> sp.Matrix:
    """Nested lists/tuples, a numpy array, a sympy matrix or a scalar as a sympy Matrix, every entry
    through :func:`as_expr`: text anywhere inside is refused (``sp.Matrix`` itself would parse it).

    A flat sequence becomes a column; a scalar a 1x1 matrix.
    """
    if isinstance(value, sp.MatrixBase):
        return sp.Matrix(value)
    if isinstance(value, np.ndarray):
        if value.ndim > 2:
            raise ValueError(f"expected a vector or a matrix, got an array of shape {value.shape}")
        value = value.tolist() if value.ndim else value.item()
    if isinstance(value, (list, tuple)):
        if any(isinstance(v, (list, tuple, np.ndarray, sp.MatrixBase)) for v in value):
            rows = [list(as_matrix(v)) for v in value]
            if len({len(r) for r in rows}) > 1:
                raise ValueError("the rows of the matrix have different lengths")
            return sp.Matrix(rows)
        return sp.Matrix([as_expr(v) for v in value])
    return sp.Matrix([[as_expr(value)]])


def parse_expression(text: str, symbols: dict[str, sp.Symbol]) -> sp.Expr:
    """Parse ``text`` into a sympy expression over ``symbols`` (name -> Symbol).

    Raises :class:`ExpressionError` for anything outside the whitelist, an
    unknown name, or a result that is not a finite real quantity.
    """
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"expression longer than {MAX_LENGTH} characters")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        hint = ""
        if _DEGREES.search(text):
            hint = "; angles are in rad: write 90 degrees as pi/2, or 170 degrees as 170*pi/180"
        raise ExpressionError(f"not a valid expression: {text!r} ({exc.msg}{hint})") from None
    expr = _build(tree.body, symbols, depth=0)
    if expr.has(sp.zoo, sp.oo, -sp.oo, sp.nan):
        raise ExpressionError(f"{text!r} is not finite")
    return expr


def _bounded(expr: sp.Expr) -> sp.Expr:
    """Refuse constant results beyond MAX_MAGNITUDE, checked at every node so nested powers stop early."""
    if expr.is_number:
        value = complex(expr.evalf(15))
        if not (math.isfinite(value.real) and math.isfinite(value.imag)) or abs(value) > MAX_MAGNITUDE:
            raise ExpressionError("the value is too large (over 1e300) or not finite")
    return expr


def _is_zero(expr: sp.Expr) -> bool:
    """Exactly zero, or a constant that evaluation cannot tell from zero (``sin(1)**2 + cos(1)**2 - 1``,
    which floating point would turn into 1e-16 and so a division by it into 1e16)."""
    if expr.is_zero:
        return True
    if not expr.is_number:
        return False
    try:
        expr.evalf(30, strict=True)
    except sp.core.evalf.PrecisionExhausted:
        return True
    return False


def _build(node: ast.AST, symbols: dict[str, sp.Symbol], depth: int) -> sp.Expr:
    if depth > MAX_DEPTH:
        raise ExpressionError("expression nested too deeply")
    if isinstance(node, ast.Constant):
        if isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
            return number(node.value)
        raise ExpressionError(f"{node.value!r} is not a number")
    if isinstance(node, ast.Name):
        if node.id in symbols:
            return symbols[node.id]
        if node.id in CONSTANTS:
            return CONSTANTS[node.id]
        known = ", ".join(sorted(symbols)) or "none defined"
        raise ExpressionError(f"unknown name {node.id!r} (parameters: {known})")
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
        return _UNARY[type(node.op)](_build(node.operand, symbols, depth + 1))
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        left = _build(node.left, symbols, depth + 1)
        right = _build(node.right, symbols, depth + 1)
        if isinstance(node.op, ast.Pow) and not (right.is_number and abs(float(right)) <= MAX_EXPONENT):
            raise ExpressionError(f"exponents must be numbers of magnitude at most {MAX_EXPONENT}")
        if isinstance(node.op, ast.Div) and _is_zero(right):
            raise ExpressionError("division by zero")
        return _bounded(_BINARY[type(node.op)](left, right))
    if isinstance(node, ast.Call):
        name = node.func.id if isinstance(node.func, ast.Name) else None
        if name not in FUNCTIONS:
            raise ExpressionError(f"only the functions {', '.join(FUNCTIONS)} may be called")
        if len(node.args) != 1 or node.keywords:
            raise ExpressionError(f"{name}() takes exactly one argument")
        return _bounded(FUNCTIONS[name](_build(node.args[0], symbols, depth + 1)))
    raise ExpressionError(f"{type(node).__name__} is not allowed in an expression (use numbers, "
                          "parameter names, + - * / **, pi, sin, cos, tan, sqrt)")
