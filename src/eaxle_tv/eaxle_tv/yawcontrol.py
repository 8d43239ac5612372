"""Yaw-rate reference and the PI torque-vectoring controller, identical in every mode (paper §5.2).

Reference: the linear 2DOF model's steady-state yaw rate v_x δ/(L + K_us v_x²)
(:meth:`eaxle_tv.vehicle.VehicleModel.steady_yaw_rate`), through a first-order lag τ_r, then
saturated at η·a_y,max/v_x so that it stays achievable (a 5° road-wheel step at 80 km/h would ask a
neutral car for ≈1.27 rad/s, ≈2.9 g). a_y,max is the grip the car has
(:meth:`eaxle_tv.vehicle.VehicleModel.max_lateral_acceleration`): the friction circle of the
whole car, √((μ g_n)² − a_d²), with the normal load g_n = g·cos θ + C_L A ρ v_x²/(2m) on the road
grade θ the controller is given and the drive's share a_d = T_Σ/(R_w m) of it, T_Σ the wheel torque
the allocation realized, low-passed with ``drive_time``.

Controller: a PI on the yaw-rate error gives a rear yaw moment M_z; ΔT_w* follows from the
convention of eq. 55 (:func:`eaxle_model.statics.rear_yaw_moment`: a positive M_z, a left turn,
needs ΔT_w < 0), with amplitude and rate limits. Anti-windup by conditional integration: the
integrator stops whenever something holds the output back and integrating would push further:
the request's own amplitude and rate limits, and the axle, when the last request lay beyond what
it could realize (``realized`` fell short of it; e.g. on the Mode 2A boundary of eq. 30; in Mode 1
the step passes what 2A could give, :class:`eaxle_tv.step.ControlStep`). The request exceeds the
Mode 1 boundary whenever the car needs more than Mode 1 gives, which is what the supervisor reads;
it stops growing where no mode can follow it.
The integrator alone never exceeds the amplitude limit. Below ``min_speed`` the controller rests: the request
goes to zero at the rate limit and the integrator is cleared.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from eaxle_params.schema import schema, spec
from eaxle_plant.jitcache import stamp, stamped_njit, vector
from eaxle_tv import clip as clip_module
from eaxle_tv import vehicle as vehicle_module
from eaxle_tv.vehicle import VehicleModel

#: The modules whose functions are compiled in here.
COMPILED_IN = (clip_module, vehicle_module)
_compiled = stamped_njit(stamp(COMPILED_IN, ()))
clip = _compiled(clip_module.clip)
bicycle_yaw_rate = _compiled(vehicle_module.bicycle_yaw_rate)
normal_load = _compiled(vehicle_module.normal_load)
friction_circle = _compiled(vehicle_module.friction_circle)

#: Indices of the parameter vector (:func:`parameters`).
KP, KI, LIMIT, RATE, MIN_SPEED, TAU_R, TAU_D, ETA, MU, GRADE = range(10)
WHEELBASE, UNDERSTEER, LIFT_AREA, AIR_DENSITY, MASS, GAIN, INTEGRAL_MAX, TOLERANCE, PER_TORQUE = range(10, 19)
N_PARAMS = 19


@schema
class ReferenceParams:
    """Yaw-rate reference generation."""

    time_constant: float = spec("s", "τ_r, first-order lag of the reference", 0.0, 2.0)
    adhesion_margin: float = spec(
        "1", "η, fraction of the adhesion limit μ(g + aero)/v_x the reference may ask", 0.1, 1.0
    )
    road_mu: float = spec("1", "μ the reference assumes (the paper's high-adhesion road: 1.6)", 0.05, 3.0)
    road_grade: float = spec("rad", "θ, the road grade the normal load assumes (g·cos θ), positive uphill", -0.6, 0.6)
    drive_time: float = spec("s", "low-pass time constant of the drive force a_d in the friction circle", 0.0, 10.0)


@schema
class YawControlParams:
    """PI gains and the limits of the ΔT_w request (the same in every mode, paper §5.2)."""

    kp: float = spec("N·m/(rad/s)", "proportional gain, rear yaw moment per yaw-rate error", 0.0, 1.0e6)
    ki: float = spec("N·m/rad", "integral gain, rear yaw moment per integrated yaw-rate error", 0.0, 1.0e7)
    delta_tw_limit: float = spec("N·m", "amplitude limit |ΔT_w*|", 0.0, 5000.0)
    delta_tw_rate: float = spec("N·m/s", "rate limit |dΔT_w*/dt|", 1.0, 1.0e6)
    min_speed: float = spec("m/s", "below this v_x the controller rests (no request, integrator cleared)", 0.0, 50.0)


class TvState(NamedTuple):
    """What the controller remembers between steps."""

    yaw_rate_lagged: float = 0.0  # reference after the lag, before saturation, rad/s
    integral: float = 0.0  # integrator, N·m of rear yaw moment
    delta_tw: float = 0.0  # last request, N·m
    drive: float = 0.0  # a_d, the drive's longitudinal tire force per unit mass, low-passed, m/s²


class TvOutput(NamedTuple):
    """One step's reference, error and request (the TvStatus fields)."""

    yaw_rate_ref: float  # after lag and saturation, rad/s
    yaw_rate_ref_linear: float  # after lag, before saturation, rad/s
    yaw_rate_error: float  # yaw_rate_ref − measured, rad/s
    delta_tw_request: float  # ΔT_w*, N·m


def parameters(vehicle: VehicleModel, reference: ReferenceParams, control: YawControlParams) -> NDArray[np.float64]:
    """The controller as the compiled step reads it."""
    gain = vehicle.delta_tw_per_yaw_moment  # ΔT_w per N·m of yaw moment (< 0)
    values = {
        KP: control.kp, KI: control.ki, LIMIT: control.delta_tw_limit, RATE: control.delta_tw_rate,
        MIN_SPEED: control.min_speed, TAU_R: reference.time_constant, TAU_D: reference.drive_time,
        ETA: reference.adhesion_margin, MU: reference.road_mu, GRADE: reference.road_grade,
        WHEELBASE: vehicle.wheelbase, UNDERSTEER: vehicle.understeer_gradient, LIFT_AREA: vehicle.lift_area,
        AIR_DENSITY: vehicle.air_density, MASS: vehicle.mass, GAIN: gain,
        INTEGRAL_MAX: control.delta_tw_limit / abs(gain), TOLERANCE: 1e-6 * max(control.delta_tw_limit, 1.0),
        PER_TORQUE: 1.0 / (vehicle.wheel_radius * vehicle.mass),
    }  # fmt: skip
    return vector(values, N_PARAMS)


@_compiled
def yaw_rate_limit(p: NDArray[np.float64], v_x: float, drive: float) -> float:
    """η·a_y,max/v_x with the drive using ``drive`` m/s² of the friction, the largest |r_ref| (∞ at rest)."""
    if v_x <= 0.0:
        return math.inf
    g_n = normal_load(v_x, p[GRADE], p[LIFT_AREA], p[AIR_DENSITY], p[MASS])
    eta: float = p[ETA]
    return eta * friction_circle(p[MU], g_n, drive) / v_x


@_compiled
def limit_request(p: NDArray[np.float64], raw: float, previous: float, step_max: float) -> float:
    """ΔT_w* within its amplitude limit, then within ``step_max`` of the last request."""
    limit = p[LIMIT]
    amplitude = clip(raw, -limit, limit)
    return clip(amplitude, previous - step_max, previous + step_max)


Step = tuple[float, float, float, float, float, float, float, float]


@_compiled
def step(
    p: NDArray[np.float64],
    r_lagged: float,
    integral_last: float,
    previous: float,
    drive_last: float,
    steer: float,
    v_x: float,
    yaw_rate: float,
    dt: float,
    realized: float,
    drive_torque: float,
) -> Step:
    """One controller step: the :class:`TvState` fields after it, then the :class:`TvOutput` fields
    (:meth:`YawController.step` states the arguments; the state comes in field by field)."""
    if not (math.isfinite(steer) and math.isfinite(v_x) and math.isfinite(yaw_rate) and dt > 0.0):
        return r_lagged, integral_last, previous, drive_last, r_lagged, r_lagged, 0.0, previous
    v = max(v_x, 0.0)
    alpha = 1.0 - math.exp(-dt / p[TAU_R]) if p[TAU_R] > 0.0 else 1.0
    r_lag = r_lagged + alpha * (bicycle_yaw_rate(v, steer, p[WHEELBASE], p[UNDERSTEER]) - r_lagged)
    a_d = abs(drive_torque) * p[PER_TORQUE] if math.isfinite(drive_torque) else drive_last
    beta = 1.0 - math.exp(-dt / p[TAU_D]) if p[TAU_D] > 0.0 else 1.0
    drive = drive_last + beta * (a_d - drive_last)
    cap = yaw_rate_limit(p, v, drive)
    r_ref = clip(r_lag, -cap, cap)
    error = r_ref - yaw_rate
    step_max = p[RATE] * dt
    if v < p[MIN_SPEED]:
        out = clip(0.0, previous - step_max, previous + step_max)
        return r_lag, 0.0, out, drive, r_ref, r_lag, error, out
    gain = p[GAIN]
    proportional = p[KP] * error
    integral = integral_last + p[KI] * error * dt
    integral = clip(integral, -p[INTEGRAL_MAX], p[INTEGRAL_MAX])
    raw = (proportional + integral) * gain
    out = limit_request(p, raw, previous, step_max)
    winding = (integral - integral_last) * gain  # the integrator's push on the request
    held = out != raw and (raw - out) * winding > 0.0
    short = abs(previous - realized) > p[TOLERANCE] and (previous - realized) * winding > 0.0
    if held or short:
        integral = integral_last  # a limit or the allocation holds the output: do not wind further
        raw = (proportional + integral) * gain
        out = limit_request(p, raw, previous, step_max)
    return r_lag, integral, out, drive, r_ref, r_lag, error, out


class YawController:
    """Reference + PI: ``step(state, steer, v_x, yaw_rate, dt) → (state, output)``, no side effects."""

    def __init__(self, vehicle: VehicleModel, reference: ReferenceParams, control: YawControlParams) -> None:
        self.vehicle = vehicle
        self.reference = reference
        self.control = control
        self.p = parameters(vehicle, reference, control)

    def yaw_rate_limit(self, v_x: float, drive: float = 0.0) -> float:
        """η·a_y,max/v_x with the drive using ``drive`` m/s² of the friction, the largest |r_ref| (∞ at rest)."""
        return float(yaw_rate_limit(self.p, v_x, drive))

    def step(
        self,
        state: TvState,
        steer: float,
        v_x: float,
        yaw_rate: float,
        dt: float,
        realized: float = math.nan,
        drive_torque: float = 0.0,
    ) -> tuple[TvState, TvOutput]:
        """Advance by ``dt`` with the road-wheel angle δ_f, speed v_x and measured yaw rate (REP 103).

        ``realized`` is the ΔT_w the allocation delivered for the last request (NaN: unknown), and
        ``drive_torque`` its T_Σ (N·m), the drive's use of the friction circle.
        """
        out = step(self.p, *state, steer, v_x, yaw_rate, dt, realized, drive_torque)
        return TvState._make(out[:4]), TvOutput._make(out[4:])
