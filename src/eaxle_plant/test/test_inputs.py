"""Driver, scenario profiles, parameter validation and the command hold."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.typing import NDArray

from eaxle_model.modes import Mode
from eaxle_params.schema import ParameterError
from eaxle_plant import driver as driver_model
from eaxle_plant import simparams
from eaxle_plant.commands import SAFE, CommandHold
from eaxle_plant.driver import Driver
from eaxle_plant.plant import Plant
from eaxle_plant.scenario import ScenarioParams, stop_reason
from eaxle_plant.vehicle import road_load
from eaxle_runtime.messages import AxleCommand

from .helpers import params, run


def scenario(**overrides: object) -> ScenarioParams:
    return params(None, {f"scenario.{k}": v for k, v in overrides.items()})[1].scenario


def profile(**overrides: object) -> NDArray[np.float64]:
    """The compiled driver's parameter vector of a scenario with ``overrides``."""
    sim = params(None, {f"scenario.{k}": v for k, v in overrides.items()})[1]
    return driver_model.parameters(sim.driver, sim.scenario)


def test_steering_profiles() -> None:
    step = profile(steer_kind="step", steer_amplitude=0.1, steer_start=2.0, steer_ratio=2.0)
    angle = driver_model.steer_angle
    assert angle(step, 1.999) == 0.0 and angle(step, 2.0) == 0.05 and angle(step, 9.0) == 0.05
    ramp = profile(steer_kind="ramp", steer_amplitude=0.1, steer_start=1.0, steer_ramp_time=0.5)
    assert angle(ramp, 1.25) == pytest.approx(0.05) and angle(ramp, 3.0) == pytest.approx(0.1)
    sine = profile(steer_kind="sine", steer_amplitude=0.1, steer_start=1.0, steer_frequency=0.5)
    assert angle(sine, 1.5) == pytest.approx(0.1) and angle(sine, 2.0) == pytest.approx(0.0, abs=1e-12)
    assert angle(sine, 1.3) == 0.1 * math.sin(2.0 * math.pi * 0.5 * 0.3)  # the libm sine, bit for bit


@given(st.floats(-1.0, 12.0))
def test_torque_profile_interpolates_and_holds(t: float) -> None:
    p = profile(driver="torque_profile", torque_times=[0.0, 2.0, 8.0, 10.0], torque_values=[40.0, 100.0, 100.0, 0.0])
    value = driver_model.profile_torque(p, t)
    if t <= 0.0:
        assert value == 40.0
    elif t <= 2.0:
        assert value == pytest.approx(40.0 + 30.0 * t)
    elif t <= 8.0:
        assert value == 100.0
    elif t <= 10.0:
        assert value == pytest.approx(100.0 - 50.0 * (t - 8.0))
    else:
        assert value == 0.0


def test_stop_conditions() -> None:
    s = scenario(duration=2.0, stop_speed=3.0)
    assert stop_reason(s, 1.0, 2.9) is None
    assert "v_x reached 3" in str(stop_reason(s, 1.0, 3.0))
    assert "duration 2 s" in str(stop_reason(s, 2.0, 0.0))
    assert stop_reason(scenario(duration=2.0, stop_speed=0.0), 1.0, 50.0) is None


@pytest.mark.parametrize(
    ("key", "value", "fragment"),
    [
        ("mu", [1.0, 1.0, 1.0], "needs 4 values"),
        ("patch_end", [1.0, 2.0], "parallel arrays"),
        ("torque_times", [0.0, 2.0, 1.0], "must not decrease"),
        ("torque_values", [0.0, 1.0], "torque_times and torque_values must be parallel"),
        ("eval_end", 1.0, "before eval_start"),
        ("steer_kind", "zigzag", "is not one of"),
        ("grade", 1, "write 1.0"),
    ],
)
def test_bad_scenarios_are_refused(key: str, value: object, fragment: str) -> None:
    valid = {"scenario.torque_values": [0.0, 1.0, 2.0], "scenario.torque_times": [0.0, 1.0, 2.0]}
    with pytest.raises(ParameterError, match=fragment):
        params(None, {**valid, f"scenario.{key}": value, "scenario.eval_start": 2.0})


def test_bad_file_names_its_key(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("sim:\n  ros__parameters:\n    driveline:\n      shaft_stiffness: -3.0\n", encoding="utf-8")
    with pytest.raises(ParameterError, match=rf"{path}: driveline.shaft_stiffness = -3.0 is outside"):
        simparams.load([path])


def test_pi_starts_trimmed_and_holds_speed_uphill() -> None:
    """The PI's integrator starts at the road load, so a run begins in steady state (no launch dip)."""
    axle, sim = params("scenario2_80kmh_5deg", {"scenario.steer_kind": "none"})
    p = Plant(axle, sim)
    s = sim.scenario
    driver = Driver(sim.driver, s, sim.vehicle)
    first = driver.update(0.0, s.initial_speed, p.dt)
    assert first.torque_request == pytest.approx(
        sim.vehicle.wheel_radius * road_load(sim.vehicle, s.target_speed, s.grade)
    )

    def control(q: Plant) -> tuple[float, float, float, float, bool, bool, float]:
        out = driver.update(q.time, q.vx, q.dt)
        return (out.torque_request / (2 * q.ratios.i_w),) * 2 + (0.0, 0.0, False, False, out.steer_angle)

    rec = run(p, 5.0, control, ("vx",))
    assert abs(rec["vx"] - s.target_speed).max() < 0.1  # only the 5 ms inverter lag of the first steps


def test_pi_anti_windup() -> None:
    """Saturated at full pedal the integrator does not wind up: the request drops once the error reverses."""
    _, sim = params("scenario2_80kmh_5deg")
    driver = Driver(sim.driver, sim.scenario, sim.vehicle)
    v_t = sim.scenario.target_speed
    for k in range(2000):
        assert driver.update(k * 1e-3, v_t - 5.0, 1e-3).torque_request == sim.driver.torque_max
    below = driver.update(2.0, v_t + 0.01, 1e-3).torque_request
    assert below < sim.driver.torque_max - sim.driver.speed_kp * 0.01 + 1e-9


def test_command_hold() -> None:
    hold = CommandHold(timeout_ns=50_000_000)
    command = AxleCommand(motor_torque_left=10.0, motor_torque_right=12.0, clutch_normal_force_c1=100.0,
                          clutch_lock_c2=True)  # fmt: skip
    assert (SAFE.motor_torque_left, SAFE.clutch_normal_force_c1, SAFE.clutch_lock_c1) == (0.0, 0.0, False)
    assert hold.inputs(0) == (SAFE, True)  # nothing arrived yet
    hold.command(1_000_000, command)
    assert hold.inputs(51_000_000) == (command, False)
    assert hold.inputs(51_000_001) == (SAFE, True)  # timed out
    hold.command(60_000_000, command)
    hold.mode(Mode.SAFE)
    assert hold.inputs(61_000_000) == (SAFE, True)  # the supervisor's fault reaction
    hold.mode(Mode.MODE_2A)
    assert hold.inputs(61_000_000) == (command, False)


def test_patches_follow_each_wheel() -> None:
    """A low-μ patch under the right track: the front-right wheel meets it a wheelbase before the rear-right."""
    axle, sim = params(None, {"scenario.initial_speed": 10.0, "scenario.patch_start": [20.0],
                              "scenario.patch_end": [25.0], "scenario.patch_mu_left": [1.2],
                              "scenario.patch_mu_right": [0.2]})  # fmt: skip
    p = Plant(axle, sim)
    rec = run(p, 3.5, lambda q: (2.0, 2.0, 0.0, 0.0, False, False, 0.0), ("distance", "mu_fr", "mu_rr", "mu_fl"))
    v = sim.vehicle
    on_fr = (rec["distance"] + v.a >= 20.0) & (rec["distance"] + v.a < 25.0)
    on_rr = (rec["distance"] - v.b >= 20.0) & (rec["distance"] - v.b < 25.0)
    # the kernel looks μ up at the start of each step, from the distance before it
    assert (rec["mu_fr"][1:] == 0.2) == pytest.approx(on_fr[:-1])
    assert (rec["mu_rr"][1:] == 0.2) == pytest.approx(on_rr[:-1])
    assert (rec["mu_fl"] == 1.2).all() and on_rr.any() and math.isclose(rec["mu_rr"].max(), 1.2)
