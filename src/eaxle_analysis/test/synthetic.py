"""Synthetic runs with known answers, recorded the way ``eaxle run --record`` records.

A small node publishes prescribed trajectories (a function of t per topic) on the run's topics at
1 kHz (``/eaxle/mode`` at 100 Hz) in the project's embedded :class:`Graph`; the project's
:class:`Recorder` writes the bag and the ``custom_data`` that ``eaxle run`` sets.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, ClassVar

from eaxle_model.axle import load_axle
from eaxle_params import paramfile
from eaxle_params.schema import flatten
from eaxle_runtime.graph import Graph
from eaxle_runtime.host import Host, Publisher
from eaxle_runtime.interface import AXLE_STATE, DRIVER_INPUT, MODE, TV_STATUS, VEHICLE_STATE
from eaxle_runtime.recorder import Recorder

Profile = Callable[[float], Mapping[str, Any]]

#: Table 3 with 21 N·m motors, computed from the tooth numbers (eq. 40), not from the code under test
I_W = (62 * 39 * 87) / (34 * 30 * 18)
LAMBDA = (39 * 87) / (18 * 111)
T_0 = I_W * 21.0


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """What each topic carries as a function of t (s); None leaves the topic out of the bag."""

    axle: Profile | None = None
    vehicle: Profile | None = None
    tv: Profile | None = None
    driver: Profile | None = None
    mode: Profile | None = None


def trajectory_node(traj: Trajectory) -> type[Any]:
    """A node class publishing ``traj``: the 1 kHz topics every 1 ms, the mode every 10 ms."""

    class TrajectoryNode:
        NAME: ClassVar[str] = "trajectory"
        DEFAULTS: ClassVar[tuple[Path, ...]] = ()

        def __init__(self, host: Host) -> None:
            self.host = host
            self.fast = [
                (spec.advertise(host), profile)
                for spec, profile in (
                    (AXLE_STATE, traj.axle),
                    (VEHICLE_STATE, traj.vehicle),
                    (TV_STATUS, traj.tv),
                    (DRIVER_INPUT, traj.driver),
                )
                if profile is not None
            ]
            self.mode = MODE.advertise(host) if traj.mode is not None else None
            host.create_timer(0.001, self.tick)
            if self.mode is not None:
                host.create_timer(0.01, self.tick_mode)

        def _publish(self, pub: Publisher[Any], profile: Profile) -> None:
            now = self.host.now_ns()
            pub.publish(pub.msg_type(header=self.host.types.header(now), **profile(now / 1e9)))

        def tick(self) -> None:
            for pub, profile in self.fast:
                self._publish(pub, profile)

        def tick_mode(self) -> None:
            assert self.mode is not None and traj.mode is not None
            self._publish(self.mode, traj.mode)

        def close(self) -> None:
            pass

    return TrajectoryNode


def parameters_yaml(scenario: Mapping[str, Any], axle_node: str = "sim") -> str:
    """``eaxle.parameters`` as eaxle run writes it: the plant's scenario.* and the axle.* design values, the
    supervisor's thermal.* limits."""
    axle = {f"axle.{k}": v for k, v in flatten(load_axle()).items()}
    sim = {f"scenario.{k}": v for k, v in scenario.items()}
    supervisor = {"thermal.temperature_limit": 180.0, "thermal.leave_margin": 10.0, "thermal.resume_margin": 40.0}
    if axle_node == "sim":
        return paramfile.dump({"sim": {**sim, **axle}, "supervisor": supervisor})
    return paramfile.dump({"/**": axle, "sim": sim, "supervisor": supervisor})


def record(
    path: Path,
    traj: Trajectory,
    duration: float,
    scenario: Mapping[str, Any] | None,
    mode: str = "1",
    clutch: str = "",
    custom: Mapping[str, str] | None = None,
) -> Path:
    """Record ``traj`` for ``duration`` s into the bag folder ``path`` with eaxle run's custom_data."""
    g = Graph()
    rec = Recorder(path, g.types)
    rec.attach(g)
    with g:
        g.add(trajectory_node(traj))
        data = {"eaxle.mode": mode, "eaxle.clutch": clutch, "eaxle.version": "test"}
        if scenario is not None:
            data["eaxle.scenario"] = str(scenario["name"])
            data["eaxle.parameters"] = parameters_yaml(scenario)
        data.update(custom or {})
        for key, value in data.items():
            rec.set_custom_data(key, value)
        g.run(until=duration)
    return path


# ---- the two scenario shapes with answers known in closed form --------------------------------
def escape_scenario(name: str = "scenario1_split_mu", escape_speed: float = 1.5) -> dict[str, Any]:
    """Scenario I parameters (the shipped scenario's names): v_e, window over the whole run."""
    return {
        "name": name,
        "escape_speed": escape_speed,
        "eval_start": 0.0,
        "eval_end": 2.0,
        "time_offset": 0.0,
        "steer_start": 0.0,
        "steer_amplitude": 0.0,
        "steer_ratio": 1.0,
        "initial_speed": 0.0,
        "target_speed": 0.0,
        "driver": "torque_profile",
        "mu": [3.2, 0.1, 3.2, 0.1],
    }


def window_scenario(
    name: str = "scenario2_80kmh_5deg",
    speed_kmh: float = 80.0,
    steer_deg: float = 5.0,
    window: tuple[float, float] = (0.6, 0.9),
    offset: float = 0.1,
) -> dict[str, Any]:
    """Scenario II parameters (the shipped scenario's names) with a short window for tests."""
    return {
        "name": name,
        "escape_speed": 0.0,
        "eval_start": window[0],
        "eval_end": window[1],
        "time_offset": offset,
        "steer_start": 0.2,
        "steer_amplitude": math.radians(steer_deg),
        "steer_ratio": 1.0,
        "initial_speed": speed_kmh / 3.6,
        "target_speed": speed_kmh / 3.6,
        "driver": "speed_pi",
        "mu": [1.6, 1.6, 1.6, 1.6],
    }


def escape_trajectory(accel: float, peak: float, t_peak: float, low: float) -> Trajectory:
    """v_x = accel·t; the high-μ (left) shaft torque rises linearly to ``peak`` at ``t_peak``, then falls.

    The right (low-μ) shaft torque is ``low`` throughout; the motors sit at 21 N·m, their limit.
    """

    def hi(t: float) -> float:
        return peak * t / t_peak if t <= t_peak else max(peak - 0.5 * peak * (t - t_peak) / t_peak, 0.0)

    def axle(t: float) -> dict[str, Any]:
        return {
            "mode": 1,
            "motor_torque_left": 21.0,
            "motor_torque_right": 21.0,
            "motor_torque_limit_left": 21.0,
            "motor_torque_limit_right": 21.0,
            "shaft_torque_left": 0.9 * hi(t),
            "shaft_torque_right": low,
            "wheel_torque_left": hi(t),
            "wheel_torque_right": low,
        }

    def vehicle(t: float) -> dict[str, Any]:
        return {"vx": accel * t, "mu_rl": 3.2, "mu_rr": 0.1, "fx_rl": hi(t) / 0.225, "fx_rr": low / 0.225}

    return Trajectory(axle=axle, vehicle=vehicle, mode=lambda t: {"mode": 1, "reason": "independent drive"})


def pack_temperature(t: float) -> float:
    """C1's temperature in a synthetic 2A run: 80 °C until the slip starts at 0.3 s, then 100 K/s."""
    return 80.0 + 100.0 * max(t - 0.3, 0.0)


#: The TvStatus capacities (Mode 1, Mode 2A) of the window trajectories, N·m.
RIPPLE_CAPACITY = (81.0, 313.0)


def window_trajectory(delta_tw: float, t_sum: float, error_deg: float, clutch_torque: float = 0.0) -> Trajectory:
    """After the step at 0.2 s: ΔT_w, T_Σ and the yaw-rate error hold constant; before it they are other values.

    Shaft torques T_wL = (T_Σ + ΔT_w)/2, T_wR = (T_Σ − ΔT_w)/2; both motor limits 21 N·m, so
    α = T_Σ/(i_w·42). Mode 2A with C1 slipping from 0.3 s when ``clutch_torque`` is non-zero.
    """

    def steady(t: float) -> bool:
        return t >= 0.2

    def axle(t: float) -> dict[str, Any]:
        s, d = (t_sum, delta_tw) if steady(t) else (100.0, 0.0)
        slipping = clutch_torque != 0.0 and t >= 0.3
        return {
            "mode": 2 if slipping else 1,
            "motor_torque_left": 18.0,
            "motor_torque_right": 19.0,
            "motor_torque_limit_left": 21.0,
            "motor_torque_limit_right": 21.0,
            "shaft_torque_left": 0.5 * (s + d),
            "shaft_torque_right": 0.5 * (s - d),
            "wheel_torque_left": 0.5 * (s + d),
            "wheel_torque_right": 0.5 * (s - d),
            "clutch_torque_c1": clutch_torque if slipping else 0.0,
            "clutch_slip_power_c1": 50.0 if slipping else 0.0,
            "clutch_energy_c1": 50.0 * max(t - 0.3, 0.0) if slipping else 0.0,
            "clutch_temperature_c1": pack_temperature(t) if slipping else 80.0,
            "clutch_temperature_c2": 80.0,
        }

    def tv(t: float) -> dict[str, Any]:
        # from 0.7 s a 10 Hz ripple of 0.1 deg/s peak to peak: two whole periods to the window's end (mean 0),
        # none in the first third of the window (what a run cut there records)
        ripple = 0.05 * math.sin(20.0 * math.pi * t) if t >= 0.7 else 0.0
        e = math.radians(error_deg + ripple) if steady(t) else math.radians(-40.0)
        return {"yaw_rate_ref": 0.5, "yaw_rate_error": e, "delta_tw_request": delta_tw, "t_sum": t_sum,
                "delta_tw_max_mode1": RIPPLE_CAPACITY[0], "delta_tw_max_mode2a": RIPPLE_CAPACITY[1],
                "saturated": steady(t) and t < 0.75}  # fmt: skip

    def vehicle(t: float) -> dict[str, Any]:
        return {"vx": 22.2, "yaw_rate": 0.5, "ay": -16.0 if steady(t) else 0.0,
                "steer_angle": 0.0873 if steady(t) else 0.0, "mu_rl": 1.6, "mu_rr": 1.6}  # fmt: skip

    def mode(t: float) -> dict[str, Any]:
        if clutch_torque != 0.0 and t >= 0.3:
            return {"mode": 2, "active_clutch": 1, "clutch_state": 1, "reason": "yaw demand beyond Mode 1"}
        return {"mode": 1, "reason": "independent drive"}

    return Trajectory(axle=axle, vehicle=vehicle, tv=tv, driver=lambda t: {"steer_angle": 0.0}, mode=mode)
