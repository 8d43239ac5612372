"""Fault detection: implausible inputs, input timeouts and faults reported on /diagnostics.

The supervisor reaches MODE_SAFE on the step that sees a fault, so a fault's bound is its
detection time plus one supervisor period: immediate for an implausible input and for a
/diagnostics report, ``input_timeout`` after the last message for a timeout.

A number that is not a number is never compared: NaN or ±inf in any input the mode logic reads,
or in the step's time increment, is FAULT_IMPLAUSIBLE_INPUT; an input age that is NaN or negative
(a broken clock or stamp) is FAULT_COMMAND_TIMEOUT, like an old one.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

from eaxle_model.modes import Fault
from eaxle_runtime.diagnostics import ERROR, STALE
from eaxle_supervisor.params import FaultParams
from eaxle_supervisor.signals import Inputs


def implausible(inp: Inputs, p: FaultParams, motor_speed_max: float) -> bool:
    """A non-finite input, or one outside its physical range."""
    total = (
        inp.v_x + inp.slip_rl + inp.slip_rr + inp.fx_rl + inp.fx_rr + inp.fz_rl + inp.fz_rr
        + inp.omega_m_left + inp.omega_m_right + inp.slip_c1 + inp.slip_c2 + inp.temperature_c1 + inp.temperature_c2
        + inp.torque_request + inp.delta_tw_request + inp.delta_tw_max_mode1 + inp.delta_tw_max_mode2a
    )  # fmt: skip
    if not math.isfinite(total):  # NaN or ±inf anywhere (the ranges below keep the sum finite)
        return True
    w_max = p.motor_speed_factor * motor_speed_max
    return (
        abs(inp.v_x) > p.speed_max
        or abs(inp.omega_m_left) > w_max
        or abs(inp.omega_m_right) > w_max
        or not -1e-6 <= inp.torque_request <= p.torque_request_max
        or abs(inp.delta_tw_request) > p.delta_tw_max
    )


def timed_out(input_age: float, time: float, p: FaultParams) -> bool:
    """An input stopped arriving, has not arrived by the end of the start-up grace, or its age is NaN or negative."""
    if not input_age >= 0.0:  # NaN or negative: no age to trust
        return True
    if math.isinf(input_age):
        return time > p.startup_grace
    return input_age > p.input_timeout


def valid_step(dt: float) -> bool:
    """A time increment the timers can add: finite and not negative."""
    return 0.0 <= dt < math.inf


def detect(inp: Inputs, dt: float, time: float, p: FaultParams, motor_speed_max: float) -> Fault:
    """The fault present now: a /diagnostics fault first, then a timeout, then an implausible input or step."""
    if inp.diagnostic_fault != Fault.NONE:
        return inp.diagnostic_fault
    if timed_out(inp.input_age, time, p):
        return Fault.COMMAND_TIMEOUT
    if not valid_step(dt) or implausible(inp, p, motor_speed_max):
        return Fault.IMPLAUSIBLE_INPUT
    return Fault.NONE


def classify(level: int, name: str, message: str, p: FaultParams) -> Fault:
    """The fault a DiagnosticStatus reports (NONE for OK/WARN or an unrelated component).

    ERROR or STALE only. STALE or a timeout word: CAN_TIMEOUT; then a motor word: MOTOR; an
    actuator word: ACTUATOR; another CAN word: CAN_TIMEOUT. Words are matched in the lower-case
    name and message (the CAN bridge's names: ``eaxle_can/frame/<frame>`` "timeout",
    ``eaxle_can/inverter/<side>``, ``eaxle_can/clutch/<c>``, ``eaxle_can/bus``).
    """
    if level < ERROR:
        return Fault.NONE
    text = f"{name} {message}".lower()
    if level >= STALE or any(k in text for k in p.timeout_keywords):
        return Fault.CAN_TIMEOUT
    if any(k in text for k in p.motor_keywords):
        return Fault.MOTOR
    if any(k in text for k in p.actuator_keywords):
        return Fault.ACTUATOR
    if any(k in text for k in p.can_keywords):
        return Fault.CAN_TIMEOUT
    return Fault.NONE


class DiagnosticFaults:
    """The faults /diagnostics currently asserts, one per status name, until that name reports OK/WARN.

    Statuses whose name starts with ``ignore_prefix`` (the supervisor's own) are skipped. A STALE
    status (no data yet, e.g. the bridge waiting for its first frame) counts only after the
    start-up grace, like a message that never arrived.
    """

    def __init__(self, p: FaultParams, ignore_prefix: str) -> None:
        self._p = p
        self._ignore = ignore_prefix
        self._active: dict[str, tuple[Fault, bool]] = {}

    def update(self, statuses: Iterable[tuple[int, str, str]]) -> None:
        """Take (level, name, message) of every status of one DiagnosticArray."""
        for level, name, message in statuses:
            if name.startswith(self._ignore):
                continue
            fault = classify(level, name, message, self._p)
            if fault == Fault.NONE:
                self._active.pop(name, None)
            else:
                self._active[name] = (fault, level >= STALE)

    def active(self, started: bool) -> Fault:
        """The first asserted fault in arrival order (NONE when none is); STALE ones only once ``started``."""
        for fault, stale in self._active.values():
            if started or not stale:
                return fault
        return Fault.NONE
