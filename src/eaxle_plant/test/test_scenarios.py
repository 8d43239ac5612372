"""The shipped scenarios: self-contained ROS 2 parameter files, and the calibrations they document."""

from __future__ import annotations

import math

import numpy as np
import pytest

from eaxle_model.statics import wheel_torques
from eaxle_params import paramfile
from eaxle_params.schema import names
from eaxle_plant.driver import Driver
from eaxle_plant.plant import Plant
from eaxle_plant.scenario import ScenarioParams

from .helpers import SCENARIOS, constant, first_time, params, run

SHIPPED = sorted(p.stem for p in SCENARIOS.glob("*.yaml"))
SCENARIO_II = ["scenario2_80kmh_5deg", "scenario2_70kmh_7p5deg", "scenario2_60kmh_10deg"]


def test_the_paper_scenarios_are_shipped() -> None:
    assert {"scenario1_split_mu", "straight_gentle", *SCENARIO_II} <= set(SHIPPED)


@pytest.mark.parametrize("name", SHIPPED)
def test_scenario_file_sets_every_key(name: str) -> None:
    """``sim`` entries, every ``scenario.*`` key given (nothing leaks from the defaults), flat values.

    Beside them at most the road grade the allocator's yaw-rate reference assumes, which must be the
    scenario's (the allocator's default 0 stands for a flat road).
    """
    entries = paramfile.read(SCENARIOS / f"{name}.yaml")
    assert [node for node, _ in entries] in (["sim"], ["sim", "allocator"])
    controller = dict(entries[1][1]) if len(entries) > 1 else {}
    assert set(controller) <= {"reference.road_grade"}
    assert controller.get("reference.road_grade", 0.0) == entries[0][1]["scenario.grade"]
    keys = set(entries[0][1])
    assert keys == {f"scenario.{n}" for n in names(ScenarioParams)}
    for value in entries[0][1].values():
        assert isinstance(value, (bool, int, float, str)) or all(isinstance(v, (int, float, str)) for v in value)
    assert params(name)[1].scenario.name == name


def split_mu_launch(mode: str) -> dict[str, np.ndarray]:
    """Scenario I open loop: both motors at T_m,max (full pedal), C1 locked in Mode 2B."""
    p = Plant(*params("scenario1_split_mu"))
    t_max = p.axle.motor.t_max
    rec = run(p, 1.0, constant((t_max, t_max, 0.0, 0.0, mode == "2B", False, 0.0)),
              ("vx", "motor_torque_left", "motor_torque_right", "clutch_torque_c1", "shaft_torque_left",
               "shaft_torque_right"))  # fmt: skip
    rec["wheel_torque_left"] = wheel_torques(p.ratios, rec["motor_torque_left"], rec["motor_torque_right"],
                                             rec["clutch_torque_c1"])[0]  # fmt: skip
    return rec


def test_scenario1_calibration() -> None:
    """Mode 1 caps the high-μ wheel at T_0 (eq. 22); 2B aggregates ≈ (1+λ) T_0 on it, escapes ≥ 1.8× sooner."""
    axle, sim = params("scenario1_split_mu")
    t_0, lam, v_e = axle.t0, axle.ratios.lam, sim.scenario.escape_speed
    m1, m2 = split_mu_launch("1"), split_mu_launch("2B")
    assert m1["wheel_torque_left"].max() == pytest.approx(t_0, rel=1e-9)
    assert 2.4 * t_0 <= m2["wheel_torque_left"].max() <= 3.2 * t_0  # paper: 2.890 T_0
    assert first_time(m1["time"], m1["vx"] >= v_e) >= 1.8 * first_time(m2["time"], m2["vx"] >= v_e)
    # quasi-steady aggregation, eq. 34 with the low-μ wheel's own small torque: T_sL + λ T_sR ≈ (1+λ) T_0
    late = (m2["time"] > 0.3) & (m2["time"] < 0.8)
    aggregated = m2["shaft_torque_left"][late] + lam * m2["shaft_torque_right"][late]
    assert aggregated.mean() == pytest.approx((1.0 + lam) * t_0, rel=0.04)
    assert m2["shaft_torque_right"][late].mean() < 0.2 * t_0  # the low-μ wheel: its own inertia and ≈ μ_low F_z R_w


def test_scenario1_at_mu_1p6_saturates_the_high_mu_tire() -> None:
    """With μ_high = 1.6 the tire cannot carry the aggregated torque: the locked pair spins, 2B gains nothing."""
    p = Plant(*params("scenario1_split_mu", {"scenario.mu": [1.6, 0.1, 1.6, 0.1]}))
    rec = run(p, 1.0, constant((21.0, 21.0, 0.0, 0.0, True, False, 0.0)), ("vx", "slip_ratio_rl"))
    assert rec["slip_ratio_rl"].max() == pytest.approx(p.sim.tire.slip_limit)
    base = Plant(*params("scenario1_split_mu", {"scenario.mu": [1.6, 0.1, 1.6, 0.1]}))
    ref = run(base, 1.0, constant((21.0, 21.0, 0.0, 0.0, False, False, 0.0)), ("vx",))
    assert rec["vx"][-1] < ref["vx"][-1]


@pytest.mark.parametrize("name", SCENARIO_II)
def test_scenario2_grade_gives_alpha_0p8(name: str) -> None:
    """Mode 1 with an equal split holds the speed at α = T_Σ/T_Σ,max ≈ 0.8 in the window (eq. 56: > 0.75)."""
    p = Plant(*params(name))
    s = p.sim.scenario
    driver = Driver(p.sim.driver, s, p.sim.vehicle)
    i_w = p.ratios.i_w
    requests: list[float] = []

    def control(q: Plant) -> tuple[float, float, float, float, bool, bool, float]:
        out = driver.update(q.time, q.vx, q.dt)
        requests.append(out.torque_request)
        return (out.torque_request / (2 * i_w), out.torque_request / (2 * i_w), 0.0, 0.0, False, False, out.steer_angle)

    rec = run(p, s.duration, control, ("vx", "motor_torque_limit_left", "motor_torque_limit_right", "ay"))
    window = (rec["time"] >= s.eval_start) & (rec["time"] <= s.eval_end)
    t_sum_max = i_w * (rec["motor_torque_limit_left"] + rec["motor_torque_limit_right"])
    alpha = np.minimum(np.array(requests), t_sum_max) / t_sum_max
    assert 0.77 < alpha[window].mean() < 0.83
    assert alpha[window].min() > 0.75
    assert np.abs(rec["vx"][window] - s.target_speed).max() < 1.0  # the PI holds the speed
    assert rec["ay"][window].mean() > 1.25 * 9.80665  # near the adhesion limit after the step
    degrees = float(name.split("_")[2].removesuffix("deg").replace("p", "."))
    assert s.steer_amplitude == pytest.approx(math.radians(degrees), rel=1e-5)


def test_straight_gentle_stays_far_from_every_limit() -> None:
    """The gentle drive asks for a small T_Σ only, straight ahead: nothing to leave Mode 1 for."""
    p = Plant(*params("straight_gentle"))
    s = p.sim.scenario
    driver = Driver(p.sim.driver, s, p.sim.vehicle)
    requests: list[float] = []

    def control(q: Plant) -> tuple[float, float, float, float, bool, bool, float]:
        out = driver.update(q.time, q.vx, q.dt)
        requests.append(out.torque_request)
        half = out.torque_request / (2 * q.ratios.i_w)
        return (half, half, 0.0, 0.0, False, False, out.steer_angle)

    rec = run(p, s.duration, control, ("vx", "yaw_rate", "slip_ratio_rl"))
    assert max(requests) <= 0.5 * p.axle.t0
    assert rec["vx"][-1] > s.initial_speed + 2.0  # it does drive
    assert np.abs(rec["yaw_rate"]).max() == 0.0 and np.abs(rec["slip_ratio_rl"]).max() < 0.02
