"""The ``supervisor`` node: the newest inputs → :meth:`Supervisor.step` → ModeState.

Every ``1/rate_hz`` it samples the newest ``AXLE_STATE``, ``VEHICLE_STATE``, ``DRIVER_INPUT`` and
``TV_STATUS`` (their ages feed the timeout check) and the faults ``/diagnostics`` asserts, steps the
mode logic and publishes ``MODE``. It serves ``SET_MODE`` and reports its own status on
``/diagnostics`` every ``diagnostics_period`` and at every mode or fault change
(:mod:`eaxle_supervisor.status`).

``ros2 run eaxle_supervisor supervisor``
"""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar

from eaxle_model.axle import default_file
from eaxle_params.schema import schema, spec
from eaxle_runtime.diagnostics import ERROR, Diagnostics, Status
from eaxle_runtime.host import Host, package_file
from eaxle_runtime.interface import AXLE_STATE, DRIVER_INPUT, MODE, SET_MODE, TV_STATUS, VEHICLE_STATE
from eaxle_runtime.messages import SetMode_Request, SetMode_Response
from eaxle_runtime.sync import Latest
from eaxle_supervisor.faults import DiagnosticFaults
from eaxle_supervisor.forcing import CLUTCH_CHOICES, MODE_CHOICES, from_parameters, from_request
from eaxle_supervisor.fsm import Supervisor
from eaxle_supervisor.params import SupervisorParams
from eaxle_supervisor.signals import Forced, sample
from eaxle_supervisor.status import HARDWARE_ID, StatusReport


@schema
class SupervisorConfig(SupervisorParams):
    """The mode logic's parameters plus the node's own."""

    rate_hz: float = spec("Hz", "step and ModeState rate", 1.0, 1000.0, read_only=True)
    diagnostics_period: float = spec("s", "own /diagnostics status period", 0.01, 60.0)
    forced_mode: str = spec("", "mode forced from the start (auto: the supervisor decides)", choices=MODE_CHOICES)
    forced_clutch: str = spec("", "clutch of a forced 2A or 2B", choices=CLUTCH_CHOICES)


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
        self.faults = DiagnosticFaults(p.faults, ignore_prefix=host.name)
        self.period = 1.0 / p.rate_hz
        self.start_ns = host.now_ns()
        self.report = StatusReport(host.name, p.diagnostics_period, host.now_ns(), p.thermal.temperature_limit)
        self.pub_mode = MODE.advertise(host)
        self.diagnostics = Diagnostics(host, HARDWARE_ID)
        self.latest = Latest(host, (AXLE_STATE, VEHICLE_STATE, DRIVER_INPUT, TV_STATUS))
        self.diagnostics.subscribe(self.on_diagnostics)
        SET_MODE.serve(host, self.on_set_mode)
        host.create_timer(self.period, self.tick)

    def on_diagnostics(self, statuses: list[Status]) -> None:
        """The faults other nodes report."""
        self.faults.update((s.level, s.name, s.message) for s in statuses)

    def on_set_mode(self, request: SetMode_Request, response: SetMode_Response) -> SetMode_Response:
        """SetMode: force a mode (ModeState codes) or release it (MODE_AUTO)."""
        accepted, target, reason = from_request(int(request.mode), int(request.clutch))
        if accepted:
            self.forced = target
            self.host.logger.info(f"SetMode: {reason}")
        response.accepted = accepted
        response.reason = reason
        return response

    def tick(self) -> None:
        """One step of the mode logic; ModeState out, and the own status when due."""
        now = self.host.now_ns()
        fault = self.faults.active(started=(now - self.start_ns) * 1e-9 > self.p.faults.startup_grace)
        axle, vehicle, driver, tv = self.latest.messages
        inputs = sample(axle, vehicle, driver, tv, self.latest.age(now), fault, self.forced)
        self.state, out = self.supervisor.step(self.state, inputs, self.period)
        self.pub_mode.publish(
            self.pub_mode.msg_type(header=self.host.types.header(now), mode=int(out.mode),
                                   active_clutch=int(out.active_clutch), clutch_state=int(out.clutch_state),
                                   fault=int(out.fault), forced=out.forced, time_in_mode=out.time_in_mode,
                                   reason=out.reason)
        )  # fmt: skip
        status = self.report.update(now, out, (self.state.heat_c1, self.state.heat_c2))
        if status is not None:
            self.diagnostics.publish([status])
            if status.level == ERROR and self.report.changed:
                self.host.logger.warning(status.message)

    def close(self) -> None:
        """Nothing to release."""
