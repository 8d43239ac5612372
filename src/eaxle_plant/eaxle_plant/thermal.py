"""Clutch heat: a lumped thermal model per wet clutch pack, heated by its slip power (eq. 48).

The paper records P_slip "only for energy accounting; no thermal submodel is included" (§4.4).
Here each pack (plates, hub, basket and the oil held between them) is one heat capacity C that the
clutch's dissipation heats and a heat-transfer conductance hA cools to the axle's oil:

    C Ṫ = P_slip − hA (T − T_oil)

With P_slip held over a plant step (the clutch's dissipation over the step divided by h, so that
the heat in is exactly the slip energy), the step is exact: with τ = C/hA and T_∞ = T_oil + P/hA,
T⁺ = T_∞ + (T − T_∞) e^{−h/τ}, and the heat rejected over the step is
∫ hA (T − T_oil) dt = hA [(T_∞ − T_oil) h + (T − T_∞) τ (1 − e^{−h/τ})]. Heat in = C ΔT + heat
rejected, to round-off (``test_thermal.py``). :func:`pack_step` is compiled into the plant kernel
from this source.
"""

from __future__ import annotations

import math

from eaxle_params.schema import schema, spec


@schema
class ClutchThermalParams:
    """One wet multi-plate clutch pack (both packs alike); values and sources in config/sim.yaml."""

    heat_capacity: float = spec("J/K", "C, heat capacity of one pack (plates, hub, basket, its oil)", 1.0, 1.0e5)
    heat_transfer: float = spec("W/K", "hA, conductance from the pack to the axle oil", 0.1, 1.0e4)
    oil_temperature: float = spec("°C", "T_oil, axle oil (sump) temperature the packs reject heat to", -40.0, 200.0)
    initial_temperature: float = spec("°C", "pack temperature at the start of a run", -40.0, 300.0)

    @property
    def time_constant(self) -> float:
        """τ = C/hA, s."""
        return self.heat_capacity / self.heat_transfer


def pack_step(
    temperature: float, power: float, oil: float, conductance: float, capacity: float, h: float
) -> tuple[float, float]:
    """(T after h, heat rejected over h) of a pack at ``temperature`` heated by ``power`` held over h."""
    tau = capacity / conductance
    share = -math.expm1(-h / tau)  # 1 − e^{−h/τ}
    steady = oil + power / conductance
    rejected = conductance * ((steady - oil) * h + (temperature - steady) * tau * share)
    return steady + (temperature - steady) * (1.0 - share), rejected


def steady_temperature(p: ClutchThermalParams, power: float) -> float:
    """T_∞ = T_oil + P/hA: where a pack settles under a constant slip power, °C."""
    return p.oil_temperature + power / p.heat_transfer


def time_to(p: ClutchThermalParams, power: float, temperature: float) -> float:
    """Time for a pack at its initial temperature to reach ``temperature`` under a constant ``power``, s.

    ``math.inf`` when the pack settles before it gets there.
    """
    start, steady = p.initial_temperature, steady_temperature(p, power)
    if temperature == start:
        return 0.0
    fraction = (temperature - start) / (steady - start) if steady != start else math.inf
    return -p.time_constant * math.log1p(-fraction) if 0.0 < fraction < 1.0 else math.inf
