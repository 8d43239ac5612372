"""The static mapping inverted: (T_Σ*, ΔT_w*) → (T_mL*, T_mR*, T_c*) (paper §3.2–3.4).

Traction only: 0 ≤ T_m ≤ T_lim(ω_m) per side (:mod:`eaxle_model.envelope` at the current motor
speeds), 0 ≤ T_wL ≤ T_wL,max and 0 ≤ T_wR ≤ T_wR,max (the traction control's slip limits,
:mod:`eaxle_tv.traction`; none: ∞). The priority is the paper's boundary definition (§3.3): first the
T_Σ nearest T_Σ*; at that T_Σ the ΔT_w nearest ΔT_w* (the largest |ΔT_w| toward the request when
the request is out of reach); among the remaining solutions the least |T_c| (least slip loss).
An infeasible request thus gets the nearest feasible point in that lexicographic order.

Mode by mode:

* Mode 1 (and a coupled mode without a valid clutch): T_c = 0, eq. 20.
* Mode 2A: one clutch slipping; its T_c has the sign the slip direction allows
  (:func:`eaxle_model.statics.transfer_sign`) and |T_c| ≤ min(T_c,max(slip), K_c μ_eq(Δω_c) F_N,max)
  (eq. 46); none at all below ``slip_speed_min``, where the direction is not known.
* Mode 2B: one clutch locked, the design case of §3.4: the wheel that the lock overdrives (the
  right one for C1) is on low adhesion and carries no torque, so T_Σ sits on the high-adhesion
  wheel, T_w,hi = i_w (T_m,hi + λ T_m,lo) (eq. 34). Both motors work toward their limits, the
  overdriven side last (least lock torque), with |T_c| = T_m,lo/κ_o ≤ T_c,max(lock).
* Mode 3 and SAFE: no motor torque; in SAFE the node ramps the previous commands down
  (:meth:`Allocator.ramp_to_zero`) instead of stepping them.

The solver works in the frame of the active clutch: the "driving" side is the one whose split
ring the clutch holds (left for C1), ``u = i_w T_m`` of that side, ``v = i_w T_m`` of the other,
T_w,drv = u − k_1 c, T_w,oth = v + k_2 c (eq. 15); C2 is the mirror image (eq. 15 with L and R
swapped, ΔT_w → −ΔT_w). For a fixed c the feasible (T_w,drv, T_w,oth) form a rectangle whose
bounds are minima (upper) and maxima (lower) of affine functions of c, so each stage is a
one-dimensional problem in c with a concave piecewise-linear objective, its optimum at an end of an
interval or at a kink: the closed forms below, which the tests hold equal to ``scipy.optimize.linprog``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from eaxle_model.axle import AxleParams
from eaxle_model.envelope import torque_limit
from eaxle_model.friction import slip_torque_of
from eaxle_model.modes import Clutch, Mode
from eaxle_model.statics import transfer_sign
from eaxle_params.schema import schema, spec
from eaxle_tv.clip import clip


@schema
class AllocatorParams:
    """Allocator settings beyond the axle design."""

    slip_speed_min: float = spec(
        "rad/s",
        "below this |Δω_c| a Mode 2A clutch is given no torque (its direction is unknown near stick)",
        0.0,
        100.0,
    )


#: Mode and clutch groups of the hot path (an enum member lookup costs more than the test itself).
_NO_TRACTION = (Mode.SAFE, Mode.MODE_3)
_COUPLED = (Mode.MODE_2A, Mode.MODE_2B)
_CLUTCHES = (Clutch.C1, Clutch.C2)
_LOCK = Mode.MODE_2B
_C2 = Clutch.C2


class Allocation(NamedTuple):
    """One allocation: commands and what they realize in the static mapping."""

    t_m_left: float  # T_mL*, N·m (≥ 0)
    t_m_right: float  # T_mR*, N·m (≥ 0)
    t_c1: float  # T_c of C1 in the static-mapping sign (positive moves torque left → right), N·m
    t_c2: float  # T_c of C2 in the static-mapping sign (positive moves torque right → left), N·m
    t_sum: float  # T_Σ the commands realize (eq. 18), N·m
    delta_tw: float  # ΔT_w the commands realize (eq. 19), N·m
    t_sum_saturated: bool  # T_Σ* could not be met
    delta_tw_saturated: bool  # ΔT_w* could not be met at the realized T_Σ

    @property
    def saturated(self) -> bool:
        """The request (T_Σ*, ΔT_w*) could not be met."""
        return self.t_sum_saturated or self.delta_tw_saturated


Line = tuple[float, float]  # α + β·c, N·m, as a function of the clutch torque c


def max_of_min(lines: tuple[Line, ...], lo: float, hi: float) -> float:
    """max over c ∈ [lo, hi] of min_i(α_i + β_i c): a concave piecewise-linear function, so at an end or a kink.

    Lines with an infinite α (an absent traction limit) never bind and are left out.
    """
    finite = [line for line in lines if line[0] < math.inf]
    if hi <= lo:  # a single point (Mode 1: c = 0)
        return _min_at(finite, lo)
    best = max(_min_at(finite, lo), _min_at(finite, hi))
    n = len(finite)
    for i in range(n):
        a1, b1 = finite[i]
        for j in range(i + 1, n):
            a2, b2 = finite[j]
            if b1 != b2:
                c = (a2 - a1) / (b1 - b2)
                if lo < c < hi:
                    value = _min_at(finite, c)
                    if value > best:
                        best = value
    return best


def _min_at(lines: list[Line], c: float) -> float:
    """min_i(α_i + β_i c)."""
    out = math.inf
    for al, be in lines:
        v = al + be * c
        if v < out:
            out = v
    return out


def clutch_interval(
    a: float, b: float, k1: float, k2: float, c_lo: float, c_hi: float, w_drv: float, w_oth: float
) -> tuple[float, float]:
    """The c for which the wheel-torque box 0 ≤ T_w,drv ≤ w_drv, 0 ≤ T_w,oth ≤ w_oth is not empty.

    T_w,drv = u − k_1 c ∈ [max(0, −k_1 c), min(w_drv, a − k_1 c)] and T_w,oth = v + k_2 c ∈
    [max(0, k_2 c), min(w_oth, b + k_2 c)] (eq. 15 with 0 ≤ u ≤ a, 0 ≤ v ≤ b); always holds c = 0.
    """
    return max(c_lo, -w_drv / k1, -b / k2), min(c_hi, a / k1, w_oth / k2)


def t_sum_max(
    a: float, b: float, k1: float, k2: float, c_lo: float, c_hi: float, w_drv: float = math.inf, w_oth: float = math.inf
) -> float:
    """Largest T_Σ = max_c min(w_drv, a − k_1 c) + min(w_oth, b + k_2 c) (eq. 18 with every upper bound).

    Without traction limits (w = ∞) that is both motors at their limits and the clutch at its most
    negative torque, a + b + (k_1 − k_2)·min(−c_lo, b/k_2); a traction limit on one wheel lets the
    clutch move motor torque to the other one.
    """
    lo, hi = clutch_interval(a, b, k1, k2, c_lo, c_hi, w_drv, w_oth)
    lines = ((w_drv + w_oth, 0.0), (w_drv + b, k2), (a + w_oth, -k1), (a + b, k2 - k1))
    return max_of_min(lines, lo, hi)


def delta_tw_range(
    a: float,
    b: float,
    k1: float,
    k2: float,
    c_lo: float,
    c_hi: float,
    s: float,
    w_drv: float = math.inf,
    w_oth: float = math.inf,
) -> tuple[float, float]:
    """(min, max) of ΔT_w,frame = T_w,drv − T_w,oth at T_Σ = s over the feasible c.

    For a fixed c the wheel torques lie in a box with bounds L_drv = max(0, −k_1 c), U_drv =
    min(w_drv, a − k_1 c), L_oth = max(0, k_2 c), U_oth = min(w_oth, b + k_2 c); T_Σ = s is feasible
    for the c with L_drv + L_oth ≤ s ≤ U_drv + U_oth, an interval, and there ΔT_w reaches
    max(2L_drv − s, s − 2U_oth) … min(2U_drv − s, s − 2L_oth): convex and concave piecewise-linear
    in c, extreme at an end of the interval or a kink (:func:`max_of_min`). Without traction limits
    the maximum is min(2a − s, s) at c = 0 (eq. 23) and, with c = (2T_0 − s)/(k_1 − k_2), the
    minimum −G_tv(2T_0 − s) (eq. 26). Returns (inf, −inf) if no c is feasible.
    """
    dk = k1 - k2
    c0, c1 = clutch_interval(a, b, k1, k2, c_lo, c_hi, w_drv, w_oth)
    lo = max(c0, -s / k1, (s - w_drv - b) / k2)
    hi = min(c1, s / k2, (a + w_oth - s) / k1, (a + b - s) / dk)
    if lo > hi:
        tol = 1e-12 * (a + b + 1.0) / k2  # rounding at the end of the T_Σ range
        if lo - hi > tol:
            return math.inf, -math.inf
        lo = hi = 0.5 * (lo + hi)
    d_hi = max_of_min(((2.0 * w_drv - s, 0.0), (2.0 * a - s, -2.0 * k1), (s, 0.0), (s, -2.0 * k2)), lo, hi)
    d_lo = -max_of_min(((s, 0.0), (s, 2.0 * k1), (2.0 * w_oth - s, 0.0), (2.0 * b - s, 2.0 * k2)), lo, hi)
    return d_lo, d_hi


def least_clutch_torque(
    a: float, b: float, k1: float, k2: float, c_lo: float, c_hi: float, s: float, d: float
) -> tuple[float, float, float]:
    """(u, v, c) realizing T_Σ = s, ΔT_w,frame = d with the least |c| (the third priority).

    With the wheel torques fixed, u = T_w,drv + k_1 c ∈ [0, a] and v = T_w,oth − k_2 c ∈ [0, b]
    bound c to an interval; its point nearest zero is the answer.
    """
    w_drv = 0.5 * (s + d)
    w_oth = 0.5 * (s - d)
    lo = max(c_lo, -w_drv / k1, (w_oth - b) / k2)
    hi = min(c_hi, (a - w_drv) / k1, w_oth / k2)
    c = clip(0.0, lo, hi)
    u = clip(w_drv + k1 * c, 0.0, a)
    v = clip(w_oth - k2 * c, 0.0, b)
    return u, v, c


def solve_frame(
    a: float,
    b: float,
    k1: float,
    k2: float,
    c_lo: float,
    c_hi: float,
    s_req: float,
    d_req: float,
    w_drv: float = math.inf,
    w_oth: float = math.inf,
) -> tuple[float, float, float, float, float]:
    """Lexicographic allocation in the clutch frame: (u, v, c, s, d) for the request (s_req, d_req).

    ``w_drv``, ``w_oth``: the traction limits on the two wheels' torques (∞: none).
    """
    s = clip(s_req, 0.0, t_sum_max(a, b, k1, k2, c_lo, c_hi, w_drv, w_oth))
    lo, hi = delta_tw_range(a, b, k1, k2, c_lo, c_hi, s, w_drv, w_oth)
    d = clip(d_req, lo, hi)
    u, v, c = least_clutch_torque(a, b, k1, k2, c_lo, c_hi, s, d)
    return u, v, c, s, d


def solve_lock_frame(
    a: float, b: float, lam: float, k2: float, cap: float, s_req: float, w_drv: float = math.inf
) -> tuple[float, float, float]:
    """Mode 2B in the clutch frame, T_w,oth = 0 (eq. 34): (u, v, c) for T_Σ* = s_req.

    T_w,drv = u + λ v with c = −v/k_2; |c| ≤ cap bounds v ≤ k_2·cap, the traction limit ``w_drv``
    bounds T_w,drv. The driving side's motor goes first (no lock torque), the overdriven side's
    adds λ times its own.
    """
    v_max = min(b, k2 * cap)
    s = clip(s_req, 0.0, min(a + lam * v_max, w_drv))
    v = clip((s - a) / lam, 0.0, v_max)
    u = min(s - lam * v, a)
    return u, v, -v / k2


class Allocator:
    """Allocation for the mode and clutch the supervisor chose, at the current motor speeds."""

    def __init__(self, axle: AxleParams, params: AllocatorParams) -> None:
        self._axle = axle
        self._r = axle.ratios
        self._i_w = self._r.i_w
        self._k1 = self._r.k1
        self._k2 = self._r.k2
        self._lam = self._r.lam
        m = axle.motor
        self._envelope = (m.t_max, m.p_max, m.speed_max, m.taper)
        self._cap_slip = axle.clutch.capacity_slip
        self._cap_lock = axle.clutch.capacity_lock
        self._slip_min = params.slip_speed_min

    def motor_limits(self, omega_m_left: float, omega_m_right: float) -> tuple[float, float]:
        """T_lim of each motor at its current speed (the shared envelope, paper §5)."""
        return torque_limit(omega_m_left, *self._envelope), torque_limit(omega_m_right, *self._envelope)

    def slip_capacity(self, slip_speed: float) -> float:
        """|T_c| a clutch slipping at Δω_c ≠ 0 reaches: min(T_c,max(slip), K_c μ_eq(Δω_c) F_N,max) (eq. 46)."""
        c = self._axle.clutch
        return abs(slip_torque_of(c, c.normal_force_max, slip_speed))

    def allocate(
        self,
        t_sum: float,
        delta_tw: float,
        mode: Mode,
        clutch: Clutch,
        omega_m_left: float,
        omega_m_right: float,
        slip_speed: float = 0.0,
        limits: tuple[float, float] | None = None,
        traction: tuple[float, float] = (math.inf, math.inf),
        clutch_limit: float = math.inf,
    ) -> Allocation:
        """Allocate (T_Σ*, ΔT_w*) in ``mode`` with ``clutch`` active; ``slip_speed`` is that clutch's Δω_c (eq. 47).

        ``limits``: :meth:`motor_limits` at these speeds, when the caller already has them.
        ``traction``: upper bounds (T_wL,max, T_wR,max) ≥ 0 on the wheel torques, the traction
        control's slip limits (:mod:`eaxle_tv.traction`; ∞: none). In Mode 2B only the gripping
        wheel's applies (the overdriven one carries nothing).
        ``clutch_limit``: a further bound on a slipping clutch's |T_c|, N·m (the stick-slip guard's).
        A non-finite request counts as zero (the supervisor reports it as implausible).
        """
        s_req = t_sum if math.isfinite(t_sum) else 0.0
        d_req = delta_tw if math.isfinite(delta_tw) else 0.0
        if mode in _NO_TRACTION:
            return self._finish(0.0, 0.0, 0.0, False, s_req, d_req)
        lim_l, lim_r = limits if limits is not None else self.motor_limits(omega_m_left, omega_m_right)
        i_w = self._i_w
        coupled = mode in _COUPLED and clutch in _CLUTCHES
        mirrored = coupled and clutch == _C2
        a, b = (i_w * lim_r, i_w * lim_l) if mirrored else (i_w * lim_l, i_w * lim_r)
        w_drv, w_oth = (traction[1], traction[0]) if mirrored else traction
        d_frame = -d_req if mirrored else d_req
        if coupled and mode == _LOCK:
            u, v, c = solve_lock_frame(a, b, self._lam, self._k2, self._cap_lock, s_req, w_drv)
        else:
            c_lo = c_hi = 0.0
            if coupled and abs(slip_speed) >= self._slip_min:
                sign = transfer_sign(self._r, slip_speed)
                if sign > 0.0:
                    c_hi = min(self.slip_capacity(slip_speed), clutch_limit)
                elif sign < 0.0:
                    c_lo = -min(self.slip_capacity(slip_speed), clutch_limit)
            u, v, c, _, _ = solve_frame(a, b, self._k1, self._k2, c_lo, c_hi, s_req, d_frame, w_drv, w_oth)
        return self._finish(u, v, c, mirrored, s_req, d_req)

    def feasible_delta_tw(
        self,
        t_sum: float,
        delta_tw: float,
        omega_m_left: float,
        omega_m_right: float,
        limits: tuple[float, float] | None = None,
    ) -> tuple[float, float]:
        """Feasible |ΔT_w| toward ΔT_w* (sign 0 counts as +) at the T_Σ each mode reaches: (Mode 1, Mode 2A).

        Mode 1 is eq. 23 and Mode 2A eq. 30 with the slip capacity (the helping clutch, slipping
        the right way), both with the per-side envelopes at the current motor speeds (``limits``, as for
        :meth:`allocate`).
        """
        lim_l, lim_r = limits if limits is not None else self.motor_limits(omega_m_left, omega_m_right)
        i_w = self._i_w
        s_req = t_sum if math.isfinite(t_sum) else 0.0
        left_turn = delta_tw < 0.0
        # frame of the helping clutch: C1 (drives from the left) for ΔT_w < 0, C2 otherwise
        a, b = (i_w * lim_l, i_w * lim_r) if left_turn else (i_w * lim_r, i_w * lim_l)
        s = clip(s_req, 0.0, a + b)
        lo1, _ = delta_tw_range(a, b, self._k1, self._k2, 0.0, 0.0, s)
        lo2, _ = delta_tw_range(a, b, self._k1, self._k2, 0.0, self._cap_slip, s)
        return max(-lo1, 0.0), max(-lo2, 0.0)

    def ramp_to_zero(self, previous: Allocation, step: float, t_sum: float, delta_tw: float) -> Allocation:
        """MODE_SAFE: both motor torques ``step`` N·m closer to zero than ``previous``, clutches open."""
        i_w = self._i_w
        u = i_w * max(previous.t_m_left - step, 0.0)
        v = i_w * max(previous.t_m_right - step, 0.0)
        return self._finish(u, v, 0.0, False, t_sum, delta_tw)

    def _finish(self, u: float, v: float, c: float, mirrored: bool, s_req: float, d_req: float) -> Allocation:
        """Commands and realized (T_Σ, ΔT_w) of a frame solution: T_w,drv = u − k_1 c, T_w,oth = v + k_2 c (eq. 15)."""
        i_w = self._i_w
        t_drv = u - self._k1 * c
        t_oth = v + self._k2 * c
        s = t_drv + t_oth
        d = t_oth - t_drv if mirrored else t_drv - t_oth
        tol = 1e-9 * (abs(s_req) + abs(d_req) + 1.0)
        saturated = (abs(s - s_req) > tol, abs(d - d_req) > tol)
        if mirrored:
            return Allocation(v / i_w, u / i_w, 0.0, c, s, d, *saturated)
        return Allocation(u / i_w, v / i_w, c, 0.0, s, d, *saturated)
