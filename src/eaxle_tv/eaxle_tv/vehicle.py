"""The controller's model of the car: the linear 2DOF (bicycle) model and the rear yaw-moment lever.

Controller-side values, in the allocator's own YAML; they describe what the controller assumes,
not the plant. The reference's understeer gradient is the bicycle model's,
K_us = (m/L)·(b/C_f − a/C_r) (per-axle cornering stiffnesses, a and b the CG's distances to the
front and rear axles), so the cornering stiffnesses set the desired steady-state yaw gain
r/δ = v/(L + K_us v²).
"""

from __future__ import annotations

import functools
import math

from eaxle_model.statics import rear_yaw_moment
from eaxle_params.schema import ParameterError, schema, spec

#: Standard gravity, m/s².
G = 9.80665


def bicycle_yaw_rate(v_x: float, steer: float, wheelbase: float, understeer: float) -> float:
    """Steady-state yaw rate of the bicycle model, r = v_x δ/(L + K_us v_x²), rad/s."""
    return v_x * steer / (wheelbase + understeer * v_x * v_x)


def normal_load(v_x: float, grade: float, lift_area: float, air_density: float, mass: float) -> float:
    """g_n = g·cos θ + C_L A ρ v²/(2m): the car's normal load per unit mass on the grade θ, m/s²."""
    return G * math.cos(grade) + lift_area * air_density * v_x * v_x / (2.0 * mass)


def friction_circle(mu: float, g_n: float, drive: float) -> float:
    """√((μ g_n)² − a_d²), m/s²: the lateral acceleration left when the drive uses a_d (0 when it uses all)."""
    total = mu * g_n
    return math.sqrt(max(total * total - drive * drive, 0.0))


@schema
class VehicleModel:
    """Mass, geometry and linear tire stiffness of the controller's bicycle model."""

    mass: float = spec("kg", "vehicle mass with driver", 50.0, 5000.0)
    wheelbase: float = spec("m", "L, front to rear axle", 0.5, 5.0)
    cg_to_front: float = spec("m", "a, CG to front axle (b = L − a)", 0.05, 4.95)
    cg_height: float = spec("m", "h, CG height above the ground (longitudinal load transfer)", 0.05, 3.0)
    track_rear: float = spec("m", "t_r, rear track width (eq. 55)", 0.3, 3.0)
    wheel_radius: float = spec("m", "R_w, effective rear tire radius (eq. 55)", 0.05, 1.0)
    cornering_stiffness_front: float = spec("N/rad", "C_f, front axle (both tires)", 1.0e3, 1.0e6)
    cornering_stiffness_rear: float = spec("N/rad", "C_r, rear axle (both tires)", 1.0e3, 1.0e6)
    lift_area: float = spec("m²", "C_L·A, downforce coefficient × area (0: no aero load)", 0.0, 20.0)
    air_density: float = spec("kg/m³", "ρ, air density", 0.5, 1.5)

    def __post_init__(self) -> None:
        if not self.cg_to_front < self.wheelbase:
            raise ParameterError(
                f"vehicle.cg_to_front = {self.cg_to_front} must be shorter than vehicle.wheelbase = {self.wheelbase}"
            )
        if self.understeer_gradient < 0.0:
            raise ParameterError(
                f"vehicle: the bicycle model oversteers (K_us = {self.understeer_gradient:.3g} rad/(m/s²) < 0) and "
                "has a critical speed; a yaw-rate reference needs C_r ≥ C_f·a/b "
                f"= {self.cornering_stiffness_front * self.cg_to_front / self.cg_to_rear:.0f} N/rad"
            )

    @property
    def cg_to_rear(self) -> float:
        """b = L − a, m."""
        return self.wheelbase - self.cg_to_front

    @functools.cached_property
    def understeer_gradient(self) -> float:
        """K_us = (m/L)(b/C_f − a/C_r), rad per m/s² of lateral acceleration (computed once)."""
        m, big_l = self.mass, self.wheelbase
        return (m / big_l) * (
            self.cg_to_rear / self.cornering_stiffness_front - self.cg_to_front / self.cornering_stiffness_rear
        )

    def steady_yaw_rate(self, v_x: float, steer: float) -> float:
        """Steady-state yaw rate of the bicycle model, r = v_x δ/(L + K_us v_x²), rad/s."""
        return bicycle_yaw_rate(v_x, steer, self.wheelbase, self.understeer_gradient)

    def normal_acceleration(self, v_x: float, grade: float = 0.0) -> float:
        """g_n = g·cos θ + C_L A ρ v²/(2m): the car's normal load per unit mass on the grade θ, m/s²."""
        return normal_load(v_x, grade, self.lift_area, self.air_density, self.mass)

    def max_lateral_acceleration(self, mu: float, v_x: float, grade: float = 0.0, drive: float = 0.0) -> float:
        """The friction circle of the whole car, √((μ g_n)² − a_d²), m/s² (0 when the drive uses it all).

        g_n is :meth:`normal_acceleration` and a_d = F_x/m the longitudinal tire force per unit mass the
        drive uses. Each tire's force is at most μ times its normal load, so the force sum of the four
        satisfies |(ΣF_x, ΣF_y)| ≤ μ ΣF_z = μ m g_n however the loads are distributed and whatever yaw
        moment the axle adds: a bound no mode can exceed in steady cornering.
        """
        return friction_circle(mu, self.normal_acceleration(v_x, grade), drive)

    @property
    def delta_tw_per_yaw_moment(self) -> float:
        """ΔT_w per N·m of rear yaw moment, the inverse of eq. 55 (negative: a left turn needs ΔT_w < 0)."""
        return 1.0 / rear_yaw_moment(1.0, self.track_rear, self.wheel_radius)
