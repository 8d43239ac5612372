"""Fault sources: /diagnostics classification and latch, plausibility, clutch temperatures, SetMode requests."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from eaxle_model.modes import Clutch, Fault, Mode
from eaxle_runtime.diagnostics import ERROR, STALE
from eaxle_runtime.messages import SetMode
from eaxle_supervisor import thermal
from eaxle_supervisor.faults import DiagnosticFaults, classify, implausible
from eaxle_supervisor.forcing import MODE_AUTO, from_parameters, from_request

from .support import PARAMS, replaced, sample

P = PARAMS.faults
OK, WARN = 0, 1


@pytest.mark.parametrize(
    ("level", "name", "message", "fault"),
    [
        (ERROR, "eaxle_can/frame/InverterActual1Left", "timeout", Fault.CAN_TIMEOUT),
        (ERROR, "eaxle_can/inverter/left", "inverter error 2310", Fault.MOTOR),
        (ERROR, "eaxle_can/clutch/c1", "actuator fault OVERCURRENT", Fault.ACTUATOR),
        (ERROR, "eaxle_can/bus", "bus in error state", Fault.CAN_TIMEOUT),
        (STALE, "eaxle_can/inverter/right", "no actual values", Fault.CAN_TIMEOUT),
        (WARN, "eaxle_can/bus", "no fresh command: sending safe setpoints", Fault.NONE),
        (OK, "eaxle_can/clutch/c2", "ok", Fault.NONE),
        (ERROR, "recorder", "cannot write the bag", Fault.NONE),
    ],
)
def test_classify_the_bridge_statuses(level: int, name: str, message: str, fault: Fault) -> None:
    assert classify(level, name, message, P) == fault


def test_diagnostic_latch_clears_by_name_skips_its_own_and_waits_out_stale() -> None:
    latch = DiagnosticFaults(P, ignore_prefix="supervisor")
    latch.update([(STALE, "eaxle_can/frame/ClutchStatus", "waiting for the first frame")])
    assert latch.active(started=False) == Fault.NONE
    assert latch.active(started=True) == Fault.CAN_TIMEOUT
    latch.update([(OK, "eaxle_can/frame/ClutchStatus", "ok"), (ERROR, "supervisor", "fault MOTOR")])
    assert latch.active(started=True) == Fault.NONE
    latch.update([(ERROR, "eaxle_can/inverter/left", "inverter error 1"), (ERROR, "eaxle_can/clutch/c2", "x")])
    latch.update([(OK, "eaxle_can/bus", "ok")])
    assert latch.active(started=False) == Fault.MOTOR
    latch.update([(WARN, "eaxle_can/inverter/left", "derating")])
    assert latch.active(started=False) == Fault.ACTUATOR


def test_plausible_sample_and_each_implausible_value() -> None:
    w_max = PARAMS.axle.motor.speed_max
    ok = sample(20.0)
    assert not implausible(ok, P, w_max)
    for field, value in [
        ("v_x", P.speed_max * 1.01),
        ("omega_m_left", -P.motor_speed_factor * w_max * 1.01),
        ("torque_request", -1.0),
        ("torque_request", P.torque_request_max + 1.0),
        ("delta_tw_request", -P.delta_tw_max - 1.0),
        ("fz_rr", math.nan),
        ("delta_tw_max_mode2a", math.inf),
    ]:
        assert implausible(replaced(ok, **{field: value}), P, w_max), field


@given(st.lists(st.floats(-40.0, 300.0), min_size=1, max_size=50))
def test_hot_between_the_leave_and_resume_temperatures(temperatures: list[float]) -> None:
    """Hot from limit − leave margin, and still hot until below limit − resume margin (hysteresis)."""
    p = PARAMS.thermal
    leave, resume = p.temperature_limit - p.leave_margin, p.temperature_limit - p.resume_margin
    heat = thermal.Heat()
    for t in temperatures:
        was = heat.hot
        heat = thermal.update(heat, t, p)
        assert heat.temperature == t
        assert heat.hot == (t >= leave or (was and t > resume))


def test_an_unknown_temperature_is_hot() -> None:
    """A NaN or infinite temperature is hot; the last number read is kept, so the state stays finite."""
    p = PARAMS.thermal
    warm = thermal.update(thermal.Heat(), 20.0, p)
    assert not warm.hot
    for bad in (math.nan, math.inf, -math.inf):
        assert thermal.update(warm, bad, p) == thermal.Heat(20.0, True)


def test_set_mode_requests() -> None:
    assert SetMode.Request.MODE_AUTO == MODE_AUTO
    assert from_request(MODE_AUTO, 0) == (True, None, "automatic mode selection")
    ok, target, _ = from_request(Mode.MODE_2B, Clutch.C2)
    assert ok and target is not None and (target.mode, target.clutch) == (Mode.MODE_2B, Clutch.C2)
    ok, target, _ = from_request(Mode.MODE_3, 77)  # the clutch is ignored outside 2A/2B
    assert ok and target is not None and target.clutch == Clutch.BOTH
    assert not from_request(Mode.MODE_2A, Clutch.BOTH)[0]
    assert not from_request(Mode.MODE_2A, 9)[0]
    assert not from_request(17, Clutch.C1)[0]


def test_forced_mode_parameters() -> None:
    assert from_parameters("auto", "C1") is None
    target = from_parameters("2a", "c2")
    assert target is not None and (target.mode, target.clutch) == (Mode.MODE_2A, Clutch.C2)
    with pytest.raises(ValueError, match="unknown mode"):
        from_parameters("4", "C1")
