"""Metrics of synthetic runs equal the answers their trajectories give in closed form."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from eaxle_analysis.metrics import (
    MetricError,
    ModeSegment,
    delta_tw_gain,
    evaluate,
    high_mu_side,
    mode_role,
)
from eaxle_analysis.results import RunResult, with_baselines
from eaxle_analysis.run import load_run
from eaxle_analysis.signals import VehicleSignals
from eaxle_analysis.timeseries import first_crossing, stretches, window_mask

from .conftest import S1_MODE1, S1_MODE2B, S2_MODE1, S2_MODE2A, Runs
from .synthetic import (
    I_W,
    LAMBDA,
    RIPPLE_CAPACITY,
    T_0,
    Trajectory,
    escape_scenario,
    escape_trajectory,
    record,
    window_scenario,
    window_trajectory,
)


def test_scenario_1_known_answers(runs: Runs) -> None:
    for path, spec, role in ((runs.s1_mode1, S1_MODE1, "1"), (runs.s1_mode2b, S1_MODE2B, "2B")):
        m = evaluate(load_run(path))
        assert m.errors == () and m.warnings == () and m.kind == "escape" and m.role == role
        e = m.escape
        assert e is not None
        # v_x = a·t crosses v_e = 1.5 m/s at 1.5/a, between samples: the interpolation is exact for a ramp
        assert e.escape_time == pytest.approx(1.5 / spec["accel"], abs=1e-12)
        assert e.high_mu_side == "left"  # μ_rl = 3.2 > μ_rr = 0.1
        assert e.peak_high_mu_torque == pytest.approx(spec["peak"], rel=1e-12)
        assert e.peak_high_mu_time == pytest.approx(spec["t_peak"], abs=1e-12)
        assert e.t0 == pytest.approx(T_0, rel=1e-12)  # i_w·T_m,max from the tooth numbers (eq. 40)
        assert e.peak_high_mu_ratio == pytest.approx(spec["peak"] / T_0, rel=1e-12)
        assert e.peak_high_mu_torque_shaft == pytest.approx(0.9 * spec["peak"], rel=1e-12)
        assert e.low_mu_torque_peak == e.low_mu_torque_mean == pytest.approx(spec["low"])
        assert e.a_uni == pytest.approx(1.0 + LAMBDA, rel=1e-12)


def test_scenario_2_known_answers_and_gain(runs: Runs) -> None:
    m1 = evaluate(load_run(runs.s2_mode1))
    m2 = evaluate(load_run(runs.s2_mode2a))
    for m, spec in ((m1, S2_MODE1), (m2, S2_MODE2A)):
        assert m.errors == () and m.kind == "window"
        w = m.window
        assert w is not None
        assert w.window == (0.6, 0.9) and w.tau_window == pytest.approx((0.5, 0.8))
        assert w.samples == 301  # 1 kHz, both ends included
        assert w.yaw_rate_error_mean_abs_deg_s == pytest.approx(spec["error_deg"], rel=1e-12)
        assert w.yaw_rate_error_mean_deg_s == pytest.approx(spec["error_deg"], rel=1e-12)
        assert w.delta_tw_mean == pytest.approx(spec["delta_tw"]) and w.delta_tw_mean_abs == -spec["delta_tw"]
        assert w.t_sum_mean == pytest.approx(spec["t_sum"])
        # α = T_Σ / (i_w·(T_lim,L + T_lim,R)) with both limits at 21 N·m (eq. 56)
        assert w.alpha_mean == pytest.approx(spec["t_sum"] / (I_W * 42.0), rel=1e-12)
        assert w.alpha_min == pytest.approx(w.alpha_mean, rel=1e-12)
        assert w.yaw_rate_error_peak_to_peak_deg_s == pytest.approx(0.1, rel=1e-9)  # the 10 Hz ripple
        assert w.yaw_rate_mean_deg_s == pytest.approx(math.degrees(0.5), rel=1e-12)
        assert w.lateral_acceleration_mean == pytest.approx(16.0, rel=1e-12)  # |mean a_y| of a left turn
        assert (w.delta_tw_capacity_mode1, w.delta_tw_capacity_mode2a) == pytest.approx(RIPPLE_CAPACITY)
        assert w.saturated_share == pytest.approx(150 / 301)  # t ∈ [0.6, 0.75) of the 301 samples
    assert m2.window is not None and m1.window is not None
    assert delta_tw_gain(m2.window, m1.window) == pytest.approx(141.0 / 100.0)
    results = [RunResult(runs.s2_mode1, "m1", load_run(runs.s2_mode1), m1),
               RunResult(runs.s2_mode2a, "m2a", load_run(runs.s2_mode2a), m2)]  # fmt: skip
    gained = with_baselines(results)
    windows = [r.metrics.window for r in gained if r.metrics is not None]
    assert [(w.delta_tw_gain, w.baseline) for w in windows if w is not None] == [
        (1.0, "m1"),
        (pytest.approx(1.41), "m1"),
    ]


def test_clutch_energy_capacity_and_timeline(runs: Runs) -> None:
    m = evaluate(load_run(runs.s2_mode2a))
    c1, c2 = m.clutches
    assert (c1.clutch, c1.peak_abs_torque, c1.capacity, c1.over_capacity) == ("C1", 60.0, 300.0, 0)
    assert c1.peak_time == pytest.approx(0.3)
    assert c1.slip_energy == pytest.approx(50.0 * 0.7)  # 50 W from t = 0.3 s to 1.0 s
    assert c2.peak_abs_torque == 0.0 and c2.slip_energy == 0.0
    assert [(s.mode, s.clutch, s.state, s.reason) for s in m.timeline] == [
        ("1", "NONE", "OPEN", "independent drive"),
        ("2A", "C1", "SLIP", "yaw demand beyond Mode 1"),
    ]
    assert m.timeline[0].start == pytest.approx(0.01) and m.timeline[1].start == pytest.approx(0.3)
    assert m.timeline[1].end == pytest.approx(1.0)
    env = m.envelope
    assert env is not None
    # T_mL = 18, T_mR = 19 under limits of 21 N·m: 2 N·m of margin, 19/21 used
    assert env.violations == 0 and env.max_excess == pytest.approx(-2.0) and env.max_excess_motor == "right"
    assert env.max_utilization == pytest.approx(19.0 / 21.0)


def test_envelope_violations_and_over_capacity_are_counted(tmp_path: Path) -> None:
    base = escape_trajectory(**S1_MODE1)
    assert base.axle is not None
    axle = base.axle

    def over(t: float) -> dict[str, float]:
        values = dict(axle(t))
        if 0.100 <= t < 0.110:  # ten samples 0.5 N·m over the envelope, the clutch at 320 N·m while slipping
            values.update(motor_torque_right=21.5, clutch_torque_c2=-320.0)
        return values

    path = record(tmp_path / "over", dataclasses.replace(base, axle=over), 0.3, escape_scenario())
    m = evaluate(load_run(path))
    assert m.envelope is not None
    assert (m.envelope.violations, m.envelope.max_excess, m.envelope.max_excess_motor) == (10, 0.5, "right")
    c2 = m.clutches[1]
    assert (c2.peak_abs_torque, c2.capacity, c2.over_capacity) == (320.0, 300.0, 10)


def test_high_mu_side_follows_the_tires() -> None:
    t = np.linspace(0.0, 1.0, 5)
    z = np.zeros(5)
    veh = VehicleSignals(t=t, vx=z, yaw_rate=z, ay=z, steer_angle=z, fx_rl=z, fx_rr=z, mu_rl=z + 0.1, mu_rr=z + 3.0)
    assert high_mu_side(veh) == "right"
    with pytest.raises(MetricError, match="not a split-μ run"):
        high_mu_side(dataclasses.replace(veh, mu_rl=z + 3.0))


def test_escape_never_reached_is_none_not_an_error(tmp_path: Path) -> None:
    slow = escape_trajectory(accel=0.5, peak=200.0, t_peak=0.1, low=1.0)
    m = evaluate(load_run(record(tmp_path / "slow", slow, 2.0, escape_scenario())))  # the whole window [0, 2] s
    assert m.errors == () and m.escape is not None and m.partial == ()
    assert m.escape.escape_time is None and m.escape.max_speed == pytest.approx(1.0)
    assert not m.escape.partial


def test_a_scenario_1_run_cut_before_its_escape_is_partial(tmp_path: Path) -> None:
    cut = evaluate(load_run(record(tmp_path / "cut", escape_trajectory(**S1_MODE1), 0.3, escape_scenario())))
    assert cut.escape is not None and cut.escape.escape_time is None  # t_e = 0.405 s was not recorded
    assert cut.escape.partial and cut.is_partial
    (reason,) = cut.partial
    assert "ends before v_x reached v_e = 1.5 m/s" in reason and str(tmp_path / "cut") in reason
    after = evaluate(load_run(record(tmp_path / "after", escape_trajectory(**S1_MODE1), 0.5, escape_scenario())))
    assert after.escape is not None and not after.escape.partial  # cut after its escape: the metrics are whole
    assert after.escape.escape_time == pytest.approx(1.5 / S1_MODE1["accel"])


@pytest.mark.parametrize(
    ("duration", "covered"),
    [(0.7, (0.6, 0.7)), (0.601, (0.6, 0.601))],
)
def test_a_window_recorded_in_part_is_marked_partial(
    tmp_path: Path, duration: float, covered: tuple[float, float]
) -> None:
    """A run cut inside its window [0.6, 0.9] s: means over what is there, marked partial with the share."""
    path = record(tmp_path / "cut", window_trajectory(**S2_MODE1), duration, window_scenario(), mode="1")
    m = evaluate(load_run(path))
    assert m.errors == ()
    w = m.window
    assert w is not None and w.partial and m.is_partial
    assert w.covered == pytest.approx(covered)
    assert w.samples == round((covered[1] - covered[0]) * 1000) + 1
    assert w.yaw_rate_error_mean_abs_deg_s == pytest.approx(S2_MODE1["error_deg"])  # the means of what is there
    (reason,) = m.partial
    share = 100 * (covered[1] - covered[0]) / 0.3
    assert f"t ∈ [0.6, 0.9] s is only partly recorded (data t ∈ [{covered[0]:.3f}, {covered[1]:.3f}] s, " in reason
    assert f"{share:.0f} % of it" in reason


def test_a_whole_window_is_not_partial(runs: Runs) -> None:
    for path in (runs.s2_mode1, runs.s2_mode2a, runs.s1_mode1):
        m = evaluate(load_run(path))
        assert m.partial == () and not m.is_partial
        assert m.window is None or (not m.window.partial and m.window.covered == pytest.approx((0.6, 0.9)))


def test_a_gain_against_a_partial_baseline_is_partial(runs: Runs, tmp_path: Path) -> None:
    cut_base = record(tmp_path / "base", window_trajectory(**S2_MODE1), 0.75, window_scenario(), mode="1")
    results = [RunResult(p, p.name, run := load_run(p), evaluate(run)) for p in (cut_base, runs.s2_mode2a)]
    base, run_2a = with_baselines(results)
    assert base.metrics is not None and run_2a.metrics is not None and run_2a.metrics.window is not None
    assert run_2a.metrics.window.delta_tw_gain == pytest.approx(1.41)
    assert run_2a.metrics.window.partial  # the numbers it compares are partial
    assert any("whose window is only partly recorded" in r for r in run_2a.partial)


def test_auto_runs_stand_for_the_coupled_mode_they_used() -> None:
    def seg(a: float, b: float, mode: str) -> ModeSegment:
        return ModeSegment(a, b, mode, "", "", "NONE", False, "")

    timeline = [seg(0.0, 1.0, "1"), seg(1.0, 1.4, "2A"), seg(1.4, 3.0, "1")]
    assert mode_role("auto", timeline) == "2A"
    assert mode_role("auto", [seg(0.0, 3.0, "1")]) == "1"
    assert mode_role("2B", timeline) == "2B"
    assert mode_role(None, []) is None


def test_first_crossing_window_and_stretches() -> None:
    t = np.array([0.0, 1.0, 2.0, 3.0])
    assert first_crossing(t, np.array([0.0, 1.0, 3.0, 4.0]), 2.0) == pytest.approx(1.5)
    assert first_crossing(t, np.array([5.0, 6.0, 7.0, 8.0]), 2.0) == 0.0
    assert first_crossing(t, np.zeros(4), 2.0) is None
    # ends included on the nanosecond grid, even where float seconds would round past them
    ts = np.linspace(0.001, 1.0, 1000)
    assert int(np.count_nonzero(window_mask(ts, 0.3, 0.6))) == 301
    assert stretches([np.array([1, 1, 2, 2, 2, 1]), np.array([0, 0, 0, 1, 1, 1])]) == [(0, 2), (2, 3), (3, 5), (5, 6)]
    assert stretches([np.array([])]) == []


def test_missing_axle_state_is_an_error_naming_file_and_topic(tmp_path: Path) -> None:
    only_vehicle = Trajectory(vehicle=escape_trajectory(**S1_MODE1).vehicle)
    path = record(tmp_path / "noaxle", only_vehicle, 0.2, escape_scenario())
    m = evaluate(load_run(path))
    assert m.escape is None and m.envelope is None
    assert any(str(path) in e and "/eaxle/axle_state" in e and "Scenario I" in e for e in m.errors)
