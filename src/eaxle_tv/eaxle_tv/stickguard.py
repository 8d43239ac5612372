"""The stick-slip guard: Mode 2A's clutch kept outside the predicted unstable region, with a margin.

A sliding clutch's torque falls with its slip speed (the Stribeck law of eq. 46), a negative damper
c_f = K_c F_N μ_eq'(|Δω_c|) across the clutch; where it exceeds what the drive line damps,
c_f < c_crit(v_x), Mode 2A turns into stick-slip (``eaxle_plant.stickslip``; src/eaxle_plant/README.md,
"Torsional modes and the stick-slip boundary"). The paper's design objective (§4.4, §6) is that 2A stays away from that
static-to-kinetic transition. c_f grows with F_N, so at a given (Δω_c, v_x) the region is
F_N > F_N,crit = c_crit/(K_c μ_eq'); the guard caps the clutch torque the allocator may give to

    |T_c| ≤ K_c μ_eq(Δω_c) F_N,lim,   F_N,lim = (1 − margin)·c_crit(v_x)/(K_c μ_eq'(|Δω_c|)),

so the Stribeck slope keeps ``margin`` of c_crit in reserve (no limit where F_N,lim lies beyond
the torque-capacity edge, where the slope is zero), and to nothing below the slip of the law's
steepest fall (:meth:`StickGuard.torque_limit`). The allocator then solves with that capacity,
so the motors make up what the clutch no longer moves (eq. 15), instead of the command being
clipped after the fact.

c_crit(v_x) is a calibration (``speeds``, ``critical_slope``): the drive line's own property,
computed from the plant's linear model by :func:`eaxle_plant.stickslip.guard_calibration`, which
makes the linear interpolation conservative. The friction law is the axle's (``axle.yaml``), so a
pack with another law gets its own region from the same table. Above ``slip_ceiling`` no
F_N ≤ F_N,max is unstable at any calibrated speed: one comparison and no limit, which is every
step of the shipped Scenario II runs (2A slips at ≈ 125 rad/s there). Disabled, the guard never
limits.
"""

from __future__ import annotations

import math

import numpy as np

from eaxle_model.axle import AxleParams
from eaxle_model.friction import slip_torque_of
from eaxle_params.schema import ParameterError, schema, spec
from eaxle_plant.stickslip import StickSlipBoundary

#: Normal forces scanned for the slip ceiling, per N of F_N,max.
_CEILING_FORCES = np.linspace(1.0e-3, 1.0, 400)


@schema
class StickGuardParams:
    """The allocator's stick-slip guard and its calibration."""

    enabled: bool = spec("1", "cap the Mode 2A clutch torque so that (F_N, Δω_c) stays outside the stick-slip region")
    margin: float = spec(
        "1", "share of c_crit kept in reserve: the Stribeck slope stays above (1 − margin)·c_crit", 0.0, 0.95
    )
    speeds: tuple[float, ...] = spec("m/s", "vehicle speeds of the c_crit calibration, increasing", 0.0, 200.0)
    critical_slope: tuple[float, ...] = spec(
        "N·m·s/rad", "c_crit per speed: the negative clutch damping the drive line tolerates", -1.0e6, -1.0e-9
    )

    def __post_init__(self) -> None:
        if len(self.speeds) < 2 or len(self.speeds) != len(self.critical_slope):
            raise ParameterError(
                f"stick_guard: speeds ({len(self.speeds)}) and critical_slope ({len(self.critical_slope)}) "
                "must be lists of the same length, at least 2"
            )
        if any(b <= a for a, b in zip(self.speeds[:-1], self.speeds[1:], strict=True)):
            raise ParameterError(f"stick_guard.speeds must increase strictly, got {list(self.speeds)}")


class StickGuard:
    """``torque_limit(Δω_c, v_x)``: the largest |T_c| that keeps 2A outside the region (module docstring)."""

    def __init__(self, axle: AxleParams, params: StickGuardParams) -> None:
        self.params = params
        self.clutch = axle.clutch
        crit = np.array(params.critical_slope, dtype=np.float64)
        self.boundary = StickSlipBoundary(
            axle=axle, clutch=1, speeds=np.array(params.speeds, dtype=np.float64), critical=crit,
            frequency=np.full(crit.size, math.nan),
        )  # fmt: skip
        self.slip_ceiling = self._ceiling() if params.enabled else 0.0
        d = axle.clutch.stribeck_exponent
        self.steepest_slip = ((d - 1.0) / d) ** (1.0 / d) * axle.clutch.stribeck_speed if d > 1.0 else 0.0

    def _ceiling(self) -> float:
        """An upper bound of the unstable |Δω_c| at any F_N ≤ F_N,max and calibrated speed, rad/s.

        The band's upper edge grows with F_N and with c_crit toward zero, so the least negative
        calibration value and a fine scan of F_N give it; 10 % on top covers the scan's step.
        """
        speed = float(self.boundary.speeds[int(np.argmax(self.boundary.critical))])
        edges = [
            band[1]
            for f in _CEILING_FORCES * self.clutch.normal_force_max
            if (band := self.boundary.slip_band(float(f), speed, self.params.margin)) is not None
        ]
        return 1.1 * max(edges) if edges else 0.0

    def torque_limit(self, slip: float, v_x: float) -> float:
        """Largest |T_c| (N·m) of the 2A clutch slipping at Δω_c = ``slip`` at ``v_x``; inf: no limit (or disabled).

        Zero below ``steepest_slip``, the slip of the friction law's steepest fall
        (ω_s ((δ − 1)/δ)^(1/δ)): on the rising side of |μ_eq'| a clutch sits between stick and its
        most negative damping, within a fraction of ω_s of both, where the linear margin does not hold
        (a run there sticks at any force that transmits torque).
        """
        if abs(slip) >= self.slip_ceiling:
            return math.inf
        if abs(slip) < self.steepest_slip:
            return 0.0
        force = self.boundary.max_normal_force(slip, v_x, self.params.margin)
        return math.inf if force == math.inf else abs(slip_torque_of(self.clutch, force, slip))
