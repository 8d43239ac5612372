"""The Mode 1/2A/2B/3 state machine as a pure step function (paper Table 2).

``Supervisor(params).step(state, inputs, dt) → (state, outputs)`` reads nothing else and changes
nothing: the node calls it at its rate with the latest inputs. It is table-driven: for the current
mode the rows of :data:`TRANSITIONS` are tried in order and the first whose guard holds fires
(rows marked *dwell* only after ``sequencing.dwell_min`` in the mode). The README's transition
table is generated from :data:`TRANSITIONS` (:func:`transition_table`).

Sequencing, by construction of the rows: a coupled mode (2A, 2B, 3) is entered only from Mode 1
and only after both clutches have been open for ``release_time``, and left only to Mode 1 or
SAFE, so the clutch is always released before the other one engages; a lock needs a small slip or
a low speed; the dual lock needs standstill. Every speed limit applies to |v_x|, forward or
reversing. A non-finite input, or a ``dt`` that is not finite and non-negative, is a fault (SAFE on
that step) and advances no timer: the state stays finite whatever the inputs.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import NamedTuple

from eaxle_model.modes import Clutch, ClutchState, Fault, Mode
from eaxle_model.statics import helping_clutch
from eaxle_supervisor import faults, guards, splitmu, thermal
from eaxle_supervisor.params import SupervisorParams
from eaxle_supervisor.signals import Inputs, Outputs
from eaxle_supervisor.state import Context, State

Guard = Callable[[Context], Clutch | None]


class Transition(NamedTuple):
    """One row of the transition table."""

    source: Mode
    target: Mode
    guard: Guard
    reason: str  # the ModeState.reason after this transition
    dwell: bool = False  # only after sequencing.dwell_min in the source mode


def _rows(source: Mode, *rows: tuple[Mode, Guard, str] | tuple[Mode, Guard, str, bool]) -> tuple[Transition, ...]:
    return tuple(Transition(source, *row) for row in rows)


S, M1, M2A, M2B, M3 = Mode.SAFE, Mode.MODE_1, Mode.MODE_2A, Mode.MODE_2B, Mode.MODE_3

#: Every transition, in priority order within each source mode.
TRANSITIONS: tuple[Transition, ...] = (
    *_rows(S, (M1, guards.recovered, "recovered: fault cleared and driver request neutral")),
    *_rows(
        M1,
        (S, guards.fault, "fault"),
        (S, guards.forced_safe, "forced SAFE"),
        (M3, guards.park_at_standstill, "park hold at standstill"),
        (M2B, guards.forced_lock, "forced 2B"),
        (M2A, guards.forced_slip, "forced 2A"),
        (M2B, guards.split_mu, "split-mu: lock onto the gripping wheel"),
        (M2A, guards.tv_saturated, "TV request beyond the Mode 1 boundary"),
    ),
    *_rows(
        M2A,
        (S, guards.fault, "fault"),
        (S, guards.forced_safe, "forced SAFE"),
        (M1, guards.forced_elsewhere, "forced change: release first"),
        (M1, guards.overheated, "clutch temperature limit"),
        (M1, guards.near_stick, "clutch slip near stick"),
        (M1, guards.request_fits, "TV request fits Mode 1", True),
        (M1, guards.too_slow_for_tv, "below the 2A speed", True),
    ),
    *_rows(
        M2B,
        (S, guards.fault, "fault"),
        (S, guards.forced_safe, "forced SAFE"),
        (M1, guards.over_speed, "above the 2B speed limit"),
        (M1, guards.envelope_exhausted, "lock-forced motor speed at the envelope"),
        (M1, guards.forced_elsewhere, "forced change: release first"),
        (M1, guards.split_ended, "split-mu ended", True),
        (M1, guards.request_released, "traction request released", True),
    ),
    *_rows(
        M3,
        (S, guards.fault, "fault"),
        (S, guards.forced_safe, "forced SAFE"),
        (M1, guards.rolling, "moving: no dual lock above standstill"),
        (M1, guards.forced_elsewhere, "forced change: release first"),
        (M1, guards.park_released, "park released"),
    ),
)

#: The rows of each source mode, indexed by the mode code.
_BY_SOURCE: tuple[tuple[Transition, ...], ...] = tuple(tuple(t for t in TRANSITIONS if t.source == m) for m in Mode)
#: Clutch state of each mode, indexed by the mode code.
_CLUTCH_STATE = (ClutchState.OPEN, ClutchState.OPEN, ClutchState.SLIP, ClutchState.LOCK, ClutchState.LOCK)
_ENGAGED = (Mode.MODE_2A, Mode.MODE_2B, Mode.MODE_3)


def _held(condition: Clutch, previous: Clutch, held: float, dt: float) -> float:
    """How long ``condition`` (a clutch, NONE for false) has held with the same clutch."""
    if condition == Clutch.NONE:
        return 0.0
    return (held if condition == previous else 0.0) + dt


class Supervisor:
    """The mode logic with its parameters: ``step(state, inputs, dt) → (state, outputs)``."""

    def __init__(self, params: SupervisorParams) -> None:
        self.params = params
        self._ratios = params.axle.ratios
        self._speed_max = params.axle.motor.speed_max

    def initial(self) -> State:
        """Mode 1, clutches open, nothing detected."""
        return State()

    def step(self, state: State, inp: Inputs, dt: float) -> tuple[State, Outputs]:
        """Advance by ``dt`` seconds with the latest inputs (a bad ``dt`` is a fault and counts as 0 s)."""
        p = self.params
        step = dt if faults.valid_step(dt) else 0.0  # a bad dt is a fault (faults.detect) and advances no timer
        time = state.time + step
        fault = faults.detect(inp, dt, time, p.faults, self._speed_max)
        heat_c1 = thermal.update(state.heat_c1, inp.temperature_c1, p.thermal)
        heat_c2 = thermal.update(state.heat_c2, inp.temperature_c2, p.thermal)
        clear_time = state.clear_time + step if fault == Fault.NONE else 0.0
        side = splitmu.gripping_side(inp, p.split_mu) if fault == Fault.NONE else Clutch.NONE
        split_time = _held(side, state.split_side, state.split_time, step)
        ended = state.mode == Mode.MODE_2B and splitmu.overdriven_adhesion(inp, state.clutch) > p.split_mu.end_mu
        split_end_time = state.split_end_time + step if ended else 0.0
        tv_side = self._tv_side(inp) if fault == Fault.NONE else Clutch.NONE
        tv_time = _held(tv_side, state.tv_side, state.tv_time, step)
        since_release = state.since_release + step
        ctx = Context(
            p, self._ratios, inp, state, fault, clear_time, side, split_time, split_end_time, tv_side, tv_time,
            heat_c1, heat_c2, since_release >= p.sequencing.release_time - guards.TIME_EPS,
        )  # fmt: skip
        mode, clutch, time_in_mode, reason = state.mode, state.clutch, state.time_in_mode + step, state.reason
        dwelled = time_in_mode >= p.sequencing.dwell_min - guards.TIME_EPS
        for row in _BY_SOURCE[state.mode]:
            if row.dwell and not dwelled:
                continue
            target_clutch = row.guard(ctx)
            if target_clutch is not None:
                if mode in _ENGAGED and row.target not in _ENGAGED:
                    since_release = 0.0
                mode, clutch, time_in_mode, reason = row.target, target_clutch, 0.0, row.reason
                break
        latched = Fault.NONE if mode != Mode.SAFE else (fault if fault != Fault.NONE else state.fault)
        new = State(
            mode, clutch, time_in_mode, time, since_release, side, split_time, split_end_time, tv_side, tv_time,
            heat_c1, heat_c2, latched, clear_time, reason,
        )  # fmt: skip
        out = Outputs(mode, clutch, _CLUTCH_STATE[mode], latched, inp.forced is not None, time_in_mode, reason)
        return new, out

    def _tv_side(self, inp: Inputs) -> Clutch:
        """The helping clutch while ΔT_w* exceeds the Mode 1 boundary and 2A's reaches further (eq. 23, 30)."""
        margin = self.params.tv.margin_on
        m1 = inp.delta_tw_max_mode1
        if abs(inp.delta_tw_request) > m1 + margin and inp.delta_tw_max_mode2a > m1 + margin:
            return helping_clutch(inp.delta_tw_request)
        return Clutch.NONE


def _doc_text(fn: Callable[..., object]) -> str:
    """The first paragraph of ``fn``'s docstring on one line, with table bars escaped."""
    doc = inspect.getdoc(fn) or fn.__name__
    return " ".join(doc.split("\n\n")[0].split()).replace("|", "\\|")


def transition_table() -> str:
    """The transition table as Markdown (the README holds this text verbatim)."""
    lines = [
        "| from | to | guard | reason | dwell |",
        "| --- | --- | --- | --- | --- |",
    ]
    for t in TRANSITIONS:
        guard = f"`{t.guard.__name__}`: {_doc_text(t.guard)}"
        dwell = "yes" if t.dwell else ""
        lines.append(f"| {t.source.label} | {t.target.label} | {guard} | {t.reason} | {dwell} |")
    lines += ["", f"`lock_engageable`: {_doc_text(guards.lock_engageable)}"]
    return "\n".join(lines)
