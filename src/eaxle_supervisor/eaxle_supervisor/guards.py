"""Transition guards: each returns the clutch of the target mode when it holds, ``None`` when not.

The first line of each docstring is the guard's text in the README's transition table.
"""

from __future__ import annotations

from eaxle_model.modes import Clutch, Fault, Mode
from eaxle_model.statics import helping_clutch, transfer_sign
from eaxle_supervisor import splitmu
from eaxle_supervisor.state import Context

#: Slack on the comparison of accumulated times with their thresholds (sums of steps round).
TIME_EPS = 1e-9


def _slip(ctx: Context, clutch: Clutch) -> float:
    return ctx.inp.slip_c1 if clutch == Clutch.C1 else ctx.inp.slip_c2


def _hot(ctx: Context, clutch: Clutch) -> bool:
    return ctx.heat_c1.hot if clutch == Clutch.C1 else ctx.heat_c2.hot


def _forced(ctx: Context, mode: Mode) -> Clutch | None:
    forced = ctx.inp.forced
    return forced.clutch if forced is not None and forced.mode == mode else None


def lock_engageable(ctx: Context, clutch: Clutch) -> bool:
    """2B may engage with `clutch`: released; |v_x| ≤ `split_mu.speed_max` − `split_mu.speed_hysteresis`;
    |Δω_c| ≤ `lock_slip_max` or |v_x| ≤ `lock_speed_max`; T_lim at the lock-forced motor speed ≥
    `split_mu.envelope_enter`·T_max."""
    p = ctx.p
    speed = abs(ctx.inp.v_x)
    return (
        ctx.released
        and speed <= p.split_mu.speed_max - p.split_mu.speed_hysteresis
        and (abs(_slip(ctx, clutch)) <= p.sequencing.lock_slip_max or speed <= p.sequencing.lock_speed_max)
        and splitmu.envelope_fraction(p.axle.motor, ctx.ratios.lam, ctx.inp, clutch) >= p.split_mu.envelope_enter
    )


def fault(ctx: Context) -> Clutch | None:
    """A fault is present (a /diagnostics fault, an input timeout, an implausible input)."""
    return Clutch.NONE if ctx.fault != Fault.NONE else None


def forced_safe(ctx: Context) -> Clutch | None:
    """SAFE is forced."""
    return Clutch.NONE if _forced(ctx, Mode.SAFE) is not None else None


def recovered(ctx: Context) -> Clutch | None:
    """No fault for `faults.clear_time`, T_Σ* ≤ `faults.neutral_torque`, SAFE not forced."""
    p = ctx.p.faults
    if (
        ctx.clear_time >= p.clear_time - TIME_EPS
        and ctx.inp.torque_request <= p.neutral_torque
        and _forced(ctx, Mode.SAFE) is None
    ):
        return Clutch.NONE
    return None


def park_at_standstill(ctx: Context) -> Clutch | None:
    """Park requested (automatic) or Mode 3 forced; |v_x| < `standstill_speed`; clutches released."""
    wanted = _forced(ctx, Mode.MODE_3) is not None or (ctx.auto and ctx.inp.park_request)
    if wanted and ctx.released and abs(ctx.inp.v_x) < ctx.p.sequencing.standstill_speed:
        return Clutch.BOTH
    return None


def forced_lock(ctx: Context) -> Clutch | None:
    """2B forced with C1/C2, and 2B may engage (see `lock_engageable`)."""
    clutch = _forced(ctx, Mode.MODE_2B)
    return clutch if clutch is not None and lock_engageable(ctx, clutch) else None


def forced_slip(ctx: Context) -> Clutch | None:
    """2A forced with C1/C2; clutches released; the clutch not hot."""
    clutch = _forced(ctx, Mode.MODE_2A)
    return clutch if clutch is not None and ctx.released and not _hot(ctx, clutch) else None


def split_mu(ctx: Context) -> Clutch | None:
    """Automatic; one rear wheel spins and the other grips for `split_mu.detect_time`; 2B may engage with the
    clutch that aggregates onto the gripping wheel (C1 when the left grips)."""
    side = ctx.split_side
    if (
        ctx.auto
        and side != Clutch.NONE
        and ctx.split_time >= ctx.p.split_mu.detect_time - TIME_EPS
        and lock_engageable(ctx, side)
    ):
        return side
    return None


def tv_saturated(ctx: Context) -> Clutch | None:
    """Automatic; |ΔT_w*| beyond the Mode 1 boundary (and 2A's beyond it) for `tv.detect_time`; |v_x| > `tv.speed_min`;
    the helping clutch (C1 for ΔT_w* < 0) slips the helping way, |Δω_c| ≥ `tv.slip_enter`, not hot; released."""
    p = ctx.p.tv
    side = ctx.tv_side
    if not (ctx.auto and side != Clutch.NONE and ctx.released and ctx.tv_time >= p.detect_time - TIME_EPS):
        return None
    slip = _slip(ctx, side)
    if (
        abs(ctx.inp.v_x) > p.speed_min
        and transfer_sign(ctx.ratios, slip) > 0.0
        and abs(slip) >= p.slip_enter
        and not _hot(ctx, side)
    ):
        return side
    return None


def forced_elsewhere(ctx: Context) -> Clutch | None:
    """Another mode or clutch is forced (the way there leads through Mode 1)."""
    forced = ctx.inp.forced
    if forced is not None and (forced.mode, forced.clutch) != (ctx.state.mode, ctx.state.clutch):
        return Clutch.NONE
    return None


def overheated(ctx: Context) -> Clutch | None:
    """The slipping clutch is hot: its temperature has reached `thermal.temperature_limit` − `thermal.leave_margin`
    (also when forced; it stays hot until below the limit − `thermal.resume_margin`)."""
    return Clutch.NONE if _hot(ctx, ctx.state.clutch) else None


def near_stick(ctx: Context) -> Clutch | None:
    """Automatic; |Δω_c| < `tv.slip_exit` or the slip no longer helps (stick–slip region, paper §4.4)."""
    slip = _slip(ctx, ctx.state.clutch)
    if ctx.auto and (abs(slip) < ctx.p.tv.slip_exit or transfer_sign(ctx.ratios, slip) <= 0.0):
        return Clutch.NONE
    return None


def request_fits(ctx: Context) -> Clutch | None:
    """Automatic; |ΔT_w*| < Mode 1 boundary − `tv.margin_off`, or ΔT_w* no longer asks for this clutch."""
    inp = ctx.inp
    fits = abs(inp.delta_tw_request) < inp.delta_tw_max_mode1 - ctx.p.tv.margin_off
    if ctx.auto and (fits or helping_clutch(inp.delta_tw_request) != ctx.state.clutch):
        return Clutch.NONE
    return None


def too_slow_for_tv(ctx: Context) -> Clutch | None:
    """Automatic; |v_x| < `tv.speed_min` − `tv.speed_hysteresis`."""
    p = ctx.p.tv
    return Clutch.NONE if ctx.auto and abs(ctx.inp.v_x) < p.speed_min - p.speed_hysteresis else None


def over_speed(ctx: Context) -> Clutch | None:
    """|v_x| > `split_mu.speed_max`, the 2B speed limit in either direction (also when forced)."""
    return Clutch.NONE if abs(ctx.inp.v_x) > ctx.p.split_mu.speed_max else None


def envelope_exhausted(ctx: Context) -> Clutch | None:
    """T_lim at the lock-forced motor speed (ω_mR = λ·ω_mL for C1) < `split_mu.envelope_exit`·T_max (even forced)."""
    fraction = splitmu.envelope_fraction(ctx.p.axle.motor, ctx.ratios.lam, ctx.inp, ctx.state.clutch)
    return Clutch.NONE if fraction < ctx.p.split_mu.envelope_exit else None


def split_ended(ctx: Context) -> Clutch | None:
    """Automatic; the overdriven wheel uses more than `split_mu.end_mu` of adhesion for `split_mu.end_time`."""
    if ctx.auto and ctx.split_end_time >= ctx.p.split_mu.end_time - TIME_EPS:
        return Clutch.NONE
    return None


def request_released(ctx: Context) -> Clutch | None:
    """Automatic; T_Σ* < `split_mu.min_request`, or park requested."""
    inp = ctx.inp
    if ctx.auto and (inp.torque_request < ctx.p.split_mu.min_request or inp.park_request):
        return Clutch.NONE
    return None


def rolling(ctx: Context) -> Clutch | None:
    """|v_x| > `standstill_exit_speed`: no dual lock above standstill (also when forced)."""
    return Clutch.NONE if abs(ctx.inp.v_x) > ctx.p.sequencing.standstill_exit_speed else None


def park_released(ctx: Context) -> Clutch | None:
    """Automatic; park no longer requested."""
    return Clutch.NONE if ctx.auto and not ctx.inp.park_request else None
