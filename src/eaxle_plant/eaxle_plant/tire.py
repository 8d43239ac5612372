"""Tire parameters: Pacejka Magic Formula with the transient (relaxation-length) slip model.

The force law itself is compiled in :mod:`eaxle_plant.kernel` (``tire_forces``); this module holds
the parameters and the peak of the pure-slip curve, which the combined-slip method needs.

- Pure slip (Pacejka 2012, eq. 4.49): F = D sin(C atan(Bx − E(Bx − atan Bx))), D = μ F_z, with
  the load dependence of the friction μ(F_z) = μ_road (1 + p_D (F_z − F_z0)/F_z0) (Pacejka's
  p_Dx2/p_Dy2 with df_z = (F_z − F_z0)/F_z0, one coefficient for both directions).
  The road's μ scales the peak while the slip stiffnesses K = B·C·D stay those of the tire
  (Pacejka's similarity for friction, 2012 §4.3.2): B = K/(C·D), so the peak slip moves with μ.
- Slip stiffnesses: longitudinal K_x = c_x F_z; cornering K_y = p_Ky1 F_z0 sin(2 atan(F_z/(p_Ky2 F_z0)))
  (MF 5.2's load dependence, Pacejka 2012 eq. 4.E25), concave in F_z, so lateral load transfer
  lowers an axle's cornering stiffness.
- Combined slip by normalized slip (Pacejka 2012 §4.3.2, after Brach & Brach): s_x = κ/κ_peak,
  s_y = tan α/α_peak, s = |(s_x, s_y)|; F_x = F_x0(s κ_peak)·s_x/s, F_y = F_y0(s α_peak)·s_y/s.
  The resultant never exceeds μ F_z.
- Transient slip (Pacejka 2012 §7.2): contact deflections u, v obey
  u̇ = −V_sx − |V_x| u/σ_κ, v̇ = −V_sy − |V_x| v/σ_α; κ' = u/σ_κ, tan α' = v/σ_α. Well posed at
  V_x = 0 (a launch from standstill), with the low-speed damping k_Vlow (faded out by a half cosine
  below V_low) and the deflections bounded at |κ'|, |tan α'| ≤ slip_limit (the patch slides).
"""

from __future__ import annotations

import math

from scipy.optimize import brentq

from eaxle_params.schema import schema, spec


@schema
class TireParams:
    """One tire model for all four wheels (the road's μ comes per wheel from the scenario)."""

    long_stiffness: float = spec("1", "c_x = K_x/F_z, longitudinal slip stiffness per unit load", 1.0, 100.0)
    cornering_coefficient: float = spec("1/rad", "p_Ky1 of K_y = p_Ky1 F_z0 sin(2 atan(F_z/(p_Ky2 F_z0)))", 1.0, 200.0)
    cornering_load_ratio: float = spec("1", "p_Ky2: the load, in F_z0, of the largest cornering stiffness", 0.5, 10.0)
    nominal_load: float = spec("N", "F_z0, nominal tire load", 50.0, 20000.0)
    shape_long: float = spec("1", "C_x, longitudinal shape factor (> 1: a peak)", 1.05, 1.99)
    shape_lat: float = spec("1", "C_y, lateral shape factor (> 1: a peak)", 1.05, 1.99)
    curvature_long: float = spec("1", "E_x, longitudinal curvature factor", -5.0, 0.99)
    curvature_lat: float = spec("1", "E_y, lateral curvature factor", -5.0, 0.99)
    friction_load_sensitivity: float = spec(
        "1", "p_D: the tire's friction is μ·(1 + p_D·(F_z − F_z0)/F_z0) (Pacejka's p_Dx2, p_Dy2; 0: none)", -0.5, 0.5
    )
    relaxation_long: float = spec("m", "σ_κ, longitudinal relaxation length", 0.005, 2.0)
    relaxation_lat: float = spec("m", "σ_α, lateral relaxation length", 0.005, 2.0)
    low_speed_damping: float = spec("N·s/m", "k_Vlow0, contact damping at standstill", 0.0, 1.0e5)
    low_speed: float = spec("m/s", "V_low, speed below which the low-speed damping acts", 0.01, 20.0)
    slip_limit: float = spec("1", "bound on the transient slips |κ'| and |tan α'| (sliding patch)", 0.1, 10.0)


def peak_input(c: float, e: float) -> float:
    """Bx of the pure-slip peak: C·atan(Bx − E(Bx − atan Bx)) = π/2 (needs C > 1, E < 1).

    The left side is increasing in Bx for E < 1, so the root is unique.
    """
    target = math.tan(math.pi / (2.0 * c))

    def excess(y: float) -> float:
        return (1.0 - e) * y + e * math.atan(y) - target

    hi = 1.0
    while excess(hi) < 0.0:
        hi *= 2.0
    return float(brentq(excess, 0.0, hi, xtol=1e-15, rtol=1e-15))
