"""The metrics of a recorded run (paper §5; definitions in src/eaxle_analysis/README.md).

SI units (N·m, s, m/s, J) except yaw rates, reported in deg/s as the paper does (``_deg_s``).
Wheel torques are the static mapping of the realized motor and clutch torques (eq. 15,
``AxleState.wheel_torque_*``), which is how the paper's model relates (T_mL, T_mR, T_c) to the wheel
torques at each step (§4.4), unless a name says ``shaft`` (the dynamic half-shaft torques, eq. 43).
Means are sample means over the 1 kHz samples inside a window, the window's ends included.

* Scenario I (``escape``): the high-μ rear wheel is the one whose tire saw the larger mean μ;
  peak high-μ wheel torque T_w,hi,max (N·m and /T_0, T_0 = i_w·T_m,max, eq. 21); the low-μ wheel's
  peak and mean; escape time t_e = first time v_x ≥ v_e, from t = 0 (paper §5.1).
* Scenario II (``window``): over t ∈ [eval_start, eval_end] (τ = t − time_offset): mean |yaw-rate
  error| and mean error (TvStatus: reference − measured), mean ΔT_w = T_wL − T_wR and T_Σ (eq. 54),
  α = T_Σ/T_Σ,max with T_Σ,max = i_w·(T_lim,L + T_lim,R) (eq. 56); the ΔT_w gain against a
  baseline run is |mean ΔT_w| / |mean ΔT_w of the baseline| (abstract: "the mean differential
  wheel torque reaches 1.83 times that of the baseline mode").
* Every run: the largest T_m − T_lim(ω_m) of either motor and the samples beyond the envelope; per
  clutch the peak |T_c| against its capacity (lock capacity while locked, slip capacity otherwise,
  eq. 41), the samples over it, and the slip energy ∫P_slip dt (eq. 48) at the end of the run; the
  mode timeline with the supervisor's reasons.

A run whose data cover its evaluation window only in part (cut, killed, stopped or asked to end
inside it) gets its window metrics computed over what is there and marked ``partial``, with the
reason in :attr:`RunMetrics.partial`; so does a Scenario I run that ends before its escape and
before its window's end, and a ΔT_w gain against a partial baseline.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

from eaxle_analysis.run import Run
from eaxle_analysis.signals import (
    AxleSignals,
    DriverSignals,
    MissingData,
    ModeSignals,
    TopicSignals,
    TvSignals,
    VehicleSignals,
)
from eaxle_analysis.timeseries import coverage, first_crossing, peak, stretches, window_mask
from eaxle_runtime.interface import MODE

T = TypeVar("T")
F = NDArray[np.float64]

#: realized motor torque above T_lim by more than this counts as an envelope violation, N·m
ENVELOPE_TOLERANCE = 1e-6
#: clutch torque above its capacity by more than this counts as over capacity, N·m
CAPACITY_TOLERANCE = 1e-6
COUPLED_MODES = ("2A", "2B")
#: the topics each kind of run is analysed and drawn from (a missing one is worth a warning)
_USED_BY: dict[str | None, tuple[type[TopicSignals], ...]] = {
    "escape": (AxleSignals, VehicleSignals, ModeSignals),
    "window": (AxleSignals, VehicleSignals, TvSignals, DriverSignals, ModeSignals),
    None: (AxleSignals, ModeSignals),
}
PAPER_MODES = ("1", "2A", "2B", "3")


class MetricError(Exception):
    """A metric cannot be computed from this run; the message says why."""


@dataclasses.dataclass(frozen=True)
class EscapeMetrics:
    """Scenario I, split-μ escape (paper §5.1)."""

    escape_speed: float  # v_e, m/s
    escape_time: float | None  # t_e, s from t = 0; None: v_x never reached v_e
    max_speed: float  # largest v_x of the run, m/s
    high_mu_side: str  # "left" or "right"
    t0: float  # T_0 = i_w·T_m,max, N·m (eq. 21)
    a_uni: float  # 1 + λ (eq. 35), the quasi-static bound of the normalized torque
    peak_high_mu_torque: float  # T_w,hi,max, N·m
    peak_high_mu_time: float  # s
    peak_high_mu_ratio: float  # T_w,hi,max / T_0
    peak_high_mu_torque_shaft: float  # the same of the half-shaft torque (eq. 43), N·m
    low_mu_torque_peak: float  # N·m
    low_mu_torque_mean: float  # N·m
    partial: bool = False  # the run ends before the escape and before the window's end


@dataclasses.dataclass(frozen=True)
class WindowMetrics:
    """Scenario II, the quasi-steady window of the step steer (paper §5.2, Table 4)."""

    window: tuple[float, float]  # run time t, s
    tau_window: tuple[float, float]  # τ = t − time_offset, s
    samples: int  # AxleState samples in the window
    covered: tuple[float, float]  # the part of the window with data (first and last sample), run time t, s
    partial: bool  # the data cover the window only in part: the means are over ``covered``
    yaw_rate_error_mean_abs_deg_s: float
    yaw_rate_error_mean_deg_s: float
    delta_tw_mean: float  # N·m, signed: a left turn has ΔT_w < 0
    delta_tw_mean_abs: float  # N·m
    delta_tw_shaft_mean: float  # N·m, of the half-shaft torques (eq. 43)
    t_sum_mean: float  # N·m
    t_sum_shaft_mean: float  # N·m, of the half-shaft torques
    alpha_mean: float  # 1 (eq. 56)
    alpha_min: float  # 1
    yaw_rate_error_peak_to_peak_deg_s: float  # max − min of r_ref − r in the window (a limit cycle shows here)
    yaw_rate_mean_deg_s: float  # |mean r|, the yaw rate the run sustained
    lateral_acceleration_mean: float  # |mean a_y|, m/s²
    delta_tw_capacity_mode1: float  # mean feasible |ΔT_w| of Mode 1 at the run's T_Σ* (eq. 23), N·m
    delta_tw_capacity_mode2a: float  # of Mode 2A at the run's T_Σ* and clutch slip (eq. 30), N·m
    saturated_share: float  # share of the window in which the allocation could not meet the request (at capacity)
    delta_tw_gain: float | None = None  # |mean ΔT_w| / the baseline's
    baseline: str | None = None  # label of the baseline run


@dataclasses.dataclass(frozen=True)
class EnvelopeMetrics:
    """Motor torques against the torque–speed envelope (paper §5: the same envelope in every mode)."""

    max_excess: float  # max of T_m − T_lim over both motors, N·m (≤ 0: inside)
    max_excess_motor: str  # "left" or "right"
    max_excess_time: float  # s
    max_utilization: float  # max T_m/T_lim, 1
    violations: int  # samples with T_m > T_lim + tolerance on either motor
    samples: int
    tolerance: float  # N·m


@dataclasses.dataclass(frozen=True)
class ClutchMetrics:
    """One clutch's peak torque against its capacity (eq. 41) and its slip energy (eq. 48)."""

    clutch: str  # "C1" or "C2"
    peak_abs_torque: float  # N·m
    peak_time: float  # s
    capacity: float  # the capacity that applied at the peak (lock or slip), N·m
    over_capacity: int  # samples above their state's capacity + tolerance
    slip_energy: float  # J at the end of the run


@dataclasses.dataclass(frozen=True)
class ModeSegment:
    """A stretch of constant supervisor decision."""

    start: float  # s
    end: float  # s
    mode: str
    clutch: str
    state: str
    fault: str
    forced: bool
    reason: str


@dataclasses.dataclass(frozen=True)
class RunMetrics:
    """Everything computed for one run; a group is None when it does not apply or cannot be computed."""

    kind: str | None  # "escape", "window" or None
    role: str | None  # the paper mode the run stands for: its requested mode, or what auto chose
    escape: EscapeMetrics | None
    window: WindowMetrics | None
    envelope: EnvelopeMetrics | None
    clutches: tuple[ClutchMetrics, ...]
    timeline: tuple[ModeSegment, ...]
    errors: tuple[str, ...]
    warnings: tuple[str, ...]
    partial: tuple[str, ...] = ()  # why a group's numbers are over part of its window only, naming the file

    @property
    def is_partial(self) -> bool:
        """True when some metric group covers its evaluation window only in part."""
        return bool(self.partial)


# ---- Scenario I -------------------------------------------------------------------------------
def high_mu_side(vehicle: VehicleSignals) -> str:
    """The rear wheel on the higher μ: the larger mean μ its tire saw over the run."""
    rl, rr = float(np.mean(vehicle.mu_rl)), float(np.mean(vehicle.mu_rr))
    if math.isclose(rl, rr, rel_tol=1e-9, abs_tol=1e-12):
        raise MetricError(f"not a split-μ run: the rear tires saw the same mean μ ({rl:.3g}); no high-μ wheel")
    return "left" if rl > rr else "right"


def escape_metrics(run: Run) -> EscapeMetrics:
    """Peak high-μ wheel torque and escape time of a Scenario I run (paper §5.1)."""
    scen = run.info.scenario
    if scen.escape_speed is None or scen.escape_speed <= 0.0:
        raise MetricError("the scenario sets no escape speed scenario.escape_speed > 0")
    axle = run.require(run.axle, AxleSignals)
    vehicle = run.require(run.vehicle, VehicleSignals)
    side = high_mu_side(vehicle)
    mask = _window_or_all(axle.t, scen.window, AxleSignals.TOPIC)
    t = axle.t[mask]
    hi, lo = axle.wheel_torque_left[mask], axle.wheel_torque_right[mask]
    hi_shaft = axle.shaft_torque_left[mask]
    if side == "right":
        hi, lo = lo, hi
        hi_shaft = axle.shaft_torque_right[mask]
    t_0 = run.info.axle.t0
    peak_torque, peak_time = peak(t, hi)
    escape_time = first_crossing(vehicle.t, vehicle.vx, scen.escape_speed)
    short = scen.window is not None and coverage(vehicle.t, *scen.window)[2]
    return EscapeMetrics(
        escape_speed=scen.escape_speed,
        escape_time=escape_time,
        max_speed=float(np.max(vehicle.vx)),
        high_mu_side=side,
        t0=t_0,
        a_uni=1.0 + run.info.axle.ratios.lam,
        peak_high_mu_torque=peak_torque,
        peak_high_mu_time=peak_time,
        peak_high_mu_ratio=peak_torque / t_0,
        peak_high_mu_torque_shaft=float(np.max(hi_shaft)),
        low_mu_torque_peak=float(np.max(lo)),
        low_mu_torque_mean=float(np.mean(lo)),
        partial=escape_time is None and short,
    )


# ---- Scenario II ------------------------------------------------------------------------------
def _window_or_all(t: F, window: tuple[float, float] | None, topic: str) -> NDArray[np.bool_]:
    if window is None:
        return np.ones(t.shape, dtype=bool)
    mask = window_mask(t, *window)
    if not np.any(mask):
        raise MetricError(_empty_window(window, t, topic))
    return mask


def _empty_window(window: tuple[float, float], t: F, topic: str) -> str:
    span = f"t ∈ [{t[0]:.3f}, {t[-1]:.3f}] s" if t.size else "no time at all"
    return f"the evaluation window t ∈ [{window[0]:g}, {window[1]:g}] s holds no {topic} sample (the run covers {span})"


def window_metrics(run: Run) -> WindowMetrics:
    """Window means of a Scenario II run (paper §5.2); the gain is filled in against a baseline later."""
    scen = run.info.scenario
    window = scen.window
    if window is None:
        raise MetricError("the scenario sets no evaluation window (scenario.eval_end > scenario.eval_start)")
    tv = run.require(run.tv, TvSignals)
    axle = run.require(run.axle, AxleSignals)
    m_tv = _window_or_all(tv.t, window, TvSignals.TOPIC)
    m_ax = _window_or_all(axle.t, window, AxleSignals.TOPIC)
    err = np.degrees(tv.yaw_rate_error[m_tv])
    vehicle = run.require(run.vehicle, VehicleSignals)
    m_v = _window_or_all(vehicle.t, window, VehicleSignals.TOPIC)
    t_sum, dtw = axle.sum_difference()
    t_sum_s, dtw_s = axle.sum_difference_shaft()
    alpha = axle.alpha(run.info.axle.ratios.i_w)[m_ax]
    off = scen.offset
    spans = [coverage(axle.t, *window), coverage(tv.t, *window), coverage(vehicle.t, *window)]
    return WindowMetrics(
        window=window,
        tau_window=(window[0] - off, window[1] - off),
        samples=int(np.count_nonzero(m_ax)),
        covered=(max(a for a, _, _ in spans), min(b for _, b, _ in spans)),
        partial=any(short for _, _, short in spans),
        yaw_rate_error_mean_abs_deg_s=float(np.mean(np.abs(err))),
        yaw_rate_error_mean_deg_s=float(np.mean(err)),
        delta_tw_mean=float(np.mean(dtw[m_ax])),
        delta_tw_mean_abs=float(np.mean(np.abs(dtw[m_ax]))),
        delta_tw_shaft_mean=float(np.mean(dtw_s[m_ax])),
        t_sum_mean=float(np.mean(t_sum[m_ax])),
        t_sum_shaft_mean=float(np.mean(t_sum_s[m_ax])),
        alpha_mean=float(np.nanmean(alpha)) if np.any(np.isfinite(alpha)) else math.nan,
        alpha_min=float(np.nanmin(alpha)) if np.any(np.isfinite(alpha)) else math.nan,
        yaw_rate_error_peak_to_peak_deg_s=float(np.ptp(err)),
        yaw_rate_mean_deg_s=abs(float(np.degrees(np.mean(vehicle.yaw_rate[m_v])))),
        lateral_acceleration_mean=abs(float(np.mean(vehicle.ay[m_v]))),
        delta_tw_capacity_mode1=float(np.mean(tv.delta_tw_max_mode1[m_tv])),
        delta_tw_capacity_mode2a=float(np.mean(tv.delta_tw_max_mode2a[m_tv])),
        saturated_share=float(np.mean(tv.saturated[m_tv])),
    )


def partial_reasons(where: str, escape: EscapeMetrics | None, window: WindowMetrics | None) -> list[str]:
    """Why the Scenario I or II numbers cover part of their window only (empty when they cover it all)."""
    out: list[str] = []
    if window is not None and window.partial:
        (a, b), (c, d) = window.window, window.covered
        share = 100.0 * max(d - c, 0.0) / (b - a)
        out.append(
            f"{where}: the evaluation window t ∈ [{a:g}, {b:g}] s is only partly recorded (data t ∈ [{c:.3f}, "
            f"{d:.3f}] s, {share:.0f} % of it): the Scenario II metrics are means over that part"
        )
    if escape is not None and escape.partial:
        out.append(
            f"{where}: the run ends before v_x reached v_e = {escape.escape_speed:g} m/s and before its window's "
            f"end (largest v_x {escape.max_speed:.3f} m/s): the Scenario I metrics cover what was recorded"
        )
    return out


def delta_tw_gain(run: WindowMetrics, baseline: WindowMetrics) -> float | None:
    """|mean ΔT_w| over the baseline's |mean ΔT_w| in the same window (None when the baseline's is 0)."""
    if baseline.delta_tw_mean == 0.0:
        return None
    return abs(run.delta_tw_mean) / abs(baseline.delta_tw_mean)


# ---- every run --------------------------------------------------------------------------------
def envelope_metrics(run: Run, tolerance: float = ENVELOPE_TOLERANCE) -> EnvelopeMetrics:
    """The largest motor torque over the envelope and the samples beyond it."""
    axle = run.require(run.axle, AxleSignals)
    ex_l = axle.motor_torque_left - axle.motor_torque_limit_left
    ex_r = axle.motor_torque_right - axle.motor_torque_limit_right
    k_l, k_r = int(np.argmax(ex_l)), int(np.argmax(ex_r))
    left_wins = ex_l[k_l] >= ex_r[k_r]
    k = k_l if left_wins else k_r
    lim = np.concatenate([axle.motor_torque_limit_left, axle.motor_torque_limit_right])
    torque = np.concatenate([axle.motor_torque_left, axle.motor_torque_right])
    pos = lim > 0.0
    return EnvelopeMetrics(
        max_excess=float(ex_l[k_l] if left_wins else ex_r[k_r]),
        max_excess_motor="left" if left_wins else "right",
        max_excess_time=float(axle.t[k]),
        max_utilization=float(np.max(torque[pos] / lim[pos])) if np.any(pos) else math.nan,
        violations=int(np.count_nonzero((ex_l > tolerance) | (ex_r > tolerance))),
        samples=len(axle),
        tolerance=tolerance,
    )


def clutch_metrics(run: Run, tolerance: float = CAPACITY_TOLERANCE) -> tuple[ClutchMetrics, ...]:
    """Peak |T_c| of C1 and C2 against the capacity of the state each sample was in (eq. 41)."""
    axle = run.require(run.axle, AxleSignals)
    cap = run.info.axle.clutch
    out: list[ClutchMetrics] = []
    for name, torque, locked, energy in (
        ("C1", axle.clutch_torque_c1, axle.clutch_locked_c1, axle.clutch_energy_c1),
        ("C2", axle.clutch_torque_c2, axle.clutch_locked_c2, axle.clutch_energy_c2),
    ):
        mag = np.abs(torque)
        k = int(np.argmax(mag))
        limit = np.where(locked.astype(bool), cap.capacity_lock, cap.capacity_slip)
        out.append(
            ClutchMetrics(
                clutch=name,
                peak_abs_torque=float(mag[k]),
                peak_time=float(axle.t[k]),
                capacity=float(limit[k]),
                over_capacity=int(np.count_nonzero(mag > limit + tolerance)),
                slip_energy=float(energy[-1]),
            )
        )
    return tuple(out)


def _name(names: dict[int, str], code: int) -> str:
    return names.get(code, str(code))


def mode_timeline(run: Run) -> tuple[ModeSegment, ...]:
    """Stretches of constant (mode, clutch, clutch state, fault, forced) with the reason given at their start.

    From ``/eaxle/mode``; without it, the realized mode of ``/eaxle/axle_state`` (no reasons).
    """
    modes, clutches, states, faults = (run.code_names(p) for p in ("MODE", "CLUTCH", "STATE", "FAULT"))
    if run.mode is not None:
        m = run.mode
        keys = (m.mode, m.active_clutch, m.clutch_state, m.fault, m.forced)
        t = m.t
        segs = stretches(keys)
        return tuple(
            ModeSegment(
                start=float(t[a]),
                end=float(t[b] if b < len(t) else t[-1]),
                mode=_name(modes, int(m.mode[a])),
                clutch=_name(clutches, int(m.active_clutch[a])),
                state=_name(states, int(m.clutch_state[a])),
                fault=_name(faults, int(m.fault[a])),
                forced=bool(m.forced[a]),
                reason=str(m.reason[a]),
            )
            for a, b in segs
        )
    if run.axle is None:
        raise MissingData(MODE.name)
    ax = run.axle
    return tuple(
        ModeSegment(
            start=float(ax.t[a]),
            end=float(ax.t[b] if b < len(ax.t) else ax.t[-1]),
            mode=_name(modes, int(ax.mode[a])),
            clutch="",
            state="",
            fault="",
            forced=False,
            reason="(no /eaxle/mode: realized mode of /eaxle/axle_state)",
        )
        for a, b in stretches((ax.mode,))
    )


def mode_role(requested: str | None, timeline: Sequence[ModeSegment]) -> str | None:
    """The paper mode a run stands for: the requested one, else the coupled mode auto used longest, else 1."""
    if requested in PAPER_MODES:
        return requested
    time_in: dict[str, float] = {}
    for seg in timeline:
        time_in[seg.mode] = time_in.get(seg.mode, 0.0) + (seg.end - seg.start)
    coupled = {m: d for m, d in time_in.items() if m in COUPLED_MODES and d > 0.0}
    if coupled:
        return max(coupled, key=lambda m: coupled[m])
    if time_in:
        return max(time_in, key=lambda m: time_in[m])
    return None


def _attempt(errors: list[str], where: str, what: str, fn: Callable[[], T]) -> T | None:
    """``fn()``, or None with the reason appended to ``errors``."""
    try:
        return fn()
    except (MetricError, MissingData) as exc:
        errors.append(f"{where}: {what}: {exc}")
        return None


def evaluate(run: Run) -> RunMetrics:
    """Every metric that applies to ``run``; what cannot be computed is listed in ``errors``, naming the file."""
    where = str(run.path)
    errors: list[str] = []
    warnings: list[str] = [*run.info.problems, *run.bag.notes]
    if run.bag.truncated:
        errors.append(f"{where}: truncated or corrupt bag: {run.bag.truncated} (`eaxle bag recover` rebuilds it)")
    used = {t.TOPIC for t in _USED_BY.get(run.info.scenario.kind, _USED_BY[None])}
    warnings.extend(f"{where}: {why}" for topic, why in run.missing.items() if topic in used)

    scen = run.info.scenario
    kind = scen.kind
    if kind is None:
        name = run.info.scenario_name or "(none)"
        why = (
            "its parameters set neither scenario.escape_speed > 0 nor an evaluation window"
            if scen.from_bag
            else "the bag carries no scenario.* parameters (custom_data eaxle.parameters)"
        )
        errors.append(f"{where}: unknown scenario {name!r}: {why}; no Scenario I/II metrics")
    escape = _attempt(errors, where, "Scenario I metrics", lambda: escape_metrics(run)) if kind == "escape" else None
    window = _attempt(errors, where, "Scenario II metrics", lambda: window_metrics(run)) if kind == "window" else None
    envelope = _attempt(errors, where, "motor envelope", lambda: envelope_metrics(run))
    clutches = _attempt(errors, where, "clutch torque and energy", lambda: clutch_metrics(run)) or ()
    timeline = _attempt(errors, where, "mode timeline", lambda: mode_timeline(run)) or ()
    return RunMetrics(
        kind=kind,
        role=mode_role(run.info.mode, timeline),
        escape=escape,
        window=window,
        envelope=envelope,
        clutches=clutches,
        timeline=timeline,
        errors=tuple(errors),
        warnings=tuple(warnings),
        partial=tuple(partial_reasons(where, escape, window)),
    )
