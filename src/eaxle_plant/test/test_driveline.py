"""Driveline and clutches against the paper's static mapping and lock kinematics (eqs. 15–20, 33, 44–49)."""

from __future__ import annotations

import numpy as np
import pytest

from eaxle_model.friction import mu_eq, slip_torque_of
from eaxle_model.statics import wheel_torques
from eaxle_plant.plant import Plant, lag_mean

from .helpers import constant, params, plant, run

# a heavy "dyno" car: the wheels turn at a nearly constant speed, so the driveline is quasi-steady
DYNO = {"vehicle__mass": 5000.0, "vehicle__yaw_inertia": 20000.0, "scenario__initial_speed": 10.0}
SHAFTS = ("shaft_torque_left", "shaft_torque_right", "motor_torque_left", "motor_torque_right", "wheel_speed_rl")


def quasi_steady(p: Plant, command: tuple[float, float, float, float, bool, bool, float]) -> dict[str, float]:
    """Outputs after 1 s under a constant command (actuators settled: T_d + 30 τ_a < 1 s)."""
    rec = run(p, 1.0, constant(command), (*SHAFTS, "clutch_torque_c1", "clutch_torque_c2",
                                          "clutch_slip_speed_c1", "clutch_slip_speed_c2"))  # fmt: skip
    return {name: float(values[-1]) for name, values in rec.items()}


def test_open_clutches_give_eq20() -> None:
    """Mode 1: T_wL = i_w T_mL, T_wR = i_w T_mR (eq. 20) for the dynamic half-shaft torques."""
    p = plant(**DYNO)
    s = quasi_steady(p, (15.0, 6.0, 0.0, 0.0, False, False, 0.0))
    expected = wheel_torques(p.ratios, s["motor_torque_left"], s["motor_torque_right"])
    assert s["motor_torque_left"] == pytest.approx(15.0) and s["motor_torque_right"] == pytest.approx(6.0)
    assert s["shaft_torque_left"] == pytest.approx(expected[0], abs=0.5)
    assert s["shaft_torque_right"] == pytest.approx(expected[1], abs=0.5)
    assert s["clutch_torque_c1"] == s["clutch_torque_c2"] == 0.0


@pytest.mark.parametrize("clutch", [1, 2])
def test_constant_slip_torque_gives_eq15(clutch: int) -> None:
    """Mode 2A: the sliding clutch transmits eq. 46 and the shafts carry eq. 15 (C1) or its mirror (C2)."""
    p = plant(**DYNO)
    f_n = 1500.0
    s = quasi_steady(p, (12.0, 12.0, f_n if clutch == 1 else 0.0, f_n if clutch == 2 else 0.0, False, False, 0.0))
    slip = s[f"clutch_slip_speed_c{clutch}"]
    # eq. 47 with eqs. 2 and 9: Δω_1 = k_d ω_mL − k_o ω_mR with ω_m = i_w ω_w once the shafts are steady
    w_l, w_r = p.ratios.i_w * p.read("wheel_speed_rl"), p.ratios.i_w * p.read("wheel_speed_rr")
    w_d, w_o = (w_l, w_r) if clutch == 1 else (w_r, w_l)
    assert slip == pytest.approx(p.ratios.k_d * w_d - p.ratios.k_o * w_o, rel=1e-3)
    assert slip < 0.0  # the split ring outruns the output ring it meets (λ > 1)
    t_c = s[f"clutch_torque_c{clutch}"]
    assert t_c == pytest.approx(-slip_torque_of(p.axle.clutch, f_n, slip), rel=1e-12)
    assert t_c > 0.0  # from the output ring toward the split ring (paper §3.2)
    t_c1, t_c2 = (t_c, 0.0) if clutch == 1 else (0.0, t_c)
    expected = wheel_torques(p.ratios, s["motor_torque_left"], s["motor_torque_right"], t_c1, t_c2)
    assert s["shaft_torque_left"] == pytest.approx(expected[0], abs=0.5)
    assert s["shaft_torque_right"] == pytest.approx(expected[1], abs=0.5)
    # the split-ring side loses k_1 T_c, the other side gains k_2 T_c (eq. 16: k_1 = λ k_2)
    donor, receiver = (expected[0], expected[1]) if clutch == 1 else (expected[1], expected[0])
    assert receiver - donor == pytest.approx((p.ratios.k1 + p.ratios.k2) * t_c)


def test_lock_imposes_eq33() -> None:
    """Mode 2B, C1 locked on split μ: ω_dL = ω_oR (eq. 4) so the right motor runs at λ ω_mL (eq. 33)."""
    p = plant("scenario1_split_mu")
    rec = run(p, 0.4, constant((21.0, 21.0, 0.0, 0.0, True, False, 0.0)),
              ("clutch_locked_c1", "clutch_slip_speed_c1", "motor_speed_left", "motor_speed_right"))  # fmt: skip
    late = rec["time"] > 0.1
    assert rec["clutch_locked_c1"][late].all()
    assert np.abs(rec["clutch_slip_speed_c1"][late]).max() < 0.05  # rad/s, against motor speeds ≈ 100–400
    ratio = rec["motor_speed_right"][late] / rec["motor_speed_left"][late]
    assert ratio == pytest.approx(p.ratios.lam, rel=1e-3)


def test_lock_breaks_away_at_its_capacity() -> None:
    """A locked C1 rolling on uniform μ forces ω_wR = λ ω_wL against both tires: above T_c,max(lock) it breaks away.

    The tires then ask ≈ 40 N·m of the clutch; with capacities cut to 30 N·m it breaks away and slides
    at the saturated eq. 46.
    """
    cut = {"axle.clutch.capacity_lock": 30.0, "axle.clutch.capacity_slip": 30.0}
    p = Plant(*params(overrides={"scenario.mu": [1.6, 1.6, 1.6, 1.6], "scenario.initial_speed": 10.0, **cut}))
    rec = run(p, 1.0, constant((10.0, 10.0, 0.0, 0.0, True, False, 0.0)),
              ("clutch_locked_c1", "clutch_torque_c1", "clutch_slip_speed_c1", "clutch_slip_power_c1",
               "clutch_energy_c1"))  # fmt: skip
    cap = p.axle.clutch.capacity_lock
    assert np.abs(rec["clutch_torque_c1"]).max() <= cap * (1.0 + 1e-9)
    end = rec["time"] > 0.5
    assert not rec["clutch_locked_c1"][end].any()
    assert np.abs(rec["clutch_torque_c1"][end]) == pytest.approx(p.axle.clutch.capacity_slip)  # eq. 46 saturated
    # eq. 48 over each step, the rate of the slip energy: |T_c| times the slip's mean (≈ its ends' mean)
    slip = np.abs(rec["clutch_slip_speed_c1"])
    mean_power = np.abs(rec["clutch_torque_c1"][1:]) * 0.5 * (slip[:-1] + slip[1:])
    assert rec["clutch_slip_power_c1"][1:][end[1:]] == pytest.approx(mean_power[end[1:]], rel=1e-6)
    energy = np.diff(rec["clutch_energy_c1"])
    assert rec["clutch_slip_power_c1"][1:] * p.dt == pytest.approx(energy, rel=1e-9, abs=1e-12)
    assert np.all(np.diff(rec["clutch_energy_c1"]) >= 0.0) and rec["clutch_energy_c1"][-1] > 0.0


def test_stiction_then_stribeck_sliding() -> None:
    """A stuck clutch holds up to K_c μ_s F_N, then slides with K_c μ_eq(Δω) F_N (μ_s > μ_k: stick–slip)."""
    f_n = 500.0  # K_c μ_s F_N = 40 N·m, K_c μ_k F_N = 30 N·m: below what the scrubbing tires ask of a lock
    p = plant(scenario__mu=[1.6, 1.6, 1.6, 1.6], scenario__initial_speed=0.0)
    c = p.axle.clutch
    rest = run(p, 0.3, constant((0.0, 0.0, f_n, 0.0, False, False, 0.0)), ("clutch_locked_c1",))
    assert rest["clutch_locked_c1"][-1] == 1.0  # at rest, members at the same speed: it sticks
    rec = run(p, 1.0, constant((15.0, 15.0, f_n, 0.0, False, False, 0.0)),
              ("clutch_locked_c1", "clutch_torque_c1", "clutch_slip_speed_c1", "clutch_normal_force_c1"))  # fmt: skip
    stuck = rec["clutch_locked_c1"] == 1.0
    static = c.torque_coefficient * c.mu_static * f_n
    assert np.abs(rec["clutch_torque_c1"][stuck]).max() == pytest.approx(static, rel=0.02)
    # sliding over a whole step (stuck neither before nor after it): eq. 46 at the step's mean slip
    # (the mean of its ends to second order) and the ball-ramp force's mean over the step (the lag's
    # exact mean from the force it started at)
    sliding = ~stuck[1:] & ~stuck[:-1]
    assert sliding[-100:].all()
    slip = 0.5 * (rec["clutch_slip_speed_c1"][:-1] + rec["clutch_slip_speed_c1"][1:])[sliding]
    mu = np.array([mu_eq(w, c.mu_static, c.mu_kinetic, c.stribeck_speed, c.stribeck_exponent) for w in slip])
    torque = np.abs(rec["clutch_torque_c1"][1:][sliding])
    start = rec["clutch_normal_force_c1"][:-1][sliding]
    f_mean = f_n + (start - f_n) * lag_mean(c.actuator_time_constant, p.dt)
    assert torque == pytest.approx(c.torque_coefficient * mu * f_mean, rel=1.5e-2)  # at the start slip: 4 %
    assert torque[-1] == pytest.approx(c.torque_coefficient * c.mu_kinetic * f_n)
    assert np.abs(rec["clutch_torque_c1"][-1]) < static  # sliding friction below the break-away torque


def test_dual_lock_holds_the_car_on_a_grade() -> None:
    """Mode 3 (both clutches locked, DOF 0, eq. 5) is a parking hold: no motion; open clutches roll back."""
    hold = plant(scenario__grade=0.15, scenario__initial_speed=0.0)
    rec = run(hold, 3.0, constant((0.0, 0.0, 0.0, 0.0, True, True, 0.0)), ("vx", "motor_speed_left"))
    assert np.abs(rec["vx"][-1000:]).max() < 0.01
    assert np.abs(rec["motor_speed_left"][-1000:]).max() < 0.5
    free = plant(scenario__grade=0.15, scenario__initial_speed=0.0)
    rolled = run(free, 3.0, constant((0.0, 0.0, 0.0, 0.0, False, False, 0.0)), ("vx",))
    assert rolled["vx"][-1] < -2.0


def test_actuator_eq44_eq45() -> None:
    """The ball ramp waits T_d, then follows τ_a Ḟ_N + F_N = sat(F_N*, 0, F_N,max) (eqs. 44–45)."""
    p = plant(**DYNO)
    c = p.axle.clutch
    rec = run(p, 0.2, constant((0.0, 0.0, 2.0 * c.normal_force_max, 0.0, False, False, 0.0)),
              ("clutch_normal_force_c1",))  # fmt: skip
    t, f = rec["time"], rec["clutch_normal_force_c1"]
    assert (f[t <= c.actuator_delay + 1e-9] == 0.0).all()
    after = t > c.actuator_delay + 1e-9
    expected = c.normal_force_max * (1.0 - np.exp(-(t[after] - c.actuator_delay) / c.actuator_time_constant))
    assert f[after] == pytest.approx(expected, rel=1e-9)
