"""The supervisor's own /diagnostics status: its level and message, and when it is due."""

from __future__ import annotations

from eaxle_model.modes import Clutch, ClutchState, Fault, Mode
from eaxle_runtime.diagnostics import ERROR, OK, WARN
from eaxle_supervisor.signals import Outputs
from eaxle_supervisor.status import StatusReport
from eaxle_supervisor.thermal import Heat

MS = 1_000_000
MODE1 = Outputs(Mode.MODE_1, Clutch.NONE, ClutchState.OPEN, Fault.NONE, False, 1.0, "TV request fits Mode 1")
COOL = (Heat(95.0, False), Heat(90.0, False))
C1_HOT = (Heat(171.25, True), Heat(90.0, False))


def test_a_clutch_turning_hot_is_reported_at_once_as_a_warning() -> None:
    report = StatusReport("supervisor", 1.0, 0, temperature_limit=180.0)
    first = report.update(10 * MS, MODE1, COOL)
    assert first is not None and first.level == OK
    assert dict(first.values)["clutch_temperature_c1"] == "95.0"
    assert report.update(20 * MS, MODE1, COOL) is None  # nothing changed, the period has not passed
    hot = report.update(30 * MS, MODE1, C1_HOT)
    assert hot is not None and (hot.level, report.changed) == (WARN, True)
    assert hot.message == "Mode 1: clutch hot (C1 171.2 °C; limit 180 °C), 2A refused"
    assert dict(hot.values)["clutch_temperature_c1"] == "171.2"
    assert report.update(40 * MS, MODE1, C1_HOT) is None
    again = report.update(1040 * MS, MODE1, C1_HOT)  # the period: the same warning again
    assert again is not None and (again.level, report.changed) == (WARN, False)
    cooled = report.update(1050 * MS, MODE1, COOL)
    assert cooled is not None and (cooled.level, report.changed) == (OK, True)


def test_a_fault_outranks_a_hot_clutch() -> None:
    report = StatusReport("supervisor", 1.0, 0, temperature_limit=180.0)
    safe = MODE1._replace(mode=Mode.SAFE, fault=Fault.IMPLAUSIBLE_INPUT, reason="fault")
    status = report.update(0, safe, C1_HOT)
    assert status is not None and status.level == ERROR and status.message == "MODE_SAFE: fault IMPLAUSIBLE_INPUT"
