"""The paper's scenarios end to end through the embedded closed loop (paper §5; the root README's comparison).

Plant, supervisor, allocator and CAN bridge run as in ``eaxle run``; the metrics are read back
from the recorded bags by ``eaxle_analysis``, as ``eaxle analyze`` computes them.
"""

from __future__ import annotations

import pytest

from eaxle_analysis.metrics import RunMetrics
from eaxle_model.axle import load_axle

from .closedloop import Runs, record

AXLE = load_axle()
SCENARIO_II = ("scenario2_80kmh_5deg", "scenario2_70kmh_7p5deg", "scenario2_60kmh_10deg")


def inside_the_limits(m: RunMetrics) -> None:
    """Motors inside the one envelope of every mode, clutches inside their 300 N·m (paper §4.3, §5)."""
    assert m.envelope is not None
    assert m.envelope.violations == 0, m.envelope
    for c in m.clutches:
        assert c.peak_abs_torque <= AXLE.clutch.capacity_lock + 1e-9, c
        assert c.over_capacity == 0, c


def test_scenario_1_split_mu_escape(runs: Runs) -> None:
    """Mode 1 peaks at T_0, Mode 2B (C1) aggregates toward (1 + λ)·T_0 and escapes ≥ 1.8× sooner."""
    m1, m2b = runs.metrics("scenario1_split_mu", "1"), runs.metrics("scenario1_split_mu", "2B", "C1")
    e1, e2 = m1.escape, m2b.escape
    assert e1 is not None and e2 is not None
    assert e1.high_mu_side == e2.high_mu_side == "left"
    assert e1.peak_high_mu_ratio == pytest.approx(1.0, abs=0.05)  # paper: 1.004·T_0
    assert 2.4 <= e2.peak_high_mu_ratio <= 3.2  # paper: 2.890·T_0, A_uni = 2.70
    assert e1.escape_time is not None and e2.escape_time is not None
    assert e1.escape_time >= 1.8 * e2.escape_time  # paper: 0.43 → 0.19 s
    inside_the_limits(m1)
    inside_the_limits(m2b)


@pytest.mark.parametrize(("scenario", "gain"), zip(SCENARIO_II, (1.3, 1.05, 1.05), strict=True))
def test_scenario_2_step_steer(runs: Runs, scenario: str, gain: float) -> None:
    """Mode 2A (C1, a left turn) realizes a larger ΔT_w at α > 0.75, inside the limits.

    The ΔT_w gain of a tracking run is what following the reference takes beyond Mode 1's limit
    (paper: 1.41 at 80 km/h, 1.83 at 70): with a reference within 2A's reach it is 1.7 at 80 km/h and
    1.25, 1.08 at 70 and 60, where Mode 1 falls short by less. The axle's own figure, the 2A/Mode 1
    ΔT_w capacity at the operating point (eq. 30 over eq. 23), exceeds 1.3 in every case.
    """
    m1, m2a = runs.pair_metrics(scenario, "2A", "C1")
    w1, w2 = m1.window, m2a.window
    assert w1 is not None and w2 is not None
    assert w2.delta_tw_gain is not None and w2.delta_tw_gain > gain
    assert w2.delta_tw_capacity_mode2a > 1.3 * w2.delta_tw_capacity_mode1
    assert w2.delta_tw_mean < 0.0  # a left turn: more torque on the right wheel (eq. 55)
    assert w1.yaw_rate_error_mean_abs_deg_s > w2.yaw_rate_error_mean_abs_deg_s
    assert w1.alpha_min > 0.75 and w2.alpha_min > 0.75  # paper Table 4 / eq. 56
    inside_the_limits(m1)
    inside_the_limits(m2a)


@pytest.mark.parametrize("scenario", SCENARIO_II)
def test_scenario_2_tracks_5x_better_in_2a(runs: Runs, scenario: str) -> None:
    """Mode 2A tracks the yaw-rate reference ≥ 5× better than Mode 1 (paper: 2.93 → 0.08, 6.75 → 0.20 deg/s)."""
    m1, m2a = runs.pair_metrics(scenario, "2A", "C1")
    assert m1.window is not None and m2a.window is not None
    assert m1.window.yaw_rate_error_mean_abs_deg_s >= 5.0 * m2a.window.yaw_rate_error_mean_abs_deg_s


@pytest.mark.parametrize("scenario", SCENARIO_II)
@pytest.mark.parametrize("mode", ["1", "2A", "auto"])
def test_scenario_2_holds_the_yaw_rate_without_a_limit_cycle(runs: Runs, scenario: str, mode: str) -> None:
    """In the window the yaw-rate error stays within 0.1 deg/s peak to peak: no sustained oscillation
    (in auto: 2A engaged before the window, also where Mode 1 nearly suffices)."""
    w = runs.metrics(scenario, mode, "C1" if mode == "2A" else None).window
    assert w is not None
    assert w.yaw_rate_error_peak_to_peak_deg_s < 0.1, w


def test_reference_at_80_kmh_is_within_2a_reach_for_eta_within_0_01(runs: Runs) -> None:
    """η ± 0.01 around the shipped 0.85: Mode 2A still ≥ 5× better than Mode 1 at 80 km/h, 5°."""
    for eta in (0.84, 0.86):
        over = {"allocator.reference.adhesion_margin": eta}
        m1 = runs.metrics(SCENARIO_II[0], "1", None, **over).window
        m2a = runs.metrics(SCENARIO_II[0], "2A", "C1", **over).window
        assert m1 is not None and m2a is not None
        assert m1.yaw_rate_error_mean_abs_deg_s >= 5.0 * m2a.yaw_rate_error_mean_abs_deg_s, (eta, m1, m2a)


def test_capability_at_80_kmh_does_not_depend_on_the_reference(runs: Runs) -> None:
    """At its ΔT_w capacity a mode sustains the same yaw rate whatever the reference asks: 2A more than Mode 1.

    The shipped Mode 1 run is at its eq. 23 capacity all window; a run asking the whole friction
    circle (η = 1) sustains the same yaw rate. In Mode 2A that run holds its eq. 30 capacity all
    window without a limit cycle and sustains ≥ 5 % more yaw rate and lateral acceleration than Mode 1.
    """
    greedy = {"allocator.reference.adhesion_margin": 1.0}
    shipped = runs.metrics(SCENARIO_II[0], "1").window
    mode1 = runs.metrics(SCENARIO_II[0], "1", None, **greedy).window
    mode2a = runs.metrics(SCENARIO_II[0], "2A", "C1", **greedy).window
    assert shipped is not None and mode1 is not None and mode2a is not None
    assert shipped.saturated_share > 0.99 and mode1.saturated_share > 0.99 and mode2a.saturated_share > 0.99
    assert mode1.yaw_rate_mean_deg_s == pytest.approx(shipped.yaw_rate_mean_deg_s, rel=0.005)
    assert mode1.lateral_acceleration_mean == pytest.approx(shipped.lateral_acceleration_mean, rel=0.005)
    assert mode2a.yaw_rate_mean_deg_s > 1.05 * mode1.yaw_rate_mean_deg_s
    assert mode2a.lateral_acceleration_mean > 1.05 * mode1.lateral_acceleration_mean
    assert mode2a.yaw_rate_error_peak_to_peak_deg_s < 0.1  # saturated, and still no limit cycle
    assert mode2a.delta_tw_mean_abs > 1.5 * mode1.delta_tw_mean_abs


def coupled_modes(m: RunMetrics) -> set[tuple[str, str]]:
    return {(s.mode, s.clutch) for s in m.timeline if s.mode not in ("1", "SAFE")}


def test_auto_chooses_2b_with_c1_in_scenario_1(runs: Runs) -> None:
    """The left wheel grips: the supervisor locks C1, which aggregates torque onto it (eaxle_model.statics)."""
    m = runs.metrics("scenario1_split_mu", "auto")
    assert coupled_modes(m) == {("2B", "C1")}


def test_auto_chooses_2a_with_c1_in_scenario_2(runs: Runs) -> None:
    """The left turn asks for more ΔT_w < 0 than Mode 1 gives: C1 slips (it moves torque left → right)."""
    m = runs.metrics("scenario2_80kmh_5deg", "auto")
    assert coupled_modes(m) == {("2A", "C1")}
    assert m.window is not None
    inside_the_limits(m)


def test_auto_stays_in_mode_1_on_a_gentle_straight_drive(runs: Runs) -> None:
    m = runs.metrics("straight_gentle", "auto")
    assert {s.mode for s in m.timeline} == {"1"}


def test_two_identical_runs_give_identical_bags(runs: Runs) -> None:
    """Same inputs, same bag, byte for byte (the bag's own name is part of it: both are called 'run')."""
    first, second = runs.root / "first" / "run", runs.root / "second" / "run"
    record(first, "scenario1_split_mu", "2B", "C1")
    record(second, "scenario1_split_mu", "2B", "C1")
    for name in ("run.mcap", "metadata.yaml"):
        assert (first / name).read_bytes() == (second / name).read_bytes(), name
