"""The stick-slip boundary of a slipping cross-axle clutch (Mode 2A), from the linear model.

**The loop.** Sliding, the clutch torque is eq. 46, T_f = K_c μ_eq(Δω) F_N sgn Δω; about an operating
point it is T̄_f + c_f δΔω with the slope

    c_f = ∂T_f/∂Δω = K_c F_N μ_eq'(|Δω|),  μ_eq'(w) = −(μ_s − μ_k)(δ/ω_s) x^(δ−1) e^(−x^δ),  x = w/ω_s,

zero where the torque sits on T_c,max(slip). The Stribeck law only falls, so c_f ≤ 0: a negative
damper across the clutch. With the loop open (:func:`eaxle_plant.linearize.linearize` with
``slip_slope=(0, 0)``) let G(s) = Δω(s)/T_f(s) and Y = −G, the mobility the clutch sees (for the
passive driveline Re Y(iω) ≥ 0: the clutch's members absorb power). The closed loop's poles are the
roots of 1 + c_f Y(s) = 0; by the Nyquist criterion the first oscillatory instability appears when
−1/c_f reaches the real axis crossing of Y(iω) farthest right:

    c_crit = −1 / max{ Re Y(iω*) : Im Y(iω*) = 0, ω* ≥ 2π f_min },

at the frequency ω* of the mode the clutch excites. Modally, G(s) = Σ_k r_k/(s − λ_k) and the
feedback moves each pole to λ_k + c_f r_k to first order: mode k loses its damping σ_k = −Re λ_k
at c_k = σ_k / Re r_k ("the negative damping exceeds the damping of the mode": σ_k is the mode's
decay rate, −Re r_k its participation at the clutch). :func:`critical_slope` gives the exact c_crit,
:func:`modal_estimates` the per-mode c_k, :func:`critical_slope_eig` the same boundary from the
eigenvalues of A + c_f b cᵀ alone (no structure assumed).

**The boundary over (F_N, Δω)** is then closed form: unstable where c_f(F_N, Δω) < c_crit,

    F_N > F_N,crit(Δω) = c_crit / (K_c μ_eq'(|Δω|))   while   K_c μ_eq(Δω) F_N < T_c,max(slip),

and at a fixed F_N the unstable slip band solves x^(δ−1) e^(−x^δ) = q, q = |c_crit| ω_s/(K_c F_N (μ_s − μ_k) δ):
with y = x^δ and p = δ/(δ − 1), y = −W(−p q^p)/p on the principal branch (lower edge) and the
−1 branch (upper edge) of the Lambert W function, real while p q^p ≤ 1/e (for δ > 1; δ = 1 gives
x = −ln q, δ < 1 the single edge y = W(|p| q^p)/|p|).

Motions slower than ``f_min`` (1 Hz) are left out: with negative slope the vehicle's rolling (which
only drag resists) drifts as a real root at ≈ c_f·(k_1 − k_2)²/J_vehicle, which the speed control
handles; it is not a torsional oscillation.

:class:`StickSlipBoundary` tabulates c_crit over vehicle speed once; its methods are pure
arithmetic for a run-time guard (:func:`guard_calibration` the table such a guard ships, made
conservative for interpolation).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq
from scipy.special import lambertw

from eaxle_model.axle import AxleParams
from eaxle_model.friction import ClutchParams, mu_eq
from eaxle_plant.linearize import LinearModel, friction_slope, linearize, mu_slope, rolling_point
from eaxle_plant.simparams import SimParams

Array = NDArray[np.float64]

#: Slowest motion counted as torsional, Hz (the vehicle's rolling is slower).
F_MIN = 1.0
#: Fastest frequency searched for crossings, Hz (above every driveline mode without a lock).
F_MAX = 2000.0


@dataclasses.dataclass(frozen=True)
class Critical:
    """The critical slope of one clutch at one operating point."""

    slope: float  # c_crit, N·m·s/rad (negative; -inf: no crossing, the loop never turns unstable)
    frequency: float  # Hz of the crossing (the mode the clutch excites), nan without one


def residues(model: LinearModel, clutch: int) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """(λ_k, r_k) with G(s) = Δω(s)/T_f(s) = Σ_k r_k/(s − λ_k) for the open loop of ``clutch`` (1 or 2)."""
    b = model.b[:, model.inputs.index(f"t_f{clutch}")]
    c = model.c[model.outputs.index(f"clutch_slip_speed_c{clutch}")]
    values, vectors = np.linalg.eig(model.a)
    left = np.linalg.solve(vectors, b.astype(np.complex128))
    return values, (c @ vectors) * left


def mobility(model: LinearModel, clutch: int, freqs_hz: Array) -> NDArray[np.complex128]:
    """Y(i2πf) = −G(i2πf), the driveline's mobility at the clutch (module docstring)."""
    lam, r = residues(model, clutch)
    s = 2j * np.pi * np.asarray(freqs_hz, dtype=np.float64)
    return np.asarray(-(r[None, :] / (s[:, None] - lam[None, :])).sum(axis=1))


def critical_slope(model: LinearModel, clutch: int, f_min: float = F_MIN, f_max: float = F_MAX) -> Critical:
    """c_crit from the crossings of Y(iω) with the real axis (module docstring), ``model`` with the loop open."""
    lam, r = residues(model, clutch)

    def y(f: float) -> complex:
        return complex(-(r / (2j * np.pi * f - lam)).sum())

    freqs = np.geomspace(f_min, f_max, int(200 * math.log10(f_max / f_min)) + 1)
    values = mobility(model, clutch, freqs)
    best = Critical(-math.inf, math.nan)
    for k in np.nonzero(np.sign(values.imag[:-1]) != np.sign(values.imag[1:]))[0]:
        f = float(brentq(lambda q: y(q).imag, freqs[k], freqs[k + 1], xtol=1e-10, rtol=1e-12))
        re = y(f).real
        if re > 0.0 and -1.0 / re > best.slope:
            best = Critical(-1.0 / re, f)
    return best


def torsional_growth(a: Array, f_min: float = F_MIN) -> float:
    """Largest real part among the eigenvalues faster than 2π·f_min (1/s; > 0: a torsional instability)."""
    values = np.linalg.eigvals(a)
    fast = values[np.abs(values) >= 2.0 * np.pi * f_min]
    return float(fast.real.max()) if fast.size else -math.inf


def critical_slope_eig(
    model: LinearModel, clutch: int, f_min: float = F_MIN, lowest: float = -1.0e4, rtol: float = 1e-9
) -> float:
    """c_crit from the eigenvalues of A + c b cᵀ alone: the least negative c with a torsional instability.

    Scans c from −1e-6 down to ``lowest`` (geometric), then bisects the first sign change of
    :func:`torsional_growth`; -inf if none.
    """

    def growth(c: float) -> float:
        return torsional_growth(model.closed_on_clutch(clutch, c), f_min)

    grid = -np.geomspace(1.0e-6, -lowest, 400)
    stable = 0.0
    for c in grid:
        if growth(float(c)) > 0.0:
            lo, hi = stable, float(c)
            while abs(hi - lo) > rtol * abs(hi):
                mid = 0.5 * (lo + hi)
                lo, hi = (lo, mid) if growth(mid) > 0.0 else (mid, hi)
            return hi
        stable = float(c)
    return -math.inf


@dataclasses.dataclass(frozen=True)
class ModalEstimate:
    """First-order critical slope c_k = σ_k/Re r_k of one oscillatory mode."""

    eigenvalue: complex
    slope: float  # N·m·s/rad, negative; -inf when the clutch does not damp the mode


def modal_estimates(model: LinearModel, clutch: int, f_min: float = F_MIN) -> list[ModalEstimate]:
    """Each oscillatory mode's c_k (module docstring), the mode the clutch excites first."""
    lam, r = residues(model, clutch)
    out = []
    for lam_k, r_k in zip(lam, r, strict=True):
        if lam_k.imag <= 0.0 or abs(lam_k) < 2.0 * np.pi * f_min:
            continue
        # a pair's residues are conjugate: the pole pair moves by c·r_k and c·r̄_k
        slope = -lam_k.real / r_k.real if r_k.real < 0.0 else -math.inf
        out.append(ModalEstimate(complex(lam_k), float(slope)))
    return sorted(out, key=lambda e: -e.slope)


# ---- the boundary over (F_N, Δω), closed form ---------------------------------------------------
def capacity_force(c: ClutchParams, slip: float) -> float:
    """F_N at which the sliding torque reaches T_c,max(slip) (beyond, c_f = 0), N."""
    mu = mu_eq(abs(slip), c.mu_static, c.mu_kinetic, c.stribeck_speed, c.stribeck_exponent)
    return c.capacity_slip / (c.torque_coefficient * mu)


def critical_normal_force(axle: AxleParams, critical: float, slip: float) -> float:
    """F_N,crit(Δω) = c_crit/(K_c μ_eq'(|Δω|)), N (inf where the law is flat)."""
    per_newton = axle.clutch.torque_coefficient * mu_slope(axle, abs(slip))
    if per_newton == 0.0 or not math.isfinite(critical):  # flat (or underflowing) far from stick
        return math.inf
    return float(critical / per_newton)


def slip_band(axle: AxleParams, critical: float, normal_force: float) -> tuple[float, float] | None:
    """The unstable |Δω| interval (rad/s) at ``normal_force``: Lambert W edges, raised to the capacity edge.

    None when no slip speed is unstable at this force (module docstring).
    """
    c = axle.clutch
    if not math.isfinite(critical) or normal_force <= 0.0:
        return None
    d, ws = c.stribeck_exponent, c.stribeck_speed
    q = -critical * ws / (c.torque_coefficient * normal_force * (c.mu_static - c.mu_kinetic) * d)
    if d > 1.0:
        p = d / (d - 1.0)
        arg = -p * q**p
        if arg < -1.0 / math.e:
            return None
        lo = (-lambertw(arg, 0).real / p) ** (1.0 / d) * ws
        hi = (-lambertw(arg, -1).real / p) ** (1.0 / d) * ws if arg < 0.0 else math.inf
    elif d == 1.0:
        if q >= 1.0:
            return None
        lo, hi = 0.0, -math.log(q) * ws
    else:
        p = d / (d - 1.0)
        lo, hi = 0.0, (lambertw(-p * q**p, 0).real / -p) ** (1.0 / d) * ws
    # below the capacity edge the torque is saturated (no slope): K_c μ_eq F_N ≥ T_c,max(slip)
    share = (c.capacity_slip / (c.torque_coefficient * normal_force) - c.mu_kinetic) / (c.mu_static - c.mu_kinetic)
    if share <= 0.0:
        return None
    if share < 1.0:
        lo = max(lo, (-math.log(share)) ** (1.0 / d) * ws)
    return (lo, hi) if hi > lo else None


def unstable_at(axle: AxleParams, critical: float, normal_force: float, slip: float) -> bool:
    """Whether (F_N, Δω) lies in the unstable region: c_f(F_N, Δω) < c_crit."""
    return friction_slope(axle, normal_force, slip) < critical


# ---- a table over vehicle speed, for a run-time guard ------------------------------------------
def straight_speed(axle: AxleParams, sim: SimParams, slip: float) -> float:
    """Vehicle speed at which 2A slips at |Δω| running straight: |Δω| R_w/(|k_d − k_o| i_w), m/s."""
    r = axle.ratios
    return abs(slip) * sim.vehicle.wheel_radius / (abs(r.k_d - r.k_o) * r.i_w)


def open_loop(axle: AxleParams, sim: SimParams, speed: float, clutch: int = 1) -> LinearModel:
    """The 2A model of ``clutch`` running straight at ``speed`` with the friction loop open."""
    config = f"2A:C{clutch}"
    op = rolling_point(axle, sim, speed, config, normal_force=1.0)
    return linearize(axle, sim, op, config, slip_slope=(0.0, 0.0))


@dataclasses.dataclass(frozen=True)
class StickSlipBoundary:
    """c_crit of one clutch tabulated over vehicle speed, with the closed-form boundary on top.

    Pure arithmetic after construction (one interpolation and a few exponentials per call).
    """

    axle: AxleParams
    clutch: int
    speeds: Array  # m/s, increasing
    critical: Array  # c_crit per speed, N·m·s/rad
    frequency: Array  # Hz of the excited mode per speed

    def critical_slope(self, speed: float) -> float:
        """c_crit at ``speed`` (m/s), interpolated, held beyond the table."""
        return float(np.interp(abs(speed), self.speeds, self.critical))

    def slope_ratio(self, normal_force: float, slip: float, speed: float) -> float:
        """c_f/c_crit: ≥ 1 inside the unstable region, 0 where the friction law is flat or saturated."""
        return friction_slope(self.axle, normal_force, slip) / self.critical_slope(speed)

    def unstable(self, normal_force: float, slip: float, speed: float, margin: float = 0.0) -> bool:
        """Whether (F_N, Δω) at ``speed`` is unstable, or within ``margin`` (a fraction of c_crit) of it."""
        return self.slope_ratio(normal_force, slip, speed) >= 1.0 - margin

    def max_normal_force(self, slip: float, speed: float, margin: float = 0.0) -> float:
        """Largest F_N at slip Δω whose slope stays ``margin`` inside c_crit, N (inf: any force)."""
        limit = critical_normal_force(self.axle, (1.0 - margin) * self.critical_slope(speed), slip)
        return limit if limit < capacity_force(self.axle.clutch, slip) else math.inf

    def slip_band(self, normal_force: float, speed: float, margin: float = 0.0) -> tuple[float, float] | None:
        """The unstable |Δω| interval at F_N (rad/s), widened by ``margin``; None if none."""
        return slip_band(self.axle, (1.0 - margin) * self.critical_slope(speed), normal_force)


def boundary_table(
    axle: AxleParams, sim: SimParams, clutch: int = 1, speeds: ArrayLike | None = None
) -> StickSlipBoundary:
    """c_crit of ``clutch`` over straight-running ``speeds`` (m/s; default 0.1–45 m/s)."""
    grid = np.asarray(speeds if speeds is not None else np.geomspace(0.1, 45.0, 40), dtype=np.float64)
    crits = [critical_slope(open_loop(axle, sim, float(v), clutch), clutch) for v in grid]
    return StickSlipBoundary(
        axle=axle,
        clutch=clutch,
        speeds=grid,
        critical=np.array([c.slope for c in crits]),
        frequency=np.array([c.frequency for c in crits]),
    )


def guard_calibration(
    axle: AxleParams, sim: SimParams, speeds: ArrayLike, clutch: int = 1, resolution: float = 0.1
) -> Array:
    """c_crit at ``speeds`` (m/s, increasing) made safe to interpolate linearly, for a run-time guard.

    Node i holds the least negative c_crit over [v_(i−1), v_(i+1)] (sampled every ``resolution``
    m/s), so on every interval [v_i, v_(i+1)] the interpolant lies at or above the largest c_crit
    there: a guard that keeps c_f above it keeps every speed of the interval stable.
    """
    nodes = np.asarray(speeds, dtype=np.float64)
    fine = np.arange(nodes[0], nodes[-1] + 0.5 * resolution, resolution)
    crit = boundary_table(axle, sim, clutch, np.union1d(fine, nodes))
    out = np.empty(nodes.size)
    for i in range(nodes.size):
        lo, hi = nodes[max(i - 1, 0)], nodes[min(i + 1, nodes.size - 1)]
        inside = (crit.speeds >= lo) & (crit.speeds <= hi)
        out[i] = crit.critical[inside].max()
    return out


@dataclasses.dataclass(frozen=True)
class StickSlipMap:
    """The region over a (Δω, F_N) grid: closed form and eigenvalues, on straight running."""

    slips: Array  # |Δω|, rad/s
    normal_forces: Array  # N
    critical: Array  # c_crit at each slip's straight-running speed
    growth: Array  # (n_force, n_slip): largest torsional Re λ of the closed loop, 1/s
    closed_form: NDArray[np.bool_]  # (n_force, n_slip): c_f < c_crit
    boundary: Array  # F_N,crit per slip (inf where flat)
    capacity: Array  # F_N of the capacity edge per slip


def stickslip_map(
    axle: AxleParams,
    sim: SimParams,
    slips: ArrayLike,
    normal_forces: ArrayLike,
    clutch: int = 1,
    speed: float | None = None,
) -> StickSlipMap:
    """The unstable region over the grid; each slip at its straight-running speed, or all at ``speed``."""
    w = np.asarray(slips, dtype=np.float64)
    f = np.asarray(normal_forces, dtype=np.float64)
    growth = np.zeros((f.size, w.size))
    closed = np.zeros((f.size, w.size), dtype=bool)
    crit = np.zeros(w.size)
    for j, slip in enumerate(w):
        v = speed if speed is not None else straight_speed(axle, sim, slip)
        model = open_loop(axle, sim, v, clutch)
        crit[j] = critical_slope(model, clutch).slope
        for i, fn in enumerate(f):
            c_f = friction_slope(axle, float(fn), float(slip))
            growth[i, j] = torsional_growth(model.closed_on_clutch(clutch, c_f))
            closed[i, j] = c_f < crit[j]
    return StickSlipMap(
        slips=w,
        normal_forces=f,
        critical=crit,
        growth=growth,
        closed_form=closed,
        boundary=np.array([critical_normal_force(axle, c, s) for c, s in zip(crit, w, strict=True)]),
        capacity=np.array([capacity_force(axle.clutch, float(s)) for s in w]),
    )
