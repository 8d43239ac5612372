"""What the supervisor reports about itself on ``/diagnostics``, and when.

ERROR in MODE_SAFE for a fault, WARN while a clutch is hot (2A refused) or a mode is forced, OK
otherwise; the values carry both packs' temperatures. The status goes out every ``period`` and at
every change of mode, active clutch, fault or of a clutch's hot flag.
"""

from __future__ import annotations

from eaxle_model.modes import Fault, Mode
from eaxle_runtime.diagnostics import ERROR, OK, WARN, Status
from eaxle_supervisor.signals import Outputs
from eaxle_supervisor.thermal import Heat

HARDWARE_ID = "eaxle_supervisor"


def own_status(name: str, out: Outputs, heat: tuple[Heat, Heat], temperature_limit: float) -> Status:
    """The supervisor's status for the decision ``out`` with the clutches' thermal states ``heat`` (C1, C2)."""
    hot = [f"C{i} {h.temperature:.1f} °C" for i, h in enumerate(heat, start=1) if h.hot]
    if out.mode == Mode.SAFE and out.fault != Fault.NONE:
        level, message = ERROR, f"MODE_SAFE: fault {out.fault.name}"
    elif hot:
        level = WARN
        message = f"Mode {out.mode.label}: clutch hot ({', '.join(hot)}; limit {temperature_limit:g} °C), 2A refused"
    elif out.forced:
        level, message = WARN, f"Mode {out.mode.label} (forced): {out.reason}"
    else:
        level, message = OK, f"Mode {out.mode.label}: {out.reason}"
    values = (
        ("mode", out.mode.label),
        ("active_clutch", out.active_clutch.name),
        ("clutch_state", out.clutch_state.name),
        ("fault", out.fault.name),
        ("forced", str(out.forced).lower()),
        ("time_in_mode", f"{out.time_in_mode:.3f}"),
        ("clutch_temperature_c1", f"{heat[0].temperature:.1f}"),
        ("clutch_temperature_c2", f"{heat[1].temperature:.1f}"),
    )
    return Status(level, name, message, values)


class StatusReport:
    """Decides, step by step, whether the supervisor's own status is due (``period`` s, or a change)."""

    def __init__(self, name: str, period: float, start_ns: int, temperature_limit: float) -> None:
        self.name = name
        self.period = period
        self.temperature_limit = temperature_limit
        self._last_ns = start_ns
        self._last: tuple[Outputs, tuple[bool, bool]] | None = None
        #: the last step changed mode, active clutch, fault or a clutch's hot flag
        self.changed = False

    def update(self, now_ns: int, out: Outputs, heat: tuple[Heat, Heat]) -> Status | None:
        """The status to publish at ``now_ns`` for ``out`` and ``heat``, or None when none is due."""
        key = (out.mode, out.active_clutch, out.fault)
        hot = (heat[0].hot, heat[1].hot)
        last = self._last
        self._last = (out, hot)
        self.changed = last is None or (last[0].mode, last[0].active_clutch, last[0].fault) != key or last[1] != hot
        if not self.changed and (now_ns - self._last_ns) * 1e-9 < self.period - 1e-9:
            return None
        self._last_ns = now_ns
        return own_status(self.name, out, heat, self.temperature_limit)
