"""Every reported metric converges with the plant's step: 1 and 10 substeps per 1 ms step agree.

Each shipped scenario runs in each of its modes through the embedded closed loop, once with the
shipped ``sim.substeps`` = 1 and once with 10, and every metric ``eaxle run`` reports (the
``eaxle_analysis`` metrics of the recorded bag, as in ``metrics.json``) must change by less than
1 %, or by less than the resolution the report prints it with where 1 % of the value is below it
(a torque of 0.1 N·m, a time of 1 ms, a yaw rate of 0.01 deg/s, an energy of 0.1 J). The time of a
peak is compared by what it marks: each run's signal at the other run's peak time is within that
tolerance of its own peak (a flat top has no single time of its maximum). Mode timelines must
switch in the same order, each switch within 1 % of its time or one supervisor period.

The 1-substep runs are the ones the paper-scenario tests make (one session fixture).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

from eaxle_analysis.analyze import evaluate_runs
from eaxle_analysis.results import RunResult
from eaxle_analysis.run import Run
from eaxle_analysis.signals import AxleSignals

from .closedloop import Runs

SUBSTEPS = 10
#: (scenario, mode, clutch): every shipped scenario in the modes the paper compares and in auto.
CASES = [
    ("scenario1_split_mu", "1", None),
    ("scenario1_split_mu", "2B", "C1"),
    ("scenario1_split_mu", "auto", None),
    *((s, m, c) for s in ("scenario2_80kmh_5deg", "scenario2_70kmh_7p5deg", "scenario2_60kmh_10deg")
      for m, c in (("1", None), ("2A", "C1"), ("auto", None))),
    ("straight_gentle", "auto", None),
]  # fmt: skip
RELATIVE = 0.01
#: one supervisor period, s (the supervisor decides at 100 Hz)
DECISION = 0.01

# the printed resolution of each metric (absent: compared exactly)
TORQUE, TIME, RATIO, SPEED, ENERGY, YAW = 0.1, 1e-3, 1e-3, 1e-3, 0.1, 0.01
RESOLUTION: dict[str, dict[str, float]] = {
    "escape": {
        "escape_time": TIME, "max_speed": SPEED, "peak_high_mu_torque": TORQUE, "peak_high_mu_ratio": RATIO,
        "peak_high_mu_torque_shaft": TORQUE, "low_mu_torque_peak": TORQUE, "low_mu_torque_mean": TORQUE,
    },
    "window": {
        "yaw_rate_error_mean_abs_deg_s": YAW, "yaw_rate_error_mean_deg_s": YAW, "delta_tw_mean": TORQUE,
        "delta_tw_mean_abs": TORQUE, "delta_tw_shaft_mean": TORQUE, "t_sum_mean": TORQUE,
        "t_sum_shaft_mean": TORQUE, "alpha_mean": RATIO, "alpha_min": RATIO, "delta_tw_gain": RATIO,
        "yaw_rate_error_peak_to_peak_deg_s": YAW, "yaw_rate_mean_deg_s": YAW, "lateral_acceleration_mean": SPEED,
        "delta_tw_capacity_mode1": TORQUE, "delta_tw_capacity_mode2a": TORQUE, "saturated_share": RATIO,
    },
    "envelope": {"max_excess": 0.01 * TORQUE, "max_utilization": RATIO},
    "clutch": {"peak_abs_torque": TORQUE, "slip_energy": ENERGY},
}  # fmt: skip
#: the peak time of each group and the peak it marks, compared through the signal it is the peak of
PEAK_TIMES = {
    "escape": ("peak_high_mu_time", "peak_high_mu_torque"),
    "envelope": ("max_excess_time", "max_excess"),
    "clutch": ("peak_time", "peak_abs_torque"),
}
#: labels that name the run itself, not a result
NAMES = {"window": ("baseline",), "envelope": ("max_excess_motor",)}


def close(a: float, b: float, resolution: float) -> bool:
    return abs(a - b) <= max(RELATIVE * max(abs(a), abs(b)), resolution)


# ---- the signals the peak times belong to -----------------------------------------------------
Signal = tuple[NDArray[np.float64], NDArray[np.float64]]  # (t, x)


def high_mu_torque(run: Run, side: str) -> Signal:
    a = run.require(run.axle, AxleSignals)
    return a.t, a.wheel_torque_left if side == "left" else a.wheel_torque_right


def envelope_excess(run: Run) -> Signal:
    a = run.require(run.axle, AxleSignals)
    return a.t, np.maximum(a.motor_torque_left - a.motor_torque_limit_left,
                           a.motor_torque_right - a.motor_torque_limit_right)  # fmt: skip


def clutch_torque(run: Run, clutch: str) -> Signal:
    a = run.require(run.axle, AxleSignals)
    return a.t, np.abs(a.clutch_torque_c1 if clutch == "C1" else a.clutch_torque_c2)


def at(signal: Signal, time: float) -> float:
    t, x = signal
    return float(x[int(np.argmin(np.abs(t - time)))])


def same_peak(signals: tuple[Signal, Signal], times: tuple[float, float], resolution: float) -> bool:
    """Each run's signal at the other's peak time is within tolerance of its own peak."""
    (sa, sb), (ta, tb) = signals, times
    return close(at(sa, ta), at(sa, tb), resolution) and close(at(sb, tb), at(sb, ta), resolution)


# ---- the comparison -----------------------------------------------------------------------------
def groups(result: RunResult) -> Iterator[tuple[str, str, Any]]:
    """(group name, label, metrics dataclass) of every metric group the run has."""
    m = result.metrics
    assert m is not None
    if m.escape is not None:
        yield "escape", "escape", m.escape
    if m.window is not None:
        yield "window", "window", m.window
    if m.envelope is not None:
        yield "envelope", "envelope", m.envelope
    for c in m.clutches:
        yield "clutch", c.clutch, c


def differences(a: RunResult, b: RunResult) -> list[str]:
    """Every metric of ``a`` and ``b`` that differs by more than its tolerance, described."""
    assert a.run is not None and b.run is not None and a.metrics is not None and b.metrics is not None
    out: list[str] = []
    ga, gb = list(groups(a)), list(groups(b))
    assert [g[:2] for g in ga] == [g[:2] for g in gb]
    signal: dict[str, Callable[[Run, Any], Signal]] = {
        "escape": lambda run, g: high_mu_torque(run, g.high_mu_side),
        "envelope": lambda run, g: envelope_excess(run),
        "clutch": lambda run, g: clutch_torque(run, g.clutch),
    }
    for (group, label, ma), (_, _, mb) in zip(ga, gb, strict=True):
        resolution = RESOLUTION[group]
        for field in dataclasses.fields(ma):
            name = field.name
            va, vb = getattr(ma, name), getattr(mb, name)
            where = f"{label}.{name}: {va!r} (1 substep) vs {vb!r} ({SUBSTEPS})"
            if name in NAMES.get(group, ()):
                continue
            if name == PEAK_TIMES.get(group, ("",))[0]:
                pair = (signal[group](a.run, ma), signal[group](b.run, mb))
                if not same_peak(pair, (va, vb), resolution[PEAK_TIMES[group][1]]):
                    out.append(where + " (the signals differ at each other's peak time)")
            elif name in resolution:
                if va is None or vb is None:
                    if va is not vb:
                        out.append(where)
                elif not close(float(va), float(vb), resolution[name]):
                    out.append(where + f" ({abs(va - vb) / max(abs(va), abs(vb), 1e-300):.2%})")
            elif va != vb:
                out.append(where + " (compared exactly)")
    ta, tb = a.metrics.timeline, b.metrics.timeline
    keys = [[(s.mode, s.clutch, s.state, s.fault, s.forced) for s in t] for t in (ta, tb)]
    if keys[0] != keys[1]:
        out.append(f"timeline: {keys[0]} vs {keys[1]}")
    else:
        for sa, sb in zip(ta, tb, strict=True):
            if abs(sa.start - sb.start) > max(RELATIVE * sa.start, DECISION) + 1e-9:
                out.append(f"timeline: {sa.mode}/{sa.clutch} from {sa.start:.3f} s vs {sb.start:.3f} s")
    return out


def evaluated(runs: Runs, scenario: str, mode: str, clutch: str | None, substeps: int) -> RunResult:
    """The run evaluated as ``eaxle analyze`` would with its Mode 1 baseline (for the ΔT_w gain)."""
    overrides = {} if substeps == 1 else {"sim.substeps": substeps}
    if scenario.startswith("scenario2") and mode != "1":
        return runs.pair(scenario, mode, clutch, **overrides)[1]
    if scenario.startswith("scenario2"):
        return runs.pair(scenario, mode, clutch, **overrides)[0]
    ev = evaluate_runs([runs.bag(scenario, mode, clutch, **overrides)])
    assert ev.errors == [], ev.errors
    return ev.results[0]


@pytest.mark.parametrize(("scenario", "mode", "clutch"), CASES)
def test_metrics_converge_with_the_step(runs: Runs, scenario: str, mode: str, clutch: str | None) -> None:
    one = evaluated(runs, scenario, mode, clutch, 1)
    ten = evaluated(runs, scenario, mode, clutch, SUBSTEPS)
    assert one.metrics is not None and (one.metrics.escape or one.metrics.window)  # the scenario's metrics exist
    assert not (problems := differences(one, ten)), "\n".join(problems)


def test_the_comparison_sees_a_change(runs: Runs) -> None:
    """The comparison is not vacuous: Mode 1 against Mode 2B of Scenario I differs where it must."""
    mode1 = evaluated(runs, "scenario1_split_mu", "1", None, 1)
    mode2b = evaluated(runs, "scenario1_split_mu", "2B", "C1", 1)
    found = "\n".join(differences(mode1, mode2b))
    for metric in ("escape.escape_time", "escape.peak_high_mu_torque:", "escape.peak_high_mu_time", "C1.slip_energy"):
        assert metric in found, found
    assert close(100.0, 100.9, TORQUE) and not close(100.0, 101.1, TORQUE) and not close(0.05, 0.07, YAW)
