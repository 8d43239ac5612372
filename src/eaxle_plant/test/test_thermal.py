"""Clutch heat: each pack's temperature follows C Ṫ = P_slip − hA (T − T_oil), and its heat balance closes.

Heat in (the clutch's slip energy, eq. 48) = heat stored C (T − T_0) + heat rejected to the oil,
to round-off over a run; the temperature under a constant power is the exponential approach to
T_oil + P/hA; the kernel's temperatures are the exact step of the slip power it reports.
"""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from eaxle_plant import thermal
from eaxle_plant.thermal import ClutchThermalParams

from .helpers import Command, constant, plant, run

SLIP_C1: Command = (12.0, 12.0, 500.0, 0.0, False, False, 0.0)  # 2A: C1 slipping
SLIP_BOTH: Command = (10.0, 10.0, 300.0, 300.0, False, False, 0.0)


@pytest.mark.parametrize("command", [SLIP_C1, SLIP_BOTH], ids=["c1_slips", "both_slip"])
def test_heat_in_equals_heat_stored_plus_heat_rejected(command: Command) -> None:
    p = plant(scenario__initial_speed=15.0, clutch_thermal__heat_capacity=120.0)
    rec = run(p, 5.0, constant(command), ("clutch_temperature_c1", "clutch_temperature_c2"))
    for clutch in (1, 2):
        heat = p.pack_heat(clutch)
        assert abs(heat.residual()) <= 1e-12 * max(heat.heat_in, 1.0)
        if command[1 + clutch] > 0.0:
            assert heat.heat_in > 5e3 and heat.stored > 0.1 * heat.heat_in and heat.rejected > 0.1 * heat.heat_in
    assert rec["clutch_temperature_c1"][-1] > p.sim.clutch_thermal.oil_temperature + 20.0
    if command[3] == 0.0:
        assert rec["clutch_temperature_c2"] == pytest.approx(p.sim.clutch_thermal.oil_temperature)  # open: no heat


def test_the_balance_detects_a_missing_term() -> None:
    """Not vacuous: without the rejected heat the balance misses by the heat the oil took."""
    p = plant(scenario__initial_speed=15.0)
    run(p, 3.0, constant(SLIP_C1), ())
    heat = p.pack_heat(1)
    assert abs(heat.heat_in - heat.stored) > 0.01 * heat.heat_in


def test_the_temperature_is_the_exact_step_of_the_reported_slip_power() -> None:
    p = plant(scenario__initial_speed=15.0)
    rec = run(p, 2.0, constant(SLIP_C1), ("clutch_temperature_c1", "clutch_slip_power_c1"))
    th = p.sim.clutch_thermal
    temperature = th.initial_temperature
    for power, reported in zip(rec["clutch_slip_power_c1"], rec["clutch_temperature_c1"], strict=True):
        temperature, _ = thermal.pack_step(temperature, power, th.oil_temperature, th.heat_transfer,
                                           th.heat_capacity, p.dt)  # fmt: skip
        assert reported == pytest.approx(temperature, rel=1e-13)
    slipping = rec["time"][1:] > 0.1  # past the ball ramp's dead time and lag
    assert np.all(np.diff(rec["clutch_temperature_c1"])[slipping] > 0.0)


@settings(max_examples=200)
@example(power=14656.0, capacity=1817.5, conductance=1.0, start=0.0, steps=1224)  # round-off at a hot T_∞
@given(
    power=st.floats(0.0, 2e4),
    capacity=st.floats(10.0, 2000.0),
    conductance=st.floats(1.0, 200.0),
    start=st.floats(-20.0, 250.0),
    steps=st.integers(1, 5000),
)
def test_constant_power_approaches_the_steady_temperature(
    power: float, capacity: float, conductance: float, start: float, steps: int
) -> None:
    """T(t) = T_∞ + (T_0 − T_∞) e^{−t/τ}, T_∞ = T_oil + P/hA; C ΔT + rejected = P t at every step.

    Each exact step rounds at the scale of |T_∞| (its result is T_∞ plus a contracted offset), so the
    round-off over n steps is bounded by ≈ 2 n ε (|T_∞| + |T_0|): a hot T_∞ of 1.5e4 °C (hA = 1 W/K)
    after 1224 steps is off by 1e-9 K."""
    p = ClutchThermalParams(heat_capacity=capacity, heat_transfer=conductance, oil_temperature=80.0,
                            initial_temperature=start)  # fmt: skip
    h = 1e-3
    temperature, rejected = start, 0.0
    for _ in range(steps):
        temperature, q = thermal.pack_step(temperature, power, p.oil_temperature, conductance, capacity, h)
        rejected += q
    steady = thermal.steady_temperature(p, power)
    expected = steady + (start - steady) * math.exp(-steps * h / p.time_constant)
    round_off = 2.0 * steps * sys.float_info.epsilon * (abs(steady) + abs(start))
    assert temperature == pytest.approx(expected, rel=1e-11, abs=1e-9 + round_off)
    heat = capacity * (temperature - start) + rejected
    assert heat == pytest.approx(power * steps * h, rel=1e-9, abs=1e-6 + capacity * round_off)


def test_time_to_a_temperature() -> None:
    p = ClutchThermalParams(heat_capacity=400.0, heat_transfer=25.0, oil_temperature=80.0, initial_temperature=80.0)
    t = thermal.time_to(p, 3200.0, 170.0)
    assert t == pytest.approx(-16.0 * math.log(1.0 - 90.0 / 128.0))
    assert thermal.time_to(p, 1000.0, 170.0) == math.inf  # settles at 120 °C
    temperature = p.initial_temperature
    for _ in range(round(t / 1e-3)):
        temperature, _ = thermal.pack_step(temperature, 3200.0, 80.0, 25.0, 400.0, 1e-3)
    assert temperature == pytest.approx(170.0, abs=0.01)
