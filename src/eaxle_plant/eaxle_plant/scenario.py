"""Scenarios as ``sim`` node parameters: road, initial state, steering, driver, stop, evaluation.

A scenario file is a ROS 2 parameter file that sets ``sim.scenario.*`` (flat parameters only:
numbers, strings, bools and arrays of those). The shipped ones live in
``eaxle_bringup/scenarios/``; every one sets every key, so nothing leaks from the defaults.

Road friction: ``mu`` gives fl, fr, rl, rr outside patches; a patch is a stretch of road
[start, end) along the travelled distance with one μ under the left wheels and one under the right
ones, met by each wheel at its own position (front axle ahead of the CG by a, rear behind by b).
ROS 2 parameter files cannot hold empty arrays, so "no patch" is one empty patch (end ≤ start).
"""

from __future__ import annotations

import itertools

from eaxle_params.schema import ParameterError, schema, spec

STEER_KINDS = ("none", "step", "ramp", "sine")
DRIVERS = ("speed_pi", "torque_profile")


@schema
class ScenarioParams:
    """One run's road, initial state, driver inputs, stop condition and evaluation settings."""

    name: str = spec("", "short name for reports")
    description: str = spec("", "what the scenario is and where its numbers come from")
    duration: float = spec("s", "run length", 1.0e-3, 3600.0)
    stop_speed: float = spec("m/s", "end the run once v_x reaches this (0: no speed stop)", 0.0, 100.0)
    initial_speed: float = spec("m/s", "v_x at t = 0, straight ahead, wheels rolling without slip", 0.0, 100.0)
    grade: float = spec("rad", "road grade along the path, positive uphill", -0.6, 0.6)
    mu: tuple[float, ...] = spec("1", "road friction under fl, fr, rl, rr outside the patches", 0.01, 5.0)
    patch_start: tuple[float, ...] = spec("m", "μ patches: start along the travelled distance", -1.0e6, 1.0e6)
    patch_end: tuple[float, ...] = spec("m", "μ patches: end along the travelled distance", -1.0e6, 1.0e6)
    patch_mu_left: tuple[float, ...] = spec("1", "μ patches: friction under the left wheels", 0.01, 5.0)
    patch_mu_right: tuple[float, ...] = spec("1", "μ patches: friction under the right wheels", 0.01, 5.0)
    steer_kind: str = spec("", "steering profile", choices=STEER_KINDS)
    steer_amplitude: float = spec("rad", "profile amplitude (steering-wheel side, divided by steer_ratio)", -2.0, 2.0)
    steer_start: float = spec("s", "time the profile starts (the step instant t_0)", 0.0, 3600.0)
    steer_ramp_time: float = spec("s", "ramp: time to reach the amplitude", 1.0e-3, 100.0)
    steer_frequency: float = spec("Hz", "sine: frequency", 0.0, 50.0)
    steer_ratio: float = spec("1", "profile angle / front road-wheel angle (1: the profile is δ_f)", 0.1, 30.0)
    driver: str = spec(
        "", "speed_pi: PI holds target_speed; torque_profile: T_Σ request from the table", choices=DRIVERS
    )
    target_speed: float = spec("m/s", "speed the PI holds", 0.0, 100.0)
    torque_times: tuple[float, ...] = spec("s", "torque profile: breakpoint times (non-decreasing)", 0.0, 3600.0)
    torque_values: tuple[float, ...] = spec("N·m", "torque profile: T_Σ request at the breakpoints", 0.0, 1.0e4)
    park_request: bool = spec("", "the driver asks for the parking hold (Mode 3)")
    escape_speed: float = spec("m/s", "v_e of the escape-time metric t_e (paper §5.1; 0: none)", 0.0, 100.0)
    eval_start: float = spec("s", "start of the evaluation window, run time t", 0.0, 3600.0)
    eval_end: float = spec("s", "end of the evaluation window, run time t", 0.0, 3600.0)
    time_offset: float = spec("s", "reports show τ = t − time_offset (paper §5.2: 10 s)", -3600.0, 3600.0)

    def __post_init__(self) -> None:
        if len(self.mu) != 4:
            raise ParameterError(f"scenario.mu needs 4 values (fl, fr, rl, rr), got {len(self.mu)}")
        patches = (self.patch_start, self.patch_end, self.patch_mu_left, self.patch_mu_right)
        if len({len(a) for a in patches}) != 1 or not self.patch_start:
            raise ParameterError(
                "scenario.patch_start, patch_end, patch_mu_left and patch_mu_right must be parallel arrays "
                f"of one length ≥ 1 (got {', '.join(str(len(a)) for a in patches)})"
            )
        if len(self.torque_times) != len(self.torque_values) or not self.torque_times:
            raise ParameterError("scenario.torque_times and torque_values must be parallel arrays of one length ≥ 1")
        if any(b < a for a, b in itertools.pairwise(self.torque_times)):
            raise ParameterError(f"scenario.torque_times must not decrease: {list(self.torque_times)}")
        if self.eval_end < self.eval_start:
            raise ParameterError(f"scenario.eval_end = {self.eval_end} is before eval_start = {self.eval_start}")


def stop_reason(s: ScenarioParams, t: float, vx: float) -> str | None:
    """Why the run ends at time t with speed vx, or None to go on."""
    if t >= s.duration:
        return f"scenario {s.name}: duration {s.duration:g} s reached"
    if s.stop_speed > 0.0 and vx >= s.stop_speed:
        return f"scenario {s.name}: v_x reached {s.stop_speed:g} m/s at t = {t:.4f} s"
    return None
