"""Signal values as Python expressions: evaluated by a compiled function, or bound and folded into generated code.

A frame's signal values are written once, each as a Python expression of named inputs
(:mod:`eaxle_can.setpoints`). :func:`function` compiles them into the function that returns them
all; :func:`bind` replaces each input by a constant or by the source of an expression that a
generated function evaluates (``command.motor_torque_left``) and folds what is then constant, so
that generated code computes only what varies (:mod:`eaxle_can.sendplan`). Folding evaluates the
constant parts once with the same Python operations, so a bound expression gives bit for bit the
value the unbound one gives.
"""

from __future__ import annotations

import ast
import builtins
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

#: What an input is bound to: a constant, or the source of an expression evaluated where the code runs.
Binding = float | str
#: Names an expression may call besides its inputs (pure functions of constants fold).
BUILTINS = frozenset({"float", "int", "bool", "abs", "min", "max"})


class ExpressionError(ValueError):
    """An expression names something that is neither one of its inputs nor a builtin it may call."""


def inputs(expression: str) -> frozenset[str]:
    """The names ``expression`` reads, builtins it calls excepted."""
    return frozenset(n.id for n in ast.walk(ast.parse(expression, mode="eval")) if isinstance(n, ast.Name)) - BUILTINS


def function(expressions: Sequence[str], names: Sequence[str]) -> Callable[..., tuple[float, ...]]:
    """``f(*names)``: the tuple of ``expressions`` evaluated on the arguments ``names``."""
    extra = sorted(frozenset().union(*map(inputs, expressions)) - set(names))
    if extra:
        raise ExpressionError(f"the expressions read {', '.join(extra)}, which are not among {', '.join(names)}")
    source = f"def values({', '.join(names)}):\n    return ({''.join(e + ', ' for e in expressions)})\n"
    env: dict[str, Any] = {}
    exec(compile(source, "<eaxle_can values>", "exec"), env)
    return env["values"]  # type: ignore[no-any-return]


def bind(expression: str, bindings: Mapping[str, Binding]) -> Binding:
    """``expression`` with every input bound: a constant if nothing it reads varies, else the source to evaluate.

    A ``str`` binding is source read where the code runs; anything else is a constant. Every part of
    the result that reads no such source is folded: evaluated now, as the unbound expression would
    evaluate it (a conditional whose test folds becomes its branch).
    """
    tree = ast.parse(expression, mode="eval")
    unbound = sorted(inputs(expression) - set(bindings))
    if unbound:
        raise ExpressionError(f"{expression!r}: no binding for {', '.join(unbound)}")
    folded = _Fold(bindings).visit(tree.body)
    known, value = _value(folded)
    return value if known else ast.unparse(folded)


def _constant(value: Any) -> ast.expr:
    """A node of ``value`` whose source reads back the same value (a negative number or −0.0 as a negation)."""
    if isinstance(value, float) and (value < 0.0 or math.copysign(1.0, value) < 0.0):
        return ast.UnaryOp(ast.USub(), ast.Constant(-value))
    if isinstance(value, int) and not isinstance(value, bool) and value < 0:
        return ast.UnaryOp(ast.USub(), ast.Constant(-value))
    return ast.Constant(value)


def _value(node: ast.expr) -> tuple[bool, Any]:
    """(True, the value) of a folded constant node, (False, None) of anything that varies."""
    if isinstance(node, ast.Constant):
        return True, node.value
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub) and isinstance(node.operand, ast.Constant):
        value: Any = node.operand.value
        return True, -value
    return False, None


class _Fold(ast.NodeTransformer):
    """Inputs replaced by their bindings, constant parts evaluated (bottom up)."""

    def __init__(self, bindings: Mapping[str, Binding]) -> None:
        self.bindings = bindings

    def visit_Name(self, node: ast.Name) -> ast.expr:
        if node.id in BUILTINS and node.id not in self.bindings:
            return node
        bound = self.bindings[node.id]
        if isinstance(bound, str):
            return ast.parse(bound, mode="eval").body
        return _constant(bound)

    def visit_IfExp(self, node: ast.IfExp) -> ast.expr:
        test = self.visit(node.test)
        known, value = _value(test)
        if known:
            return self.visit(node.body if value else node.orelse)  # type: ignore[no-any-return]
        return ast.IfExp(test, self.visit(node.body), self.visit(node.orelse))

    def generic_visit(self, node: ast.AST) -> ast.AST:
        node = super().generic_visit(node)
        if not isinstance(node, (ast.UnaryOp, ast.BinOp, ast.BoolOp, ast.Compare, ast.Call)):
            return node
        if isinstance(node, ast.Call):
            callee = node.func
            if node.keywords or not (isinstance(callee, ast.Name) and callee.id in BUILTINS):
                return node
            operands = list(node.args)
        else:
            operands = [c for c in ast.iter_child_nodes(node) if isinstance(c, ast.expr)]
        if not all(_value(c)[0] for c in operands):
            return node
        code = compile(ast.fix_missing_locations(ast.Expression(node)), "<eaxle_can fold>", "eval")
        return _constant(eval(code, {"__builtins__": builtins}))
