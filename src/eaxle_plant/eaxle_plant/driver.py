"""The driver model: steering profile plus a PI speed controller or a torque-request profile.

Its outputs are the fields of DriverInput: the front road-wheel angle and the total
rear wheel-torque request T_Σ. The PI is the same for every mode (paper §5.2: "PI speed control,
same controller for all modes"); it starts trimmed at the road load of the target speed, so a run
begins in steady state instead of with a launch transient.
"""

from __future__ import annotations

from typing import NamedTuple

from eaxle_params.schema import schema, spec
from eaxle_plant.scenario import ScenarioParams, profile_torque, steer_angle
from eaxle_plant.vehicle import VehicleParams, road_load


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


class Driver:
    """DriverInput of one scenario over time."""

    def __init__(self, params: DriverParams, scenario: ScenarioParams, vehicle: VehicleParams) -> None:
        self.params = params
        self.scenario = scenario
        trim = vehicle.wheel_radius * road_load(vehicle, scenario.target_speed, scenario.grade)
        self._integral = min(max(trim, 0.0), params.torque_max)

    def update(self, t: float, vx: float, dt: float) -> DriverOutput:
        """The request at time t for measured speed vx; dt is the time since the last update."""
        s = self.scenario
        steer = steer_angle(s, t)
        if s.driver == "torque_profile":
            return DriverOutput(steer, profile_torque(s, t), 0.0, s.park_request)
        p = self.params
        error = s.target_speed - vx
        raw = self._integral + p.speed_kp * error
        # conditional integration (anti-windup): no integration deeper into a saturation
        if (raw < p.torque_max or error < 0.0) and (raw > 0.0 or error > 0.0):
            self._integral = min(max(self._integral + p.speed_ki * error * dt, 0.0), p.torque_max)
        request = min(max(self._integral + p.speed_kp * error, 0.0), p.torque_max)
        return DriverOutput(steer, request, s.target_speed, s.park_request)
