"""The driver model: steering profile plus a PI speed controller or a torque-request profile.

Its outputs are the fields of DriverInput: the front road-wheel angle and the total
rear wheel-torque request T_Σ. The PI is the same for every mode (paper §5.2: "PI speed control,
same controller for all modes"); it starts trimmed at the road load of the target speed, so a run
begins in steady state instead of with a launch transient.

The arithmetic is compiled (numba, strict IEEE) over one float64 parameter vector
(:func:`parameters`), as the plant's kernel is: the ``sim`` node calls it once per 1 kHz step.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from eaxle_params.schema import schema, spec
from eaxle_plant.jitcache import machine_code, stamp, stamped_njit, vector
from eaxle_plant.scenario import DRIVERS, STEER_KINDS, ScenarioParams
from eaxle_plant.vehicle import VehicleParams, road_load

_compiled = stamped_njit(stamp((), (repr(STEER_KINDS), repr(DRIVERS))))  # the codes frozen below

#: Indices of the parameter vector (:func:`parameters`); the torque profile follows: times[n], values[n].
STEER_KIND, STEER_AMPLITUDE, STEER_START, STEER_RAMP_TIME, STEER_FREQUENCY, STEER_RATIO = range(6)
PROFILE, TARGET_SPEED, SPEED_KP, SPEED_KI, TORQUE_MAX, PARK_REQUEST, N_PROFILE = range(6, 13)
N_PARAMS = 13
_NONE, _STEP, _RAMP = (float(STEER_KINDS.index(k)) for k in ("none", "step", "ramp"))
_TORQUE_PROFILE = float(DRIVERS.index("torque_profile"))


@schema
class DriverParams:
    """Gains and limit of the speed controller (shared by every mode and scenario)."""

    speed_kp: float = spec("N·m/(m/s)", "proportional gain, T_Σ per speed error", 0.0, 1.0e5)
    speed_ki: float = spec("N·m/m", "integral gain, T_Σ per integrated speed error", 0.0, 1.0e6)
    torque_max: float = spec("N·m", "largest T_Σ request (full pedal)", 0.0, 1.0e4)


class DriverOutput(NamedTuple):
    """One DriverInput's values after the header, in message order."""

    steer_angle: float  # δ_f, rad
    torque_request: float  # T_Σ demand at the rear wheels, N·m
    target_speed: float  # m/s (0 with a torque profile)
    park_request: bool  # the scenario's parking-hold request


def parameters(params: DriverParams, s: ScenarioParams) -> NDArray[np.float64]:
    """The compiled driver's parameter vector: the scenario's profiles and the PI's gains."""
    head = vector(
        {
            STEER_KIND: STEER_KINDS.index(s.steer_kind), STEER_AMPLITUDE: s.steer_amplitude,
            STEER_START: s.steer_start, STEER_RAMP_TIME: s.steer_ramp_time, STEER_FREQUENCY: s.steer_frequency,
            STEER_RATIO: s.steer_ratio, PROFILE: DRIVERS.index(s.driver), TARGET_SPEED: s.target_speed,
            SPEED_KP: params.speed_kp, SPEED_KI: params.speed_ki, TORQUE_MAX: params.torque_max,
            PARK_REQUEST: float(s.park_request), N_PROFILE: len(s.torque_times),
        },
        N_PARAMS,
    )  # fmt: skip
    return np.concatenate([head, np.asarray(s.torque_times, dtype=np.float64), s.torque_values])


@_compiled
def steer_angle(p: NDArray[np.float64], t: float) -> float:
    """Front road-wheel angle δ_f(t) of the steering profile, rad (positive to the left)."""
    kind = p[STEER_KIND]
    if kind == _NONE or t < p[STEER_START]:
        return 0.0
    elapsed = t - p[STEER_START]
    if kind == _STEP:
        angle = p[STEER_AMPLITUDE]
    elif kind == _RAMP:
        angle = p[STEER_AMPLITUDE] * min(elapsed / p[STEER_RAMP_TIME], 1.0)
    else:
        angle = p[STEER_AMPLITUDE] * math.sin(2.0 * math.pi * p[STEER_FREQUENCY] * elapsed)
    return angle / p[STEER_RATIO]  # type: ignore[no-any-return]


@_compiled
def profile_torque(p: NDArray[np.float64], t: float) -> float:
    """T_Σ request of the torque profile at t: linear between breakpoints, held outside, N·m."""
    n = int(p[N_PROFILE])
    times, values = p[N_PARAMS : N_PARAMS + n], p[N_PARAMS + n : N_PARAMS + 2 * n]
    k = np.searchsorted(times, t, side="right")
    if k == 0:
        return values[0]  # type: ignore[no-any-return]
    if k == n:
        return values[n - 1]  # type: ignore[no-any-return]
    t0, t1 = times[k - 1], times[k]
    return values[k - 1] + (values[k] - values[k - 1]) * (t - t0) / (t1 - t0)  # type: ignore[no-any-return]


@_compiled
def request(
    p: NDArray[np.float64], integral: NDArray[np.float64], t: float, vx: float, dt: float
) -> tuple[float, float, float, bool]:
    """DriverInput's values at time t for measured speed vx; ``integral[0]`` is the PI's, dt the time since the last."""
    steer = steer_angle(p, t)
    park = p[PARK_REQUEST] != 0.0
    if p[PROFILE] == _TORQUE_PROFILE:
        return steer, profile_torque(p, t), 0.0, park
    kp, torque_max = p[SPEED_KP], p[TORQUE_MAX]
    error = p[TARGET_SPEED] - vx
    raw = integral[0] + kp * error
    # conditional integration (anti-windup): no integration deeper into a saturation
    if (raw < torque_max or error < 0.0) and (raw > 0.0 or error > 0.0):
        integral[0] = min(max(integral[0] + p[SPEED_KI] * error * dt, 0.0), torque_max)
    return steer, min(max(integral[0] + kp * error, 0.0), torque_max), p[TARGET_SPEED], park


class Driver:
    """DriverInput of one scenario over time."""

    def __init__(self, params: DriverParams, scenario: ScenarioParams, vehicle: VehicleParams) -> None:
        self.params = params
        self.scenario = scenario
        self.p = parameters(params, scenario)
        trim = vehicle.wheel_radius * road_load(vehicle, scenario.target_speed, scenario.grade)
        self.integral = np.array([min(max(trim, 0.0), params.torque_max)])
        self._request = machine_code(request, (self.p, self.integral.copy(), 0.0, 0.0, 0.0))  # compiled now

    def values(self, t: float, vx: float, dt: float) -> tuple[float, float, float, bool]:
        """The request at time t for measured speed vx, in DriverOutput's order; dt is the time since the last."""
        return self._request(self.p, self.integral, t, vx, dt)

    def update(self, t: float, vx: float, dt: float) -> DriverOutput:
        """:meth:`values` as a DriverOutput."""
        return DriverOutput(*self.values(t, vx, dt))
