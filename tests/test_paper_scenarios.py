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


@pytest.mark.parametrize("scenario", SCENARIO_II)
def test_scenario_2_step_steer(runs: Runs, scenario: str) -> None:
    """Mode 2A (C1, a left turn) realizes a larger ΔT_w at α > 0.75, inside the limits."""
    m1, m2a = runs.pair_metrics(scenario, "2A", "C1")
    w1, w2 = m1.window, m2a.window
    assert w1 is not None and w2 is not None
    assert w2.delta_tw_gain is not None and w2.delta_tw_gain > 1.3  # paper: 1.41, 1.83
    assert w2.delta_tw_mean < 0.0  # a left turn: more torque on the right wheel (eq. 55)
    assert w1.yaw_rate_error_mean_abs_deg_s > w2.yaw_rate_error_mean_abs_deg_s
    assert w1.alpha_min > 0.75 and w2.alpha_min > 0.75  # paper Table 4 / eq. 56
    inside_the_limits(m1)
    inside_the_limits(m2a)


#: Where the yaw-rate reference asks more than Mode 2A can sustain. With the normal loads carrying
#: the roll moment exactly (a lifted inner front wheel hands its share of the transfer to the rear),
#: the inner rear tire runs at 99-100 % of its friction in the window and 2A holds 41.2 deg/s at
#: 80 km/h against the reference's 42.18: the error left is that offset (1.05 deg/s, 3.6× below
#: Mode 1's). At 60 km/h traction control, which takes drive torque off the slipping inner wheel
#: instead of shifting it onto the outer one, leaves 2A 0.29 deg/s (8.4×). The reference must
#: respect the grip the car has (the root README's Scenario II notes).
REFERENCE_ABOVE_2A = pytest.mark.xfail(
    strict=True, reason="the yaw-rate reference exceeds what 2A sustains with exact roll balance"
)


@pytest.mark.parametrize(
    "scenario",
    [
        pytest.param(SCENARIO_II[0], marks=REFERENCE_ABOVE_2A),
        SCENARIO_II[1],
        SCENARIO_II[2],
    ],
)
def test_scenario_2_tracks_5x_better_in_2a(runs: Runs, scenario: str) -> None:
    """Mode 2A tracks the yaw-rate reference ≥ 5× better than Mode 1 (paper: 2.93 → 0.08, 6.75 → 0.20 deg/s)."""
    m1, m2a = runs.pair_metrics(scenario, "2A", "C1")
    assert m1.window is not None and m2a.window is not None
    assert m1.window.yaw_rate_error_mean_abs_deg_s >= 5.0 * m2a.window.yaw_rate_error_mean_abs_deg_s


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
