"""Signal expressions: bound and folded, they give bit for bit what the unbound expressions give."""

from __future__ import annotations

import math
import struct
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from eaxle_can.expressions import ExpressionError, bind, function, inputs
from eaxle_can.setpoints import (
    CLUTCH_EXPRESSIONS,
    CLUTCH_INPUTS,
    MODE_EXPRESSIONS,
    MODE_INPUTS,
    MOTOR_EXPRESSIONS,
    MOTOR_INPUTS,
)

FRAMES = [(MOTOR_EXPRESSIONS, MOTOR_INPUTS), (CLUTCH_EXPRESSIONS, CLUTCH_INPUTS), (MODE_EXPRESSIONS, MODE_INPUTS)]
#: anything an input may be: floats of every kind (NaN, infinities, −0.0), ints, bools
VALUE = st.one_of(st.floats(), st.integers(-(2**40), 2**40), st.booleans(), st.sampled_from([-0.0, 0.0, 21.0]))


def same(a: Any, b: Any) -> bool:
    """Equal as the send path sees them: the same type and, for floats, the same bits (NaN, −0.0)."""
    if isinstance(a, float) and isinstance(b, float):
        return struct.pack("<d", a) == struct.pack("<d", b) or (math.isnan(a) and math.isnan(b))
    return type(a) is type(b) and a == b


@settings(max_examples=500)
@given(data=st.data())
def test_a_bound_expression_is_the_unbound_one(data: st.DataObject) -> None:
    """Some inputs constants, the others read where the code runs: the folded source evaluates to the same value."""
    expressions, names = data.draw(st.sampled_from(FRAMES))
    values = {n: data.draw(VALUE, label=n) for n in names}
    fixed = data.draw(st.sets(st.sampled_from(names)))
    bindings: dict[str, float | str] = {n: values[n] if n in fixed else f"given[{n!r}]" for n in names}
    expected = function(tuple(expressions.values()), names)(*(values[n] for n in names))
    for expression, want in zip(expressions.values(), expected, strict=True):
        bound = bind(expression, bindings)
        if isinstance(bound, str):
            assert inputs(expression) - fixed, f"{expression!r} with {sorted(fixed)} constant should fold"
            got = eval(bound, {"given": values})
        else:
            assert not inputs(expression) - fixed  # a constant only when nothing it reads varies
            got = bound
        assert same(got, want), (expression, bindings, bound)


def test_constants_fold_and_what_varies_stays_source() -> None:
    on: dict[str, float | str] = {"torque": "command.motor_torque_left", "torque_limit": 21.0, "enabled": True}
    assert bind(MOTOR_EXPRESSIONS["TorqueCommand"], on) == "command.motor_torque_left * 1.0"
    assert bind(MOTOR_EXPRESSIONS["TorqueLimitNegative"], on) == -21.0
    off = bind(MOTOR_EXPRESSIONS["TorqueLimitNegative"], {**on, "enabled": False})
    assert off == 0.0 and math.copysign(1.0, off) == -1.0  # −21·0 is −0.0, as the unbound expression gives
    assert bind(CLUTCH_EXPRESSIONS["LockC1"], {"lock_c1": "c.lock"}) == "1.0 if c.lock else 0.0"
    assert bind(MODE_EXPRESSIONS["Mode"], {"mode": 3}) == 3.0


def test_a_folded_negative_constant_keeps_its_sign_in_the_source() -> None:
    """−2.0 as the base of a power is (−2.0)**y, not −(2.0**y)."""
    source = bind("x ** y", {"x": -2.0, "y": "y"})
    assert isinstance(source, str) and eval(source, {"y": 2.0}) == 4.0


def test_unknown_names_are_refused() -> None:
    with pytest.raises(ExpressionError, match="no binding for torque"):
        bind("torque * 2.0", {})
    with pytest.raises(ExpressionError, match="read speed, which are not among torque"):
        function(("torque * speed",), ("torque",))
