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

from eaxle_params.schema import schema, spec
from eaxle_tv.clip import clip
from eaxle_tv.vehicle import VehicleModel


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


class YawController:
    """Reference + PI: ``step(state, steer, v_x, yaw_rate, dt) → (state, output)``, no side effects."""

    def __init__(self, vehicle: VehicleModel, reference: ReferenceParams, control: YawControlParams) -> None:
        self.vehicle = vehicle
        self.reference = reference
        self.control = control
        self._gain = vehicle.delta_tw_per_yaw_moment  # ΔT_w per N·m of yaw moment (< 0)
        self._integral_max = control.delta_tw_limit / abs(self._gain)
        self._tolerance = 1e-6 * max(control.delta_tw_limit, 1.0)  # N·m: "the allocation fell short"
        self._per_torque = 1.0 / (vehicle.wheel_radius * vehicle.mass)  # a_d per N·m of T_Σ

    def yaw_rate_limit(self, v_x: float, drive: float = 0.0) -> float:
        """η·a_y,max/v_x with the drive using ``drive`` m/s² of the friction, the largest |r_ref| (∞ at rest)."""
        if v_x <= 0.0:
            return math.inf
        p = self.reference
        return p.adhesion_margin * self.vehicle.max_lateral_acceleration(p.road_mu, v_x, p.road_grade, drive) / v_x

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
        if not (math.isfinite(steer) and math.isfinite(v_x) and math.isfinite(yaw_rate) and dt > 0.0):
            r_ref = state.yaw_rate_lagged
            return state, TvOutput(r_ref, r_ref, 0.0, state.delta_tw)
        p = self.control
        v = max(v_x, 0.0)
        ref = self.reference
        alpha = 1.0 - math.exp(-dt / ref.time_constant) if ref.time_constant > 0.0 else 1.0
        r_lag = state.yaw_rate_lagged + alpha * (self.vehicle.steady_yaw_rate(v, steer) - state.yaw_rate_lagged)
        a_d = abs(drive_torque) * self._per_torque if math.isfinite(drive_torque) else state.drive
        beta = 1.0 - math.exp(-dt / ref.drive_time) if ref.drive_time > 0.0 else 1.0
        drive = state.drive + beta * (a_d - state.drive)
        cap = self.yaw_rate_limit(v, drive)
        r_ref = clip(r_lag, -cap, cap)
        error = r_ref - yaw_rate
        step_max = p.delta_tw_rate * dt
        previous = state.delta_tw
        if v < p.min_speed:
            out = clip(0.0, previous - step_max, previous + step_max)
            return TvState(r_lag, 0.0, out, drive), TvOutput(r_ref, r_lag, error, out)
        gain = self._gain
        proportional = p.kp * error
        integral = state.integral + p.ki * error * dt
        integral = clip(integral, -self._integral_max, self._integral_max)
        raw = (proportional + integral) * gain
        out = self._limit(raw, previous, step_max)
        winding = (integral - state.integral) * gain  # the integrator's push on the request
        held = out != raw and (raw - out) * winding > 0.0
        short = abs(previous - realized) > self._tolerance and (previous - realized) * winding > 0.0
        if held or short:
            integral = state.integral  # a limit or the allocation holds the output: do not wind further
            raw = (proportional + integral) * gain
            out = self._limit(raw, previous, step_max)
        return TvState(r_lag, integral, out, drive), TvOutput(r_ref, r_lag, error, out)

    def _limit(self, raw: float, previous: float, step_max: float) -> float:
        limit = self.control.delta_tw_limit
        amplitude = clip(raw, -limit, limit)
        return clip(amplitude, previous - step_max, previous + step_max)
