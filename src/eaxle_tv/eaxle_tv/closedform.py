"""The closed forms of the lexicographic allocation, compiled (paper §3.2–3.4).

:mod:`eaxle_tv.allocation` states the problem and its priority; this module holds the solution,
compiled by numba (:func:`eaxle_plant.jitcache.stamped_njit`, strict IEEE arithmetic): at 1 kHz the
interpreted closed forms were most of the allocator's time. The arithmetic is written once, here;
the tests hold it equal to ``scipy.optimize.linprog``.

The solver works in the frame of the active clutch: the "driving" side is the one whose split ring
the clutch holds (left for C1), ``u = i_w T_m`` of that side, ``v = i_w T_m`` of the other,
T_w,drv = u − k_1 c, T_w,oth = v + k_2 c (eq. 15); C2 is the mirror image (eq. 15 with L and R
swapped, ΔT_w → −ΔT_w). For a fixed c the feasible (T_w,drv, T_w,oth) form a rectangle whose bounds
are minima (upper) and maxima (lower) of affine functions of c, so each stage is a one-dimensional
problem in c with a concave piecewise-linear objective, its optimum at an end of an interval or at a
kink.

The design enters as one float64 vector (:func:`parameters`, indices :data:`I_W` … :data:`F_N_MAX`),
the mode and clutch as their integer codes; from eaxle_model the motor envelope
(``envelope.torque_limit``), the clutch law (``friction.slip_torque``) and the slip direction
(``statics.transfer_sign_of``) are compiled in from their own source, so the on-disk cache is
stamped with those modules (:data:`COMPILED_IN`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from eaxle_model import envelope, friction, statics
from eaxle_model.axle import AxleParams
from eaxle_model.modes import Clutch, Mode
from eaxle_plant.jitcache import jitable, stamp, stamped_njit, vector
from eaxle_tv import clip as clip_module

#: The modules whose functions are compiled in here.
COMPILED_IN = (envelope, friction, statics, clip_module)
_compiled = stamped_njit(stamp(COMPILED_IN, ()))

jitable(friction.mu_eq)
clip = _compiled(clip_module.clip)
torque_limit = _compiled(envelope.torque_limit)
slip_torque = _compiled(friction.slip_torque)
transfer_sign_of = _compiled(statics.transfer_sign_of)

#: Indices of the parameter vector (:func:`parameters`).
I_W, K1, K2, LAM, K_D, T_MAX, P_MAX, SPEED_MAX, TAPER, CAP_LOCK, SLIP_MIN = range(11)
K_C, MU_S, MU_K, OMEGA_S, DELTA, CAP_SLIP, F_N_MAX = range(11, 18)
N_PARAMS = 18

#: Mode and clutch codes, frozen into the machine code.
_SAFE, _MODE_2A, _MODE_2B, _MODE_3 = int(Mode.SAFE), int(Mode.MODE_2A), int(Mode.MODE_2B), int(Mode.MODE_3)
_C1, _C2 = int(Clutch.C1), int(Clutch.C2)

Line = tuple[float, float]  # α + β·c, N·m, as a function of the clutch torque c
Result = tuple[float, float, float, float, float, float, bool, bool]


def parameters(axle: AxleParams, slip_speed_min: float) -> NDArray[np.float64]:
    """The design as the compiled functions read it."""
    r, m, c = axle.ratios, axle.motor, axle.clutch
    values = {
        I_W: r.i_w, K1: r.k1, K2: r.k2, LAM: r.lam, K_D: r.k_d,
        T_MAX: m.t_max, P_MAX: m.p_max, SPEED_MAX: m.speed_max, TAPER: m.taper,
        CAP_LOCK: c.capacity_lock, SLIP_MIN: slip_speed_min, K_C: c.torque_coefficient, MU_S: c.mu_static,
        MU_K: c.mu_kinetic, OMEGA_S: c.stribeck_speed, DELTA: c.stribeck_exponent, CAP_SLIP: c.capacity_slip,
        F_N_MAX: c.normal_force_max,
    }  # fmt: skip
    return vector(values, N_PARAMS)


@_compiled
def min_at(lines: tuple[Line, ...], c: float) -> float:
    """min_i(α_i + β_i c) over the lines with a finite α (an absent traction limit never binds)."""
    out = math.inf
    for i in range(len(lines)):
        al, be = lines[i]
        if al < math.inf:
            v = al + be * c
            if v < out:
                out = v
    return out


@_compiled
def max_of_min(lines: tuple[Line, ...], lo: float, hi: float) -> float:
    """max over c ∈ [lo, hi] of min_i(α_i + β_i c): a concave piecewise-linear function, so at an end or a kink.

    Lines with an infinite α (an absent traction limit) never bind and are left out.
    """
    if hi <= lo:  # a single point (Mode 1: c = 0)
        return min_at(lines, lo)
    best = max(min_at(lines, lo), min_at(lines, hi))
    n = len(lines)
    for i in range(n):
        a1, b1 = lines[i]
        if not a1 < math.inf:
            continue
        for j in range(i + 1, n):
            a2, b2 = lines[j]
            if a2 < math.inf and b1 != b2:
                c = (a2 - a1) / (b1 - b2)
                if lo < c < hi:
                    value = min_at(lines, c)
                    if value > best:
                        best = value
    return best


@_compiled
def clutch_interval(
    a: float, b: float, k1: float, k2: float, c_lo: float, c_hi: float, w_drv: float, w_oth: float
) -> tuple[float, float]:
    """The c for which the wheel-torque box 0 ≤ T_w,drv ≤ w_drv, 0 ≤ T_w,oth ≤ w_oth is not empty.

    T_w,drv = u − k_1 c ∈ [max(0, −k_1 c), min(w_drv, a − k_1 c)] and T_w,oth = v + k_2 c ∈
    [max(0, k_2 c), min(w_oth, b + k_2 c)] (eq. 15 with 0 ≤ u ≤ a, 0 ≤ v ≤ b); always holds c = 0.
    """
    return max(c_lo, -w_drv / k1, -b / k2), min(c_hi, a / k1, w_oth / k2)


@_compiled
def t_sum_max(a: float, b: float, k1: float, k2: float, c_lo: float, c_hi: float, w_drv: float, w_oth: float) -> float:
    """Largest T_Σ = max_c min(w_drv, a − k_1 c) + min(w_oth, b + k_2 c) (eq. 18 with every upper bound).

    Without traction limits (w = ∞) that is both motors at their limits and the clutch at its most
    negative torque, a + b + (k_1 − k_2)·min(−c_lo, b/k_2); a traction limit on one wheel lets the
    clutch move motor torque to the other one.
    """
    lo, hi = clutch_interval(a, b, k1, k2, c_lo, c_hi, w_drv, w_oth)
    lines = ((w_drv + w_oth, 0.0), (w_drv + b, k2), (a + w_oth, -k1), (a + b, k2 - k1))
    return max_of_min(lines, lo, hi)


@_compiled
def delta_tw_range(
    a: float, b: float, k1: float, k2: float, c_lo: float, c_hi: float, s: float, w_drv: float, w_oth: float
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


@_compiled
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


@_compiled
def solve_frame(
    a: float,
    b: float,
    k1: float,
    k2: float,
    c_lo: float,
    c_hi: float,
    s_req: float,
    d_req: float,
    w_drv: float,
    w_oth: float,
) -> tuple[float, float, float]:
    """Lexicographic allocation in the clutch frame: (u, v, c) for the request (s_req, d_req).

    ``w_drv``, ``w_oth``: the traction limits on the two wheels' torques (∞: none).
    """
    s = clip(s_req, 0.0, t_sum_max(a, b, k1, k2, c_lo, c_hi, w_drv, w_oth))
    lo, hi = delta_tw_range(a, b, k1, k2, c_lo, c_hi, s, w_drv, w_oth)
    d = clip(d_req, lo, hi)
    return least_clutch_torque(a, b, k1, k2, c_lo, c_hi, s, d)


@_compiled
def solve_lock_frame(
    a: float, b: float, lam: float, k2: float, cap: float, s_req: float, w_drv: float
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


@_compiled
def solve_engaging_frame(
    a: float, b: float, lam: float, k2: float, cap: float, c: float, s_req: float, w_drv: float
) -> tuple[float, float, float]:
    """Mode 2B while the lock engages, in the clutch frame: (u, v, c) with the clutch slipping at torque c.

    Until the plates stick the clutch torque is not the allocator's to choose: eq. 46 sets it from
    the normal force and the slip (:func:`engaging_torque`), and eq. 15 holds with that c, T_w,drv =
    u − k_1 c and T_w,oth = v + k_2 c. The overdriven side's motor gets what the lock would give it
    (:func:`solve_lock_frame`'s v, the traction limit included: torque the gripping wheel cannot
    take only spins the low-μ wheel up, and its energy reaches the gripping wheel once the plates
    stick), and while the plates carry torque toward the gripping wheel (c < 0: the overdriven side
    runs past the lock's speed ratio, eq. 33) no more than they carry across, v ≤ −k_2 c: the low-μ
    wheel gets nothing (T_w,oth = 0, the design case of §3.4) and is not driven further past
    synchronism, the plates bring it back. Below synchronism (c > 0) or before the plates touch
    (c = 0) the motor spins it toward the lock's ratio. The driving side's motor makes up T_w,drv =
    min(w_drv, s_req − T_w,oth): the traction limit acts through the slipping clutch, so what the
    clutch already moves onto the gripping wheel counts against its bound. With c = −v/k_2
    (synchronous, carrying the overdriven motor's torque) this is :func:`solve_lock_frame`.
    """
    v_max = min(b, k2 * cap)
    s = clip(s_req, 0.0, min(a + lam * v_max, w_drv))
    v = clip((s - a) / lam, 0.0, v_max)
    if c < 0.0:
        v = min(v, -k2 * c)
    u = clip(min(w_drv, s_req - v - k2 * c) + lam * k2 * c, 0.0, a)
    return u, v, c


@_compiled
def motor_limits(p: NDArray[np.float64], omega_m_left: float, omega_m_right: float) -> tuple[float, float]:
    """T_lim of each motor at its speed (the shared envelope, paper §5)."""
    t_max, p_max, speed_max, taper = p[T_MAX], p[P_MAX], p[SPEED_MAX], p[TAPER]
    return torque_limit(omega_m_left, t_max, p_max, speed_max, taper), torque_limit(
        omega_m_right, t_max, p_max, speed_max, taper
    )


@_compiled
def engaging_torque(p: NDArray[np.float64], normal_force: float, slip_speed: float) -> float:
    """Static-mapping T_c of a clutch slipping at Δω_c under the normal force F_N (eq. 46, the sign of eq. 47)."""
    t = slip_torque(normal_force, slip_speed, p[K_C], p[MU_S], p[MU_K], p[OMEGA_S], p[DELTA], p[CAP_SLIP])
    return transfer_sign_of(p[K_D], slip_speed) * abs(t)


@_compiled
def lock_capacity(p: NDArray[np.float64], normal_force: float) -> float:
    """|T_c| a sticking clutch holds under F_N: min(K_c μ_s F_N, T_c,max(lock)) (eqs. 41, 49)."""
    return float(min(p[K_C] * p[MU_S] * max(normal_force, 0.0), p[CAP_LOCK]))


@_compiled
def slip_capacity(p: NDArray[np.float64], slip_speed: float) -> float:
    """|T_c| a clutch slipping at Δω_c ≠ 0 reaches: min(T_c,max(slip), K_c μ_eq(Δω_c) F_N,max) (eq. 46)."""
    return abs(
        slip_torque(p[F_N_MAX], slip_speed, p[K_C], p[MU_S], p[MU_K], p[OMEGA_S], p[DELTA], p[CAP_SLIP])
    )


@_compiled
def finish(p: NDArray[np.float64], u: float, v: float, c: float, mirrored: bool, s_req: float, d_req: float) -> Result:
    """Commands and realized (T_Σ, ΔT_w) of a frame solution: T_w,drv = u − k_1 c, T_w,oth = v + k_2 c (eq. 15).

    (T_mL*, T_mR*, T_c1, T_c2, T_Σ, ΔT_w, T_Σ* missed, ΔT_w* missed), the fields of
    :class:`~eaxle_tv.allocation.Allocation`.
    """
    i_w = p[I_W]
    t_drv = u - p[K1] * c
    t_oth = v + p[K2] * c
    s = t_drv + t_oth
    d = t_oth - t_drv if mirrored else t_drv - t_oth
    tol = 1e-9 * (abs(s_req) + abs(d_req) + 1.0)
    if mirrored:
        return v / i_w, u / i_w, 0.0, c, s, d, abs(s - s_req) > tol, abs(d - d_req) > tol
    return u / i_w, v / i_w, c, 0.0, s, d, abs(s - s_req) > tol, abs(d - d_req) > tol


@_compiled
def ramp_to_zero(
    p: NDArray[np.float64], t_m_left: float, t_m_right: float, step: float, t_sum: float, delta_tw: float
) -> Result:
    """MODE_SAFE: both motor torques ``step`` N·m closer to zero than (``t_m_left``, ``t_m_right``), clutches open."""
    i_w = p[I_W]
    u = i_w * max(t_m_left - step, 0.0)
    v = i_w * max(t_m_right - step, 0.0)
    return finish(p, u, v, 0.0, False, t_sum, delta_tw)


@_compiled
def allocate(
    p: NDArray[np.float64],
    t_sum: float,
    delta_tw: float,
    mode: int,
    clutch: int,
    omega_m_left: float,
    omega_m_right: float,
    slip_speed: float,
    traction_left: float,
    traction_right: float,
    clutch_limit: float,
    clutch_torque: float,
) -> Result:
    """One allocation (:meth:`eaxle_tv.allocation.Allocator.allocate`, which states its arguments)."""
    s_req = t_sum if math.isfinite(t_sum) else 0.0
    d_req = delta_tw if math.isfinite(delta_tw) else 0.0
    if mode in (_SAFE, _MODE_3):
        return finish(p, 0.0, 0.0, 0.0, False, s_req, d_req)
    lim_l, lim_r = motor_limits(p, omega_m_left, omega_m_right)
    i_w, k1, k2 = p[I_W], p[K1], p[K2]
    coupled = mode in (_MODE_2A, _MODE_2B) and clutch in (_C1, _C2)
    mirrored = coupled and clutch == _C2
    if mirrored:
        a, b, w_drv, w_oth, d_frame = i_w * lim_r, i_w * lim_l, traction_right, traction_left, -d_req
    else:
        a, b, w_drv, w_oth, d_frame = i_w * lim_l, i_w * lim_r, traction_left, traction_right, d_req
    if coupled and mode == _MODE_2B and math.isfinite(clutch_torque):
        u, v, c = solve_engaging_frame(a, b, p[LAM], k2, p[CAP_LOCK], clutch_torque, s_req, w_drv)
    elif coupled and mode == _MODE_2B:
        u, v, c = solve_lock_frame(a, b, p[LAM], k2, min(p[CAP_LOCK], clutch_limit), s_req, w_drv)
    else:
        c_lo = c_hi = 0.0
        if coupled and abs(slip_speed) >= p[SLIP_MIN]:
            sign = transfer_sign_of(p[K_D], slip_speed)
            if sign > 0.0:
                c_hi = min(slip_capacity(p, slip_speed), clutch_limit)
            elif sign < 0.0:
                c_lo = -min(slip_capacity(p, slip_speed), clutch_limit)
        u, v, c = solve_frame(a, b, k1, k2, c_lo, c_hi, s_req, d_frame, w_drv, w_oth)
    return finish(p, u, v, c, mirrored, s_req, d_req)


@_compiled
def feasible_delta_tw(
    p: NDArray[np.float64], t_sum: float, delta_tw: float, omega_m_left: float, omega_m_right: float
) -> tuple[float, float]:
    """Feasible |ΔT_w| toward ΔT_w* in Mode 1 (eq. 23) and Mode 2A (eq. 30), as
    :meth:`eaxle_tv.allocation.Allocator.feasible_delta_tw` states it."""
    lim_l, lim_r = motor_limits(p, omega_m_left, omega_m_right)
    i_w, k1, k2 = p[I_W], p[K1], p[K2]
    s_req = t_sum if math.isfinite(t_sum) else 0.0
    # frame of the helping clutch: C1 (drives from the left) for ΔT_w < 0, C2 otherwise
    if delta_tw < 0.0:
        a, b = i_w * lim_l, i_w * lim_r
    else:
        a, b = i_w * lim_r, i_w * lim_l
    s = clip(s_req, 0.0, a + b)
    lo1, _ = delta_tw_range(a, b, k1, k2, 0.0, 0.0, s, math.inf, math.inf)
    lo2, _ = delta_tw_range(a, b, k1, k2, 0.0, p[CAP_SLIP], s, math.inf, math.inf)
    return max(-lo1, 0.0), max(-lo2, 0.0)
