"""The mode logic's safety properties, checked on every step of a run of :class:`~eaxle_supervisor.fsm.Supervisor`.

Each property is a function of one :class:`Step` (the inputs, ``dt``, the new state and output,
the previous output and what the monitor remembers of earlier steps) that returns ``True`` when it
holds, ``False`` when it is violated and ``None`` when it does not apply to that step; its
docstring states it. :class:`Monitor` feeds every property every step and counts the checks and
the violations. The faults it expects are read off the inputs by their definition (non-finite
numbers, input ages, /diagnostics reports), not by the supervisor's own fault code, so that a
property also catches a detector that misses a fault. The hypothesis test
(``test/test_safety.py``) and the soak (``python -m eaxle_supervisor.soak``) run this monitor.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable
from typing import NamedTuple, get_type_hints

from eaxle_model.modes import Clutch, ClutchState, Fault, Mode
from eaxle_supervisor.params import SupervisorParams
from eaxle_supervisor.signals import Inputs, Outputs
from eaxle_supervisor.state import State

#: Slack on the comparison of accumulated times and of speeds with their limits.
EPS = 1e-9
_COUPLED = (Mode.MODE_2A, Mode.MODE_2B, Mode.MODE_3)
_START = Outputs(Mode.MODE_1, Clutch.NONE, ClutchState.OPEN, Fault.NONE, False, 0.0, "start")
_CODES = tuple((enum, frozenset(enum)) for enum in (Mode, Clutch, ClutchState, Fault))
#: The numbers of Inputs the mode logic compares (the input age is a timeout when not a number).
NUMBERS = tuple(f for f, kind in get_type_hints(Inputs).items() if kind is float and f != "input_age")
_numbers = operator.itemgetter(*(Inputs._fields.index(f) for f in NUMBERS))


class Step(NamedTuple):
    """One step as the properties see it."""

    p: SupervisorParams
    inp: Inputs
    dt: float
    state: State  # after the step
    out: Outputs
    previous: Outputs  # the output of the step before (Mode 1, clutches open, before the first)
    time: float  # s of valid steps since the start, after this one
    non_finite: bool  # NaN or ±inf in a number the mode logic reads, or in dt
    timed_out: bool  # the input age says an input is missing (NaN, negative, old, or never arrived)
    since_fault: float  # s since the last step with a fault, after this one (0 on a faulty step)
    open_for: float  # s both clutches had been commanded open before this step (inf: never engaged)
    hot: tuple[bool, bool]  # C1, C2 have reached the leave temperature (or read a non-number) and not cooled since


Property = Callable[[Step], bool | None]


def _speed(s: Step) -> float:
    return abs(s.inp.v_x)


def valid_codes(s: Step) -> bool | None:
    """Every output is a valid ModeState code: mode, active clutch, clutch state and fault."""
    o = s.out
    codes = (o.mode, o.active_clutch, o.clutch_state, o.fault)
    return all(type(code) is enum and code in members for code, (enum, members) in zip(codes, _CODES, strict=True))


def clutches_match_the_mode(s: Step) -> bool | None:
    """Both clutches only in Mode 3; exactly one (C1 or C2) in 2A and 2B; none, open, in SAFE and Mode 1;
    the clutch state is the mode's (slip in 2A, lock in 2B and 3)."""
    o = s.out
    if o.mode in (Mode.SAFE, Mode.MODE_1):
        return o.active_clutch == Clutch.NONE and o.clutch_state == ClutchState.OPEN
    if o.mode == Mode.MODE_3:
        return o.active_clutch == Clutch.BOTH and o.clutch_state == ClutchState.LOCK
    state = ClutchState.SLIP if o.mode == Mode.MODE_2A else ClutchState.LOCK
    return o.active_clutch in (Clutch.C1, Clutch.C2) and o.clutch_state == state


def no_lock_above_the_lock_speed(s: Step) -> bool | None:
    """Never LOCK one clutch (2B) above the 2B speed limit `split_mu.speed_max`, forward or reversing."""
    if s.out.mode != Mode.MODE_2B:
        return None
    return _speed(s) <= s.p.split_mu.speed_max + EPS


def no_dual_lock_rolling(s: Step) -> bool | None:
    """Never a dual lock (Mode 3) above `standstill_exit_speed`, forward or reversing."""
    if s.out.mode != Mode.MODE_3:
        return None
    return _speed(s) <= s.p.sequencing.standstill_exit_speed + EPS


def lock_engages_slow_or_synchronous(s: Step) -> bool | None:
    """A lock (2B) engages only with |Δω_c| ≤ `lock_slip_max` or |v_x| ≤ `lock_speed_max`, and only with
    |v_x| ≤ `split_mu.speed_max` − `split_mu.speed_hysteresis`, forward or reversing."""
    if s.out.mode != Mode.MODE_2B or s.previous.mode == Mode.MODE_2B:
        return None
    seq, split = s.p.sequencing, s.p.split_mu
    slip = s.inp.slip_c1 if s.out.active_clutch == Clutch.C1 else s.inp.slip_c2
    small = abs(slip) <= seq.lock_slip_max + EPS or _speed(s) <= seq.lock_speed_max + EPS
    return small and _speed(s) <= split.speed_max - split.speed_hysteresis + EPS


def engages_only_after_release(s: Step) -> bool | None:
    """A clutch engages (or changes) only from Mode 1, after both clutches have been open for `release_time`."""
    o, prev = s.out, s.previous
    if o.active_clutch == Clutch.NONE or (o.mode, o.active_clutch) == (prev.mode, prev.active_clutch):
        return None
    return prev.mode == Mode.MODE_1 and s.open_for >= s.p.sequencing.release_time - EPS


def coupled_modes_end_in_1_or_safe(s: Step) -> bool | None:
    """A coupled mode (2A, 2B, 3) is left only to Mode 1 or SAFE."""
    if s.previous.mode not in _COUPLED or s.out.mode == s.previous.mode:
        return None
    return s.out.mode in (Mode.MODE_1, Mode.SAFE)


def no_slip_on_a_hot_clutch(s: Step) -> bool | None:
    """2A slips a clutch only below `thermal.temperature_limit` − `thermal.leave_margin`, and a clutch that has
    reached that (or whose temperature was not a number) only once it has cooled to the limit −
    `thermal.resume_margin`; forced or not."""
    if s.out.mode != Mode.MODE_2A or s.out.active_clutch not in (Clutch.C1, Clutch.C2):
        return None
    return not s.hot[0 if s.out.active_clutch == Clutch.C1 else 1]


def non_finite_is_safe(s: Step) -> bool | None:
    """A non-finite input (NaN or ±inf in any number the mode logic reads, or in dt) leads to SAFE on the step
    that sees it, with FAULT_IMPLAUSIBLE_INPUT unless a /diagnostics fault or a timeout is reported first."""
    if not s.non_finite:
        return None
    o = s.out
    if s.inp.diagnostic_fault == Fault.NONE and not s.timed_out:
        return o.mode == Mode.SAFE and o.fault == Fault.IMPLAUSIBLE_INPUT
    return o.mode == Mode.SAFE and o.fault != Fault.NONE


def timeout_is_safe(s: Step) -> bool | None:
    """An input age that is NaN, negative, above `faults.input_timeout`, or infinite after `faults.startup_grace`
    leads to SAFE on that step, with FAULT_COMMAND_TIMEOUT unless a /diagnostics fault is reported."""
    if not s.timed_out:
        return None
    expected = s.inp.diagnostic_fault if s.inp.diagnostic_fault != Fault.NONE else Fault.COMMAND_TIMEOUT
    return s.out.mode == Mode.SAFE and s.out.fault == expected


def diagnostic_fault_is_safe(s: Step) -> bool | None:
    """A /diagnostics fault leads to SAFE on the step that sees it, with its code."""
    fault = s.inp.diagnostic_fault
    if fault == Fault.NONE:
        return None
    return s.out.mode == Mode.SAFE and s.out.fault == fault


def recovery_only_when_clear_and_neutral(s: Step) -> bool | None:
    """SAFE is left only to Mode 1, after `faults.clear_time` without a fault and with a neutral request
    (T_Σ* ≤ `faults.neutral_torque`)."""
    if s.previous.mode != Mode.SAFE or s.out.mode == Mode.SAFE:
        return None
    f = s.p.faults
    neutral = s.inp.torque_request <= f.neutral_torque
    return s.out.mode == Mode.MODE_1 and s.since_fault >= f.clear_time - EPS and neutral


def forced_safe_is_safe(s: Step) -> bool | None:
    """While SAFE is forced the output is SAFE."""
    forced = s.inp.forced
    if forced is None or forced.mode != Mode.SAFE:
        return None
    return s.out.mode == Mode.SAFE


def state_stays_finite(s: Step) -> bool | None:
    """Whatever the inputs and dt, every timer stays a finite number ≥ 0 (the time since the last release may be
    +inf before any engagement), and so does the output's time in mode; the clutch temperatures kept are finite."""
    st = s.state
    timers = (st.time, st.time_in_mode, st.split_time, st.split_end_time, st.tv_time, st.clear_time, s.out.time_in_mode)
    temperatures = (st.heat_c1.temperature, st.heat_c2.temperature)
    finite = all(map(math.isfinite, temperatures))
    return all(0.0 <= x < math.inf for x in timers) and finite and st.since_release >= 0.0


#: Every property, in the order they are reported.
PROPERTIES: tuple[Property, ...] = (
    valid_codes,
    clutches_match_the_mode,
    no_lock_above_the_lock_speed,
    no_dual_lock_rolling,
    lock_engages_slow_or_synchronous,
    engages_only_after_release,
    coupled_modes_end_in_1_or_safe,
    no_slip_on_a_hot_clutch,
    non_finite_is_safe,
    timeout_is_safe,
    diagnostic_fault_is_safe,
    recovery_only_when_clear_and_neutral,
    forced_safe_is_safe,
    state_stays_finite,
)


def has_non_finite(inp: Inputs, dt: float) -> bool:
    """NaN or ±inf in ``dt`` or in a number of ``inp`` other than the input age (which is a timeout)."""
    return not (math.isfinite(dt) and all(map(math.isfinite, _numbers(inp))))


def is_hot(was_hot: bool, temperature: float, p: SupervisorParams) -> bool:
    """The definition of a hot clutch: its temperature is not a number or has reached the limit − leave margin,
    or it was hot and has not yet cooled to the limit − resume margin."""
    t = p.thermal
    if not math.isfinite(temperature) or temperature >= t.temperature_limit - t.leave_margin:
        return True
    return was_hot and temperature > t.temperature_limit - t.resume_margin


def is_timed_out(input_age: float, time: float, p: SupervisorParams) -> bool:
    """The definition of a command timeout: an age that is NaN or negative, beyond the timeout, or infinite
    (never arrived) after the start-up grace."""
    f = p.faults
    if math.isnan(input_age) or input_age < 0.0:
        return True
    return time > f.startup_grace if input_age == math.inf else input_age > f.input_timeout


class Monitor:
    """Checks every property on every step of one run; counts checks and violations per property."""

    def __init__(self, p: SupervisorParams) -> None:
        self.p = p
        self.checks = dict.fromkeys((f.__name__ for f in PROPERTIES), 0)
        self.violations = dict.fromkeys((f.__name__ for f in PROPERTIES), 0)
        self.restart()

    def restart(self) -> None:
        """A new run from the supervisor's initial state (the counts are kept)."""
        self._previous = _START
        self._time = 0.0
        self._last_fault = -math.inf
        self._open_for = math.inf
        self._hot = (False, False)

    def observe(self, inp: Inputs, dt: float, state: State, out: Outputs) -> list[Property]:
        """Check one step (the supervisor's ``step(·, inp, dt) → (state, out)``); the properties it violates."""
        valid_dt = 0.0 <= dt < math.inf
        if valid_dt:
            self._time += dt
        non_finite = has_non_finite(inp, dt) or not valid_dt
        timed_out = is_timed_out(inp.input_age, self._time, self.p)
        if non_finite or timed_out or inp.diagnostic_fault != Fault.NONE:
            self._last_fault = self._time
        self._hot = (is_hot(self._hot[0], inp.temperature_c1, self.p), is_hot(self._hot[1], inp.temperature_c2, self.p))
        step = Step(
            self.p, inp, dt, state, out, self._previous, self._time, non_finite, timed_out,
            self._time - self._last_fault, self._open_for, self._hot,
        )  # fmt: skip
        violated = []
        for prop in PROPERTIES:
            held = prop(step)
            if held is None:
                continue
            self.checks[prop.__name__] += 1
            if not held:
                self.violations[prop.__name__] += 1
                violated.append(prop)
        if out.active_clutch != Clutch.NONE:
            self._open_for = 0.0
        elif valid_dt:
            self._open_for += dt
        self._previous = out
        return violated


def statement(prop: Property) -> str:
    """A property's statement: its docstring on one line."""
    return " ".join((prop.__doc__ or prop.__name__).split())
