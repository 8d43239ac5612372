"""Clutch over-temperature protection from the packs' temperatures the plant publishes.

Each wet pack's temperature is a state of the plant (a lumped thermal model heated by the slip
power of eq. 48 and cooled to the axle oil, ``eaxle_plant.thermal``), published in AxleState
``clutch_temperature_c1/c2`` — on a car, the clutch actuator's controller computes it from the same
slip power and the oil temperature. The supervisor acts on that one temperature: a clutch is hot
from ``temperature_limit − leave_margin`` (2A is left and refused, with a WARN on /diagnostics) until
it has cooled below ``temperature_limit − resume_margin``. The margin leaves room for the release
(the ball ramp's dead time and lag) so that the pack stays below its limit. A temperature that is
not a finite number counts as hot and keeps the last number read (it is also a fault,
``faults.implausible``). Stale temperatures need no handling here: an AxleState older than the
input timeout is a fault, and SAFE opens both clutches.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from eaxle_supervisor.params import ThermalParams


class Heat(NamedTuple):
    """One clutch's thermal state as the supervisor sees it."""

    temperature: float = 0.0  # the last pack temperature read, °C
    hot: bool = False


def update(heat: Heat, temperature: float, p: ThermalParams) -> Heat:
    """The new state after reading ``temperature`` (°C): hot from limit − leave margin down to limit − resume margin."""
    if not math.isfinite(temperature):  # hot, and the last number read is kept (the state stays finite)
        return Heat(heat.temperature, True)
    leave = p.temperature_limit - p.leave_margin
    resume = p.temperature_limit - p.resume_margin
    return Heat(temperature, temperature >= leave or (heat.hot and temperature > resume))
