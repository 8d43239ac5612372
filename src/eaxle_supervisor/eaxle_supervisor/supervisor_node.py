"""The ``supervisor`` node: the latest inputs → :meth:`Supervisor.step` → ModeState.

Every ``1/rate_hz`` it samples the latest ``/eaxle/axle_state``, ``/eaxle/vehicle_state``,
``/eaxle/driver_input`` and ``/eaxle/tv_status`` (their ages feed the timeout check) and the faults
``/diagnostics`` asserts, steps the mode logic and publishes ``/eaxle/mode``. It serves
``/eaxle/set_mode`` (SetMode) and reports its own status on ``/diagnostics`` every
``diagnostics_period`` and at every mode or fault change.

``ros2 run eaxle_supervisor supervisor``
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, ClassVar

from eaxle_model.axle import default_file
from eaxle_model.modes import Fault, Mode
from eaxle_model.params import schema, spec
from eaxle_runtime.host import Host, package_file
from eaxle_supervisor.faults import DiagnosticFaults
from eaxle_supervisor.forcing import CLUTCH_CHOICES, MODE_CHOICES, from_parameters, from_request
from eaxle_supervisor.fsm import Supervisor
from eaxle_supervisor.params import SupervisorParams
from eaxle_supervisor.signals import Forced, Inputs, Outputs

AXLE_STATE = "eaxle_msgs/msg/AxleState"
VEHICLE_STATE = "eaxle_msgs/msg/VehicleState"
DRIVER_INPUT = "eaxle_msgs/msg/DriverInput"
TV_STATUS = "eaxle_msgs/msg/TvStatus"
MODE_STATE = "eaxle_msgs/msg/ModeState"
SET_MODE = "eaxle_msgs/srv/SetMode"
DIAGNOSTICS = "diagnostic_msgs/msg/DiagnosticArray"
DIAGNOSTIC_STATUS = "diagnostic_msgs/msg/DiagnosticStatus"
KEY_VALUE = "diagnostic_msgs/msg/KeyValue"
NS = 1e-9


@schema
class SupervisorConfig(SupervisorParams):
    """The mode logic's parameters plus the node's own."""

    rate_hz: float = spec("Hz", "step and ModeState rate", 1.0, 1000.0, read_only=True)
    diagnostics_period: float = spec("s", "own /diagnostics status period", 0.01, 60.0)
    forced_mode: str = spec("", "mode forced from the start (auto: the supervisor decides)", choices=MODE_CHOICES)
    forced_clutch: str = spec("", "clutch of a forced 2A or 2B", choices=CLUTCH_CHOICES)


def _level(value: Any) -> int:
    """A DiagnosticStatus level: an int with rosbags, a 1-byte ``bytes`` (ROS ``byte``) with rosidl."""
    return value[0] if isinstance(value, (bytes, bytearray)) else int(value)


class SupervisorNode:
    """Samples the inputs, steps :class:`~eaxle_supervisor.fsm.Supervisor`, publishes its decision."""

    NAME: ClassVar[str] = "supervisor"
    DEFAULTS: ClassVar[tuple[Path, ...]] = (default_file(), package_file("eaxle_supervisor", "config/supervisor.yaml"))

    def __init__(self, host: Host) -> None:
        self.host = host
        p = self.p = host.parameters(SupervisorConfig)
        self.supervisor = Supervisor(p)
        self.state = self.supervisor.initial()
        self.forced: Forced | None = from_parameters(p.forced_mode, p.forced_clutch)
        self.diagnostic = DiagnosticFaults(p.faults, ignore_prefix=host.name)
        self.period = 1.0 / p.rate_hz
        self.start_ns = host.now_ns()
        self.axle: Any = None
        self.vehicle: Any = None
        self.driver: Any = None
        self.tv: Any = None
        self.received: list[int | None] = [None, None, None, None]  # axle, vehicle, driver, tv
        self.last_out: Outputs | None = None
        self.last_diag_ns = self.start_ns
        types = host.types
        self._header = types.header
        self._mode_state = types.positional(MODE_STATE)
        self._array = types.positional(DIAGNOSTICS)
        self._status = types.positional(DIAGNOSTIC_STATUS)
        self._kv = types.positional(KEY_VALUE)
        status_cls = types.cls(DIAGNOSTIC_STATUS)
        self._levels = {n: getattr(status_cls, n) for n in ("OK", "WARN", "ERROR")}
        self.pub_mode = host.create_publisher("/eaxle/mode", MODE_STATE)
        self.pub_diag = host.create_publisher("/diagnostics", DIAGNOSTICS)
        host.create_subscription("/eaxle/axle_state", AXLE_STATE, self.on_axle_state)
        host.create_subscription("/eaxle/vehicle_state", VEHICLE_STATE, self.on_vehicle_state)
        host.create_subscription("/eaxle/driver_input", DRIVER_INPUT, self.on_driver_input)
        host.create_subscription("/eaxle/tv_status", TV_STATUS, self.on_tv_status)
        host.create_subscription("/diagnostics", DIAGNOSTICS, self.on_diagnostics)
        host.create_service("/eaxle/set_mode", SET_MODE, self.on_set_mode)
        host.create_timer(self.period, self.tick)

    # ---- inputs (kept as the latest message; read at the step) ----------------------------------
    def on_axle_state(self, msg: Any) -> None:
        self.axle = msg
        self.received[0] = self.host.now_ns()

    def on_vehicle_state(self, msg: Any) -> None:
        self.vehicle = msg
        self.received[1] = self.host.now_ns()

    def on_driver_input(self, msg: Any) -> None:
        self.driver = msg
        self.received[2] = self.host.now_ns()

    def on_tv_status(self, msg: Any) -> None:
        self.tv = msg
        self.received[3] = self.host.now_ns()

    def on_diagnostics(self, msg: Any) -> None:
        self.diagnostic.update((_level(s.level), s.name, s.message) for s in msg.status)

    def on_set_mode(self, request: Any, response: Any) -> Any:
        """SetMode: force a mode (ModeState codes) or release it (MODE_AUTO)."""
        accepted, target, reason = from_request(int(request.mode), int(request.clutch))
        if accepted:
            self.forced = target
            self.host.logger.info(f"SetMode: {reason}")
        response.accepted = accepted
        response.reason = reason
        return response

    # ---- the step ---------------------------------------------------------------------------------
    def inputs(self, now: int) -> Inputs:
        """The latest messages as one :class:`Inputs` sample (zeros until a message has arrived)."""
        a, v, d, t = self.axle, self.vehicle, self.driver, self.tv
        ages = [math.inf if r is None else (now - r) * NS for r in self.received]
        started = (now - self.start_ns) * NS > self.p.faults.startup_grace
        return Inputs(
            v_x=v.vx if v else 0.0,
            slip_rl=v.slip_ratio_rl if v else 0.0,
            slip_rr=v.slip_ratio_rr if v else 0.0,
            fx_rl=v.fx_rl if v else 0.0,
            fx_rr=v.fx_rr if v else 0.0,
            fz_rl=v.normal_load_rl if v else 0.0,
            fz_rr=v.normal_load_rr if v else 0.0,
            omega_m_left=a.motor_speed_left if a else 0.0,
            omega_m_right=a.motor_speed_right if a else 0.0,
            slip_c1=a.clutch_slip_speed_c1 if a else 0.0,
            slip_c2=a.clutch_slip_speed_c2 if a else 0.0,
            temperature_c1=a.clutch_temperature_c1 if a else 0.0,
            temperature_c2=a.clutch_temperature_c2 if a else 0.0,
            torque_request=d.torque_request if d else 0.0,
            park_request=bool(d.park_request) if d else False,
            delta_tw_request=t.delta_tw_request if t else 0.0,
            delta_tw_max_mode1=t.delta_tw_max_mode1 if t else 0.0,
            delta_tw_max_mode2a=t.delta_tw_max_mode2a if t else 0.0,
            input_age=max(ages),
            diagnostic_fault=self.diagnostic.active(started),
            forced=self.forced,
        )

    def tick(self) -> None:
        """One step of the mode logic; ModeState out, and /diagnostics when due."""
        now = self.host.now_ns()
        was_hot = self.hot()
        self.state, out = self.supervisor.step(self.state, self.inputs(now), self.period)
        header = self._header(now)
        self.pub_mode.publish(
            self._mode_state(
                header, int(out.mode), int(out.active_clutch), int(out.clutch_state), int(out.fault),
                out.forced, out.time_in_mode, out.reason,
            )
        )  # fmt: skip
        last = self.last_out
        changed = last is None or (last.mode, last.active_clutch, last.fault) != (
            out.mode,
            out.active_clutch,
            out.fault,
        )
        changed = changed or self.hot() != was_hot
        if changed or (now - self.last_diag_ns) * NS >= self.p.diagnostics_period - 1e-9:
            self.publish_diagnostics(header, out)
            self.last_diag_ns = now
        if changed and out.mode == Mode.SAFE and out.fault != Fault.NONE:
            self.host.logger.warning(f"MODE_SAFE: fault {out.fault.name}")
        self.last_out = out

    def hot(self) -> bool:
        """A clutch is over its temperature threshold (2A refused)."""
        return self.state.heat_c1.hot or self.state.heat_c2.hot

    def publish_diagnostics(self, header: Any, out: Outputs) -> None:
        """Its own status: ERROR in SAFE for a fault, WARN while a clutch is hot or while forced, OK otherwise."""
        hot = [f"C{i} {h.temperature:.1f} °C" for i, h in ((1, self.state.heat_c1), (2, self.state.heat_c2)) if h.hot]
        if out.mode == Mode.SAFE and out.fault != Fault.NONE:
            level, message = self._levels["ERROR"], f"MODE_SAFE: fault {out.fault.name}"
        elif hot:
            limit = self.p.thermal.temperature_limit
            message = f"Mode {out.mode.label}: clutch hot ({', '.join(hot)}; limit {limit:g} °C), 2A refused"
            level = self._levels["WARN"]
        elif out.forced:
            level, message = self._levels["WARN"], f"Mode {out.mode.label} (forced): {out.reason}"
        else:
            level, message = self._levels["OK"], f"Mode {out.mode.label}: {out.reason}"
        kv = self._kv
        values = [
            kv("mode", out.mode.label),
            kv("active_clutch", out.active_clutch.name),
            kv("clutch_state", out.clutch_state.name),
            kv("fault", out.fault.name),
            kv("forced", str(out.forced).lower()),
            kv("time_in_mode", f"{out.time_in_mode:.3f}"),
            kv("clutch_temperature_c1", f"{self.state.heat_c1.temperature:.1f}"),
            kv("clutch_temperature_c2", f"{self.state.heat_c2.temperature:.1f}"),
        ]
        status = self._status(level, self.host.name, message, "eaxle_supervisor", values)
        self.pub_diag.publish(self._array(header, [status]))

    def close(self) -> None:
        """Nothing to release."""


def main() -> int:
    """``ros2 run eaxle_supervisor supervisor``."""
    from eaxle_runtime.ros_host import main as ros_main

    return ros_main(SupervisorNode)
