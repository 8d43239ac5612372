"""Vertical and roll balance: the normal loads carry the weight, the downforce and the moments exactly.

ΣF_z = m g cos θ + F_L in every step, and the roll moment Σ y_i F_z,i = −h ΣF_y to round-off, wheel
lift included: an axle whose inner wheel lifts hands the rest of its share of the lateral transfer
to the other axle (until both inner wheels are off the ground: the car rolls over). The pitch
moment Σ x_i F_z,i = −h ΣF_x + F_L (a·f_aero − b·(1 − f_aero)) holds while no whole axle lifts.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

from eaxle_plant import kernel
from eaxle_plant.layout import P, X
from eaxle_plant.vehicle import GRAVITY

from .helpers import constant, plant, run

BASE = plant()
V = BASE.sim.vehicle


def parameters(grade: float) -> NDArray[np.float64]:
    p: NDArray[np.float64] = BASE.p.copy()
    p[P.gravity_z] = V.mass * GRAVITY * math.cos(grade)
    return p


def positions() -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(x_i, y_i) of the wheels from the CG, wheel order fl, fr, rl, rr (y positive left)."""
    xs = np.array([V.a, V.a, -V.b, -V.b])
    ys = np.array([V.track_front, -V.track_front, V.track_rear, -V.track_rear]) / 2.0
    return xs, ys


def balances(p: NDArray[np.float64], vx: float, fx_sum: float, fy_sum: float) -> tuple[float, float, float, float]:
    """(ΣF_z − (m g cos θ + F_L), roll residual, pitch residual, smallest load) of kernel.loads."""
    fz = np.array(kernel.loads(p, vx, fx_sum, fy_sum))
    xs, ys = positions()
    lift = p[P.lift] * vx * vx
    roll = float(ys @ fz) + V.cg_height * fy_sum
    f_aero = V.aero_front_fraction
    pitch = float(xs @ fz) + V.cg_height * fx_sum - lift * (V.a * f_aero - V.b * (1.0 - f_aero))
    return float(fz.sum() - (p[P.gravity_z] + lift)), roll, pitch, float(fz.min())


def roll_capacity(p: NDArray[np.float64], vx: float, fx_sum: float) -> float:
    """The largest roll moment the axles carry: both inner wheels at zero."""
    fz = kernel.loads(p, vx, fx_sum, 0.0)
    return (fz[0] + fz[1]) * V.track_front / 2.0 + (fz[2] + fz[3]) * V.track_rear / 2.0


@settings(max_examples=400)
@given(
    a_y=st.floats(-2.5, 2.5),
    a_x=st.floats(-1.5, 1.5),
    grade=st.floats(-0.4, 0.4),
    speed=st.floats(0.0, 40.0),
)
def test_loads_carry_weight_downforce_and_roll_moment(a_y: float, a_x: float, grade: float, speed: float) -> None:
    """Over lateral and longitudinal acceleration, grade and speed, wheel lift included."""
    p = parameters(grade)
    weight = V.mass * GRAVITY
    fx_sum, fy_sum = a_x * weight, a_y * weight
    vertical, roll, pitch, smallest = balances(p, speed, fx_sum, fy_sum)
    scale = weight + p[P.lift] * speed**2
    assert smallest >= 0.0
    assert abs(vertical) <= 1e-12 * scale
    front = kernel.loads(p, speed, fx_sum, 0.0)
    if abs(V.cg_height * fy_sum) <= roll_capacity(p, speed, fx_sum):
        assert abs(roll) <= 1e-12 * scale
    else:  # rolling over: both inner wheels are off the ground, the rest of the moment is not carried
        fz = kernel.loads(p, speed, fx_sum, fy_sum)
        assert min(fz[0], fz[1]) <= 1e-12 * scale and min(fz[2], fz[3]) <= 1e-12 * scale
    if 0.0 < front[0] + front[1] < scale:  # no whole axle lifted
        assert abs(pitch) <= 1e-12 * scale


def test_a_lifted_front_hands_its_transfer_to_the_rear() -> None:
    """At the front's lift the rear takes the rest: the moment is carried, no load appears from nothing."""
    p = parameters(0.34)
    speed = 80.0 / 3.6
    forces = np.linspace(0.0, 2.5, 2001) * V.mass * GRAVITY
    fy_lift = next(f for f in forces if kernel.loads(p, speed, 0.0, f)[0] == 0.0)
    fz = kernel.loads(p, speed, 0.0, 1.1 * fy_lift)
    assert fz[0] == 0.0 and fz[2] > 0.0
    vertical, roll, _, _ = balances(p, speed, 0.0, 1.1 * fy_lift)
    assert abs(vertical) < 1e-9 and abs(roll) < 1e-9
    # the split by roll stiffness alone would have taken the moment's front share from the front
    naive_rear = (1 - V.roll_stiffness_front) * V.cg_height * 1.1 * fy_lift / V.track_rear
    assert fz[3] - fz[2] > 2.0 * naive_rear


def test_every_step_of_a_run_with_wheel_lift_balances() -> None:
    """On the Scenario II grade at 80 km/h in a hard turn the inner front wheel lifts; every step's loads
    are kernel.loads of the last forces, and ΣF_z and the roll moment close."""
    speed = 80.0 / 3.6
    p = plant("scenario2_80kmh_5deg", scenario__mu=[2.2] * 4, scenario__initial_speed=speed)
    t_m = 0.45 * p.axle.motor.t_max
    lifted = 0
    for _ in range(2500):
        vx, fxs, fys = p.x[X.vx], p.x[X.force_x_sum], p.x[X.force_y_sum]
        p.step(t_m, t_m, 0.0, 0.0, False, False, math.radians(8.0))
        fz = [p.read(f"normal_load_{w}") for w in ("fl", "fr", "rl", "rr")]
        assert fz == list(kernel.loads(p.p, vx, fxs, fys))
        vertical, roll, _, _ = balances(p.p, vx, fxs, fys)
        assert abs(vertical) <= 1e-12 * sum(fz) and abs(roll) <= 1e-12 * sum(fz)
        lifted += fz[0] == 0.0
    assert lifted > 500  # the case is exercised


@pytest.mark.parametrize("sensitivity", [0.0, -0.2])
def test_friction_follows_the_load(sensitivity: float) -> None:
    """μ(F_z) = μ (1 + p_D (F_z − F_z0)/F_z0); a spinning rear tire peaks at exactly μ(F_z)·F_z."""
    q = plant(scenario__mu=[1.0] * 4, scenario__initial_speed=0.0, tire__friction_load_sensitivity=sensitivity)
    fz0 = q.sim.tire.nominal_load
    mu = [kernel._load_friction(q.p, 1.0, f) for f in (0.5 * fz0, fz0, 2.0 * fz0)]
    assert mu == pytest.approx([1.0 - 0.5 * sensitivity, 1.0, 1.0 + sensitivity], rel=1e-12)
    t_max = q.axle.motor.t_max
    rec = run(q, 0.3, constant((t_max, t_max, 0.0, 0.0, False, False, 0.0)), ("fx_rl", "normal_load_rl"))
    used = np.abs(rec["fx_rl"]) / np.array([kernel._load_friction(q.p, 1.0, f) * f for f in rec["normal_load_rl"]])
    assert used.max() <= 1.0 + 1e-9 and used.max() > 0.99  # through the Magic Formula's peak D = μ(F_z) F_z
