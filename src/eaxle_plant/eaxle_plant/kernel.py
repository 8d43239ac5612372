"""The compiled plant kernel: one fixed step of motors, clutches, driveline, tires and body.

Every function numba compiles lives in this one file; the arrays it works on are laid out by
:mod:`eaxle_plant.layout` and addressed only through its index tuples (``x[X.vx]``, ``p[P.k_d]``,
``y[Y.fx + i]``), which numba freezes into the machine code as constants. Four functions are
compiled from their own modules' code: from eaxle_model the motor envelope
``envelope.torque_limit`` and the clutch law ``friction.mu_eq``/``friction.slip_torque``, and the
clutch packs' thermal step ``eaxle_plant.thermal.pack_step``.

The on-disk cache invalidates itself. numba keys a cached function by its own file (modification
time, size) and bytecode; it would not notice an edit to the eaxle_model functions compiled in or
to the layouts frozen in. Every function here is therefore compiled with
:func:`eaxle_plant.jitcache.stamped_njit` under :data:`CACHE_STAMP`, a SHA-256 over the source of
the modules in :data:`COMPILED_IN` and the layouts' description: a change to any of
them compiles the kernel anew (≈ 3.5 s) on the next import instead of loading stale code.

Arrays (float64, no Python objects in the loop; :mod:`eaxle_plant.plant` packs and reads them):
the state ``x`` (:data:`eaxle_plant.layout.STATE_LAYOUT`), the parameters ``p`` (``PARAM_LAYOUT``: scalars,
the driveline's transition matrices Φ, Γ and step integrals S, W of the four clutch
configurations, the μ patches), the outputs ``y`` (``OUTPUT_LAYOUT``: the AxleState and
VehicleState fields in message order).

One call of :func:`step` advances one plant step h = n_sub·h_sub:

1. ball-ramp delay line (eq. 45), the steering geometry and the road μ per wheel, once per step;
2. per substep (fixed h_sub): the ball-ramp and inverter lags (eq. 44, exact; the substep holds
   their exact means), the motor envelope; the loads from the last tire forces (:func:`loads`);
   tires, body and wheels by Heun's method (forces at the start, a prediction of the end, forces
   there, their mean held); the clutches' break-away test and sliding torques (eq. 46 at the
   substep's mean slip); the driveline by its exact transition under the held torques (stable at
   the lock stiffness), corrected exactly through Γ wherever a held torque changes; stick events
   (:func:`_hold`); the energy account from exact integrals; the tire deflections;
3. pose and distance, outputs: states at the end of the step, and the quantities held over each
   substep (torques, limits, tire forces and loads, accelerations) as their means over the step.

Clutch friction is a reset-integrator model (as the paper's AMESim submodel, §4.4). The lock
coupling of eq. 49 is read as a compliance k_c (with c_c) in series with the friction interface.
Sliding, the interface transmits eq. 46 with the Stribeck μ_eq and the compliance carries it
(ψ = T_f/k_c); when the slip reaches zero within a substep the clutch transmits over that
substep only the torque that brings the slip to zero at its end (bounded by the static capacity;
the driveline's end state is linear in the held torques, so this is exact and conserves
momentum), then sticks and transmits k_c ψ + c_c Δω, continuous in torque; it breaks away when
that torque exceeds the static capacity min(K_c μ_s F_N, T_c,max(lock)) and slides on. μ_s > μ_k,
so stick–slip appears where a clutch is driven near its capacity. The energy the interface
dissipates (its torque times the slip it passes, the compliance's stored energy excluded, and the
coupling damper's c_c Δω² while it sticks) is the clutch's slip energy (eq. 48).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numba.extending import register_jitable
from numba.np.unsafe.ndarray import to_fixed_tuple as _to_fixed_tuple
from numpy.typing import NDArray

from eaxle_model import envelope, friction, statics
from eaxle_model.modes import ClutchState, realized_mode
from eaxle_plant import thermal
from eaxle_plant.jitcache import stamp, stamped_njit
from eaxle_plant.layout import LAYOUTS, N_AUG, N_INPUT, N_STATE, D, P, U, X, Y

#: The modules whose functions the kernel compiles in.
COMPILED_IN = (envelope, friction, statics, thermal)
#: The ModeState code of the mode each pair of clutch states realizes (Table 2), at 3·state_c1 + state_c2.
MODE_OF_STATES = tuple(int(realized_mode(s1, s2, False)) for s1 in ClutchState for s2 in ClutchState)
#: The key of the kernel's cache entries: those modules' source, every layout and the mode table.
CACHE_STAMP = stamp(COMPILED_IN, (*(layout.describe() for layout in LAYOUTS), repr(MODE_OF_STATES)))
_compiled = stamped_njit(CACHE_STAMP)

# eaxle_model's scalar kernels, compiled from their own source (no copies)
register_jitable(friction.mu_eq)
torque_limit = _compiled(envelope.torque_limit)
slip_torque = _compiled(friction.slip_torque)
pack_step = _compiled(thermal.pack_step)
wheel_torques_of = _compiled(statics.wheel_torques_of)

Array = NDArray[np.float64]
#: The outputs held over each substep (torques, limits, tire forces and loads, accelerations): the
#: kernel reports their means over the plant step, so they converge as the substeps are refined.
MEANS = (
    Y.motor_torque_left, Y.motor_torque_right, Y.motor_torque_limit_left, Y.motor_torque_limit_right,
    Y.clutch_torque_c1, Y.clutch_torque_c2, Y.ax, Y.ay,
    *(Y.normal_load + i for i in range(4)), *(Y.fx + i for i in range(4)), *(Y.fy + i for i in range(4)),
)
#: numba's intrinsic: a 1-D array of compile-time length n as an n-tuple (held in registers, no allocation).
to_fixed_tuple: Callable[..., Any] = _to_fixed_tuple


# ---- tires --------------------------------------------------------------------------------------
@_compiled
def magic_formula(bx: float, c: float, e: float) -> float:
    """sin(C·atan(Bx − E(Bx − atan Bx))): the pure-slip Magic Formula over D (Pacejka 2012 eq. 4.49)."""
    if e == 0.0:
        return math.sin(c * math.atan(bx))
    return math.sin(c * math.atan(bx - e * (bx - math.atan(bx))))


@_compiled
def cornering_stiffness(fz: float, p_ky1: float, p_ky2: float, fz0: float) -> float:
    """K_y = p_Ky1 F_z0 sin(2 atan(F_z/(p_Ky2 F_z0))) (MF 5.2), written as 2q/(1 + q²), N/rad."""
    q = fz / (p_ky2 * fz0)
    return p_ky1 * fz0 * 2.0 * q / (1.0 + q * q)


@_compiled
def tire_forces(
    kappa: float,
    tan_alpha: float,
    fz: float,
    mu: float,
    k_x: float,
    k_y: float,
    c_x: float,
    c_y: float,
    e_x: float,
    e_y: float,
    peak_x: float,
    peak_y: float,
) -> tuple[float, float]:
    """(F_x, F_y) in the wheel frame for combined slip by the normalized-slip method (tire.py).

    D = μ F_z, B = K/(C D); s_x = κ/κ_peak = κ B_x/peak_x, s_y likewise, s = |(s_x, s_y)|;
    F = D·MF(s·peak)·(s_x, s_y)/s, so |F| ≤ μ F_z for any slip.
    """
    d = mu * fz
    if d <= 0.0:
        return 0.0, 0.0
    s_x = kappa * k_x / (c_x * d * peak_x)
    s_y = tan_alpha * k_y / (c_y * d * peak_y)
    s = math.hypot(s_x, s_y)
    if s == 0.0:
        return 0.0, 0.0
    f_x = d * magic_formula(s * peak_x, c_x, e_x) * (s_x / s)
    f_y = d * magic_formula(s * peak_y, c_y, e_y) * (s_y / s)
    return f_x, f_y


Geometry = tuple[tuple[float, float, float, float], tuple[float, float, float, float],
                 tuple[float, float, float, float], tuple[float, float, float, float]]  # fmt: skip
Quad = tuple[float, float, float, float]


@_compiled
def loads(p: Array, vx: float, fx_sum: float, fy_sum: float) -> tuple[float, float, float, float]:
    """Normal loads (fl, fr, rl, rr): weight m g cos θ, downforce, quasi-static pitch and roll transfer.

    ΣF_z = m g cos θ + F_L always, and the roll moment Σ y_i F_z,i = −h ΣF_y is carried exactly
    (split roll_front : 1 − roll_front between the axles by roll stiffness) as long as the car does
    not roll over: an axle whose inner wheel lifts carries at most its load times half its track,
    and hands the excess to the other axle. The pitch transfer h ΣF_x/L is carried until a whole
    axle lifts.
    """
    a, b, h_cg = p[P.a], p[P.b], p[P.h_cg]
    track_f, track_r = p[P.track_f], p[P.track_r]
    lift = p[P.lift] * vx * vx
    total = p[P.gravity_z] + lift
    front = (p[P.gravity_z] * b - fx_sum * h_cg) / (a + b) + lift * p[P.aero_front]
    front = min(max(front, 0.0), total)
    rear = total - front
    roll = fy_sum * h_cg
    m_f = p[P.roll_front] * roll
    m_r = roll - m_f
    cap_f, cap_r = 0.5 * front * track_f, 0.5 * rear * track_r
    if abs(m_f) > cap_f:  # the front inner wheel lifts: the rear carries the rest
        m_r += m_f - math.copysign(cap_f, m_f)
        m_f = math.copysign(cap_f, m_f)
    if abs(m_r) > cap_r:  # the rear inner wheel lifts: the front carries the rest, up to its own lift
        m_f = math.copysign(min(abs(m_f + m_r - math.copysign(cap_r, m_r)), cap_f), m_f + m_r)
        m_r = math.copysign(cap_r, m_r)
    left_f = min(max(0.5 * front - m_f / track_f, 0.0), front)
    left_r = min(max(0.5 * rear - m_r / track_r, 0.0), rear)
    return left_f, front - left_f, left_r, rear - left_r


@_compiled
def _load_friction(p: Array, mu: float, fz: float) -> float:
    """The tire's friction at its load: μ (1 + p_D (F_z − F_z0)/F_z0), Pacejka's p_Dx2/p_Dy2 load dependence."""
    return float(mu * max(1.0 + p[P.mu_load] * (fz - p[P.fz0]) / p[P.fz0], 0.0))


@_compiled
def _geometry(p: Array, cos_fl: float, sin_fl: float, cos_fr: float, sin_fr: float) -> Geometry:
    """Wheel positions (x_i, y_i) from the CG and steer (cos δ_i, sin δ_i), wheel order fl, fr, rl, rr."""
    a, b = p[P.a], p[P.b]
    half_f, half_r = 0.5 * p[P.track_f], 0.5 * p[P.track_r]
    return (a, a, -b, -b), (half_f, -half_f, half_r, -half_r), (cos_fl, cos_fr, 1.0, 1.0), (sin_fl, sin_fr, 0.0, 0.0)


@_compiled
def _contact(
    p: Array, vx: float, vy: float, r: float, omega: float, xi: float, yi: float, c: float, s: float
) -> tuple[float, float, float]:
    """(V_sx, V_y, V_x) of one contact patch in its wheel frame: slip speed, lateral and longitudinal speed."""
    vxb = vx - r * yi
    vyb = vy + r * xi
    vxw = vxb * c + vyb * s
    return vxw - omega * p[P.r_w], -vxb * s + vyb * c, vxw


@_compiled
def _contacts(p: Array, vx: float, vy: float, r: float, om: Quad, g: Geometry) -> tuple[Quad, Quad, Quad]:
    """The four contacts' (V_sx, V_y, V_x), each as a 4-tuple in wheel order."""
    xs, ys, cs, sn = g
    c0 = _contact(p, vx, vy, r, om[0], xs[0], ys[0], cs[0], sn[0])
    c1 = _contact(p, vx, vy, r, om[1], xs[1], ys[1], cs[1], sn[1])
    c2 = _contact(p, vx, vy, r, om[2], xs[2], ys[2], cs[2], sn[2])
    c3 = _contact(p, vx, vy, r, om[3], xs[3], ys[3], cs[3], sn[3])
    return (c0[0], c1[0], c2[0], c3[0]), (c0[1], c1[1], c2[1], c3[1]), (c0[2], c1[2], c2[2], c3[2])


@_compiled
def _tire(p: Array, u: float, v: float, vsx: float, vy: float, vx: float, fz: float, mu: float) -> tuple[float, float]:
    """(F_x, F_y) of one tire in its wheel frame from its deflections (u, v) and contact speeds (tire.py).

    κ' = u/σ_κ, tan α' = v/σ_α, with Pacejka's low-speed damping faded out by V_low.
    """
    kappa = u / p[P.sigma_x]
    tan_alpha = v / p[P.sigma_y]
    k_x = p[P.c_kx] * fz
    k_y = cornering_stiffness(fz, p[P.ky1], p[P.ky2], p[P.fz0])
    speed = abs(vx)
    if speed < p[P.v_low] and fz > 0.0:
        damping = p[P.k_vlow] * 0.5 * (1.0 + math.cos(math.pi * speed / p[P.v_low]))
        kappa -= damping * vsx / k_x
        tan_alpha -= damping * vy / k_y
    return tire_forces(
        kappa, tan_alpha, fz, mu, k_x, k_y, p[P.c_x], p[P.c_y], p[P.e_x], p[P.e_y], p[P.peak_x], p[P.peak_y]
    )  # fmt: skip


@_compiled
def _tires(
    p: Array, defl: tuple[float, ...], slip: tuple[Quad, Quad, Quad], fz: Quad, mu: Quad
) -> tuple[Quad, Quad]:
    """(F_x, F_y) of the four tires, each a 4-tuple in wheel order; ``defl`` = (u_fl … u_rr, v_fl … v_rr)."""
    vsx, vy, vx = slip
    t0 = _tire(p, defl[0], defl[4], vsx[0], vy[0], vx[0], fz[0], mu[0])
    t1 = _tire(p, defl[1], defl[5], vsx[1], vy[1], vx[1], fz[1], mu[1])
    t2 = _tire(p, defl[2], defl[6], vsx[2], vy[2], vx[2], fz[2], mu[2])
    t3 = _tire(p, defl[3], defl[7], vsx[3], vy[3], vx[3], fz[3], mu[3])
    return (t0[0], t1[0], t2[0], t3[0]), (t0[1], t1[1], t2[1], t3[1])


@_compiled
def _rolling(p: Array, fz: Quad, om: Quad) -> Quad:
    """Rolling-resistance wheel moments f_r F_z R_w with a smooth sign over ±rolling_speed."""
    k = p[P.f_r] * p[P.r_w]
    v = p[P.r_w] / p[P.v_rr]
    return (
        k * fz[0] * min(max(om[0] * v, -1.0), 1.0), k * fz[1] * min(max(om[1] * v, -1.0), 1.0),
        k * fz[2] * min(max(om[2] * v, -1.0), 1.0), k * fz[3] * min(max(om[3] * v, -1.0), 1.0),
    )  # fmt: skip


@_compiled
def _body_rate(
    p: Array, vx: float, vy: float, r: float, fx: Quad, fy: Quad, g: Geometry
) -> tuple[float, float, float, float, float, float, float]:
    """(v̇_x, v̇_y, ṙ, a_x, a_y, ΣF_x, ΣF_y) of the planar body in body axes under the tire forces.

    m(v̇_x − r v_y) = ΣF_x − F_D − m g sin θ, m(v̇_y + r v_x) = ΣF_y, I_z ṙ = M_z.
    """
    xs, ys, cs, sn = g
    fx_sum = fy_sum = mz = 0.0
    for i in range(4):
        fxb = fx[i] * cs[i] - fy[i] * sn[i]
        fyb = fx[i] * sn[i] + fy[i] * cs[i]
        fx_sum += fxb
        fy_sum += fyb
        mz += xs[i] * fyb - ys[i] * fxb
    m = p[P.mass]
    ax = (fx_sum - p[P.drag] * vx * abs(vx) - p[P.gravity_x]) / m
    ay = fy_sum / m
    return ax + r * vy, ay - r * vx, mz / p[P.i_z], ax, ay, fx_sum, fy_sum


@_compiled
def _deflect_one(
    p: Array, u: float, v: float, start: tuple[Quad, Quad, Quad], end: tuple[Quad, Quad, Quad], i: int
) -> tuple[float, float]:
    """Tire i's deflections (u, v) after a substep (:func:`_deflect`)."""
    h = p[P.h_sub]
    vsx = 0.5 * (start[0][i] + end[0][i])
    vy = 0.5 * (start[1][i] + end[1][i])
    speed = 0.5 * (abs(start[2][i]) + abs(end[2][i]))
    decay_x, share_x = _relax(h * speed / p[P.sigma_x])
    decay_y, share_y = _relax(h * speed / p[P.sigma_y])
    lim_x = p[P.sigma_x] * p[P.slip_limit]
    lim_y = p[P.sigma_y] * p[P.slip_limit]
    return (
        min(max(u * decay_x - h * vsx * share_x, -lim_x), lim_x),
        min(max(v * decay_y - h * vy * share_y, -lim_y), lim_y),
    )


@_compiled
def _deflect(
    p: Array, defl: tuple[float, ...], start: tuple[Quad, Quad, Quad], end: tuple[Quad, Quad, Quad]
) -> tuple[float, float, float, float, float, float, float, float]:
    """The deflections (u_fl … u_rr, v_fl … v_rr) after a substep: u̇ = −V_sx − |V_x| u/σ_κ,
    v̇ = −V_y − |V_x| v/σ_α, exact for the mean of the contact speeds at its start and end, bounded
    at σ·slip_limit (the patch slides beyond)."""
    d0 = _deflect_one(p, defl[0], defl[4], start, end, 0)
    d1 = _deflect_one(p, defl[1], defl[5], start, end, 1)
    d2 = _deflect_one(p, defl[2], defl[6], start, end, 2)
    d3 = _deflect_one(p, defl[3], defl[7], start, end, 3)
    return d0[0], d1[0], d2[0], d3[0], d0[1], d1[1], d2[1], d3[1]

@_compiled
def _relax(a: float) -> tuple[float, float]:
    """(e^{−a}, (1 − e^{−a})/a): the exact step of u̇ = −V − (|V_x|/σ) u over h with a = h|V_x|/σ."""
    if a < 1.0e-9:
        return 1.0 - a, 1.0 - 0.5 * a
    decay = math.exp(-a)
    return decay, -math.expm1(-a) / a


# ---- motors and clutches ------------------------------------------------------------------------
@_compiled
def _motor(p: Array, lag: float, command: float, omega: float) -> tuple[float, float, float]:
    """(lag state at the end, realized torque held over the substep, envelope limit) of one motor.

    The electromagnetic torque follows the command clamped to [−regen·T_lim, T_lim] through a
    first-order lag (exact for the held command); the substep holds the lag's exact mean over it,
    clamped to the envelope at the speed.
    """
    lim = torque_limit(omega, p[P.t_max], p[P.p_max], p[P.speed_max], p[P.taper])
    low = -p[P.regen] * lim
    target = min(max(command, low), lim)
    mean = target + (lag - target) * p[P.inv_mean]
    return target + (lag - target) * p[P.inv_decay], min(max(mean, low), lim), lim


@_compiled
def _friction(p: Array, fn: float, slip: float) -> float:
    """Sliding torque T_f (sign of the slip) of eq. 46 with the Stribeck μ_eq."""
    return slip_torque(
        fn, slip, p[P.k_c], p[P.mu_s], p[P.mu_k], p[P.omega_s], p[P.stribeck_exp], p[P.cap_slip]
    )  # fmt: skip


@_compiled
def _static_capacity(p: Array, fn: float) -> float:
    """Largest torque a sticking clutch holds: min(K_c μ_s F_N, T_c,max(lock)) (eqs. 41, 49)."""
    if fn < p[P.fn_open]:
        return 0.0
    return float(min(p[P.k_c] * p[P.mu_s] * fn, p[P.cap_lock]))


@_compiled
def _slide(
    x: Array, p: Array, config: int, fn: tuple[float, float], mean_slip: tuple[float, float],
    torque: tuple[float, float],
) -> tuple[float, float]:
    """Sliding torques re-evaluated at the substep's mean slip, ``x`` corrected by Γ (T' − T).

    ``x`` holds the end of the substep under the sliding torques ``torque`` of the start slip;
    eq. 46 at the mean slip of that prediction is the held torque that is second-order accurate in
    the step where the Stribeck μ_eq or the slip change fast (an engagement). A clutch whose mean
    slip changed sign keeps its torque (it sticks or reverses; :func:`_hold` decides).
    """
    new1, new2 = torque
    if torque[0] != 0.0 and mean_slip[0] * torque[0] > 0.0:
        new1 = _friction(p, fn[0], mean_slip[0])
    if torque[1] != 0.0 and mean_slip[1] * torque[1] > 0.0:
        new2 = _friction(p, fn[1], mean_slip[1])
    _correct(x, p, config, U.t_f1, new1 - torque[0], U.t_f2, new2 - torque[1])
    return new1, new2


@_compiled
def _correct(x: Array, p: Array, config: int, in1: int, delta1: float, in2: int, delta2: float) -> None:
    """x_d ← x_d + Γ_c[:, in1] Δ1 + Γ_c[:, in2] Δ2: the substep's end under changed held inputs (linearity)."""
    if delta1 == 0.0 and delta2 == 0.0:
        return
    d0 = X.driveline
    gam = P.gamma + N_STATE * N_INPUT * config
    for k in range(N_STATE):
        x[d0 + k] += p[gam + N_INPUT * k + in1] * delta1 + p[gam + N_INPUT * k + in2] * delta2


@_compiled
def _hold(
    x: Array, p: Array, config: int, fn: tuple[float, float], slip0: tuple[float, float],
    torque: tuple[float, float], stuck: tuple[bool, bool],
) -> tuple[float, float, bool, bool]:
    """The clutches that stick within this substep, and the torques they transmitted over it.

    ``x`` holds the driveline at the end of the substep under the sliding torques ``torque``. A
    sliding, engaged clutch whose slip reached zero within the substep (it reversed, or the members
    were at rest) transmits only the torque that brings its slip to zero at the end: the end state
    is linear in the held torques (Δω⁺ = Δω⁺(T) + G (T' − T), G = ∂Δω⁺/∂T_f from the rows of Γ),
    so T' solves G_HH (T'_H − T_H) = −Δω⁺_H for the holding set H. If T' exceeds the static
    capacity min(K_c μ_s F_N, T_c,max(lock)) the clutch cannot hold: it slides on, its friction now
    opposing the slip the held torques leave (the direction T' pushes), and the others are solved
    again. ``x`` is corrected by Γ (T' − T); momentum is conserved (the clutch torques are internal)
    and the energy the clutch dissipated is ∫T' Δω dt, counted by the caller. Returns (T'_1, T'_2,
    C1 sticks now, C2 sticks now).
    """
    d0 = X.driveline
    kd, ko = p[P.k_d], p[P.k_o]
    gam = P.gamma + N_STATE * N_INPUT * config
    # G_ij = ∂Δω_i⁺/∂T_fj: the slip rows (k_d, −k_o) over the motor speeds applied to Γ's columns
    l1, r1 = p[gam + N_INPUT * D.omega_ml + U.t_f1], p[gam + N_INPUT * D.omega_mr + U.t_f1]
    l2, r2 = p[gam + N_INPUT * D.omega_ml + U.t_f2], p[gam + N_INPUT * D.omega_mr + U.t_f2]
    g11, g21 = kd * l1 - ko * r1, kd * r1 - ko * l1
    g12, g22 = kd * l2 - ko * r2, kd * r2 - ko * l2
    w_ml, w_mr = x[d0 + D.omega_ml], x[d0 + D.omega_mr]
    end1, end2 = kd * w_ml - ko * w_mr, kd * w_mr - ko * w_ml
    fn_open = p[P.fn_open]
    hold1 = not stuck[0] and fn[0] > 0.0 and fn[0] >= fn_open and end1 * slip0[0] <= 0.0
    hold2 = not stuck[1] and fn[1] > 0.0 and fn[1] >= fn_open and end2 * slip0[1] <= 0.0
    t1, t2 = torque
    new1, new2 = t1, t2
    for _ in range(3):
        if not (hold1 or hold2):
            break
        # the end slips with the torques of the clutches that do not hold as they now are
        d1 = 0.0 if hold1 else new1 - t1
        d2 = 0.0 if hold2 else new2 - t2
        res1 = end1 + g11 * d1 + g12 * d2
        res2 = end2 + g21 * d1 + g22 * d2
        if hold1 and hold2:
            det = g11 * g22 - g12 * g21
            new1 = t1 + (g12 * res2 - g22 * res1) / det
            new2 = t2 + (g21 * res1 - g11 * res2) / det
        elif hold1:
            new1 = t1 - res1 / g11
        else:
            new2 = t2 - res2 / g22
        slides = False
        if hold1 and abs(new1) > _static_capacity(p, fn[0]):
            hold1, slides = False, True
            new1 = _friction(p, fn[0], math.copysign(1.0e-12, new1))
        if hold2 and abs(new2) > _static_capacity(p, fn[1]):
            hold2, slides = False, True
            new2 = _friction(p, fn[1], math.copysign(1.0e-12, new2))
        if not slides:
            break
    _correct(x, p, config, U.t_f1, new1 - t1, U.t_f2, new2 - t2)
    return new1, new2, hold1, hold2


@_compiled
def _clutch_input(x: Array, p: Array, stuck: int, psi: int, fn: float, slip: float) -> float:
    """Sliding torque of one clutch for this substep (0 while it sticks), after the break-away test."""
    if x[stuck] > 0.5:
        held = p[P.k_lock] * x[X.driveline + psi] + p[P.c_lock] * slip
        if abs(held) <= _static_capacity(p, fn):
            return 0.0
        # break away: the interface slides on; the compliance keeps its wind-up until the substep's
        # end loads it with the sliding torque (_substep)
        x[stuck] = 0.0
        if slip * held <= 0.0:
            slip = math.copysign(1.0e-12, held)
    return _friction(p, fn, slip)


@_compiled
def _load_coupling(x: Array, p: Array, psi: int, energy: int, torque: float) -> None:
    """ψ ← T_f/k_c for a sliding clutch; the change of ½k_c ψ² is taken from its slip energy (stored, not lost)."""
    k = p[P.k_lock]
    old = x[X.driveline + psi]
    new = torque / k
    x[energy] -= 0.5 * k * (new * new - old * old)
    x[X.driveline + psi] = new


# ---- driveline ----------------------------------------------------------------------------------
@_compiled
def _advance_driveline(x: Array, p: Array, config: int, u: tuple[float, float, float, float, float, float]) -> None:
    """x_d ← Φ_c x_d + Γ_c u: the exact step of the linear driveline (driveline.py).

    ``u`` is ordered as ``layout.DRIVELINE_INPUT``, the block of ``x`` as ``layout.DRIVELINE_STATE``
    (read into a fixed-size tuple first: registers, no allocation).
    """
    d0 = X.driveline
    old = to_fixed_tuple(x[d0 : d0 + N_STATE], N_STATE)
    phi = P.phi + N_STATE * N_STATE * config
    gam = P.gamma + N_STATE * N_INPUT * config
    for i in range(N_STATE):
        acc = 0.0
        for j in range(N_STATE):
            acc += p[phi + N_STATE * i + j] * old[j]
        for k in range(N_INPUT):
            acc += p[gam + N_INPUT * i + k] * u[k]
        x[d0 + i] = acc


@_compiled
def _mean(p: Array, config: int, state: int, z: tuple[float, ...]) -> float:
    """(1/h)∫ x_state ds over the substep from z = [x_d; u] (the rows S of driveline.step_integrals)."""
    row = P.integral + N_AUG * (N_STATE * config + state)
    acc = 0.0
    for j in range(N_AUG):
        acc += p[row + j] * z[j]
    return float(acc / p[P.h_sub])


@_compiled
def _dissipated(p: Array, config: int, damper: int, z: tuple[float, ...]) -> float:
    """zᵀ W z: the energy damper 0 (shafts), 1 or 2 (the couplings of C1, C2) dissipates over the substep."""
    w0 = P.dissipation + N_AUG * N_AUG * (3 * config + damper)
    acc = 0.0
    for i in range(N_AUG):
        row = 0.0
        for j in range(N_AUG):
            row += p[w0 + N_AUG * i + j] * z[j]
        acc += z[i] * row
    return acc


# ---- one substep --------------------------------------------------------------------------------
@_compiled
def _substep(
    x: Array,
    p: Array,
    y: Array,
    u_n1: float,
    u_n2: float,
    cmd_l: float,
    cmd_r: float,
    cos_fl: float,
    sin_fl: float,
    cos_fr: float,
    sin_fr: float,
) -> None:
    h = p[P.h_sub]
    w = 1.0 / p[P.n_sub]  # weight of this substep in the step means
    d0 = X.driveline
    kd, ko = p[P.k_d], p[P.k_o]
    r_w, j_w = p[P.r_w], p[P.j_w]

    # ball-ramp normal force, τ_a Ḟ_N + F_N = u_N (eq. 44), exact for the held input; the clutch
    # sees its mean over the substep
    fn1 = u_n1 + (x[X.normal_force_1] - u_n1) * p[P.act_mean]
    fn2 = u_n2 + (x[X.normal_force_2] - u_n2) * p[P.act_mean]
    x[X.normal_force_1] = u_n1 + (x[X.normal_force_1] - u_n1) * p[P.act_decay]
    x[X.normal_force_2] = u_n2 + (x[X.normal_force_2] - u_n2) * p[P.act_decay]

    # motors (eqs. 50–51 inputs): inverter lag, envelope at the current speed, traction only
    w_ml0, w_mr0 = x[d0 + D.omega_ml], x[d0 + D.omega_mr]
    lag_l, t_ml, lim_l = _motor(p, x[X.motor_torque_l], cmd_l, w_ml0)
    lag_r, t_mr, lim_r = _motor(p, x[X.motor_torque_r], cmd_r, w_mr0)
    x[X.motor_torque_l] = lag_l
    x[X.motor_torque_r] = lag_r
    y[Y.motor_torque_left] += w * t_ml
    y[Y.motor_torque_right] += w * t_mr
    # the limit that bound the torque over this step (AxleState's motor_torque_limit_*)
    y[Y.motor_torque_limit_left] += w * lim_l
    y[Y.motor_torque_limit_right] += w * lim_r

    # loads from the last tire forces (quasi-static transfer), friction per wheel at its load
    fz = loads(p, x[X.vx], x[X.force_x_sum], x[X.force_y_sum])
    mu = (
        _load_friction(p, y[Y.mu], fz[0]), _load_friction(p, y[Y.mu + 1], fz[1]),
        _load_friction(p, y[Y.mu + 2], fz[2]), _load_friction(p, y[Y.mu + 3], fz[3]),
    )  # fmt: skip
    geometry = _geometry(p, cos_fl, sin_fl, cos_fr, sin_fr)
    for i in range(4):
        y[Y.normal_load + i] += w * fz[i]
        y[Y.slip_ratio + i] = x[X.defl_long + i] / p[P.sigma_x]
        y[Y.slip_angle + i] = x[X.defl_lat + i] / p[P.sigma_y]  # tan α', turned into α' in step()

    # tires, body and wheels by Heun's method (second order): forces at the start, a prediction of
    # the end, forces there, and the mean of both held over the substep
    vx0, vy0, r0 = x[X.vx], x[X.vy], x[X.yaw_rate]
    om0 = (x[X.omega_fl], x[X.omega_fr], x[d0 + D.omega_wl], x[d0 + D.omega_wr])
    defl0 = to_fixed_tuple(x[X.defl_long : X.defl_long + 8], 8)
    slip0 = _contacts(p, vx0, vy0, r0, om0, geometry)
    fx0, fy0 = _tires(p, defl0, slip0, fz, mu)
    mrr0 = _rolling(p, fz, om0)
    rate0 = _body_rate(p, vx0, vy0, r0, fx0, fy0, geometry)

    # prediction: body and front wheels (Euler), clutches at the start slip, the driveline exactly
    vx1, vy1, r1 = vx0 + h * rate0[0], vy0 + h * rate0[1], r0 + h * rate0[2]
    om_fl1 = om0[0] - h * (r_w * fx0[0] + mrr0[0]) / j_w
    om_fr1 = om0[1] - h * (r_w * fx0[1] + mrr0[1]) / j_w
    dw1_0 = kd * w_ml0 - ko * w_mr0
    dw2_0 = kd * w_mr0 - ko * w_ml0
    tf1 = _clutch_input(x, p, X.stuck_1, D.psi_1, fn1, dw1_0)
    tf2 = _clutch_input(x, p, X.stuck_2, D.psi_2, fn2, dw2_0)
    stuck1 = x[X.stuck_1] > 0.5
    stuck2 = x[X.stuck_2] > 0.5
    config = (1 if stuck1 else 0) + (2 if stuck2 else 0)
    t_rl0 = r_w * fx0[2] + mrr0[2]
    t_rr0 = r_w * fx0[3] + mrr0[3]
    old = to_fixed_tuple(x[d0 : d0 + N_STATE], N_STATE)
    _advance_driveline(x, p, config, (t_ml, t_mr, t_rl0, t_rr0, tf1, tf2))

    # correction: the forces at the predicted end; the body, the wheels and the driveline (exactly,
    # by linearity in the held torques) under the mean forces
    om1 = (om_fl1, om_fr1, x[d0 + D.omega_wl], x[d0 + D.omega_wr])
    slip1 = _contacts(p, vx1, vy1, r1, om1, geometry)
    fx1, fy1 = _tires(p, _deflect(p, defl0, slip0, slip1), slip1, fz, mu)
    mrr1 = _rolling(p, fz, om1)
    rate1 = _body_rate(p, vx1, vy1, r1, fx1, fy1, geometry)
    x[X.vx] = vx0 + 0.5 * h * (rate0[0] + rate1[0])
    x[X.vy] = vy0 + 0.5 * h * (rate0[1] + rate1[1])
    x[X.yaw_rate] = r0 + 0.5 * h * (rate0[2] + rate1[2])
    x[X.omega_fl] = om0[0] - 0.5 * h * (r_w * (fx0[0] + fx1[0]) + mrr0[0] + mrr1[0]) / j_w
    x[X.omega_fr] = om0[1] - 0.5 * h * (r_w * (fx0[1] + fx1[1]) + mrr0[1] + mrr1[1]) / j_w
    t_rl = 0.5 * (t_rl0 + r_w * fx1[2] + mrr1[2])
    t_rr = 0.5 * (t_rr0 + r_w * fx1[3] + mrr1[3])
    _correct(x, p, config, U.t_rl, t_rl - t_rl0, U.t_rr, t_rr - t_rr0)
    # the next substep's loads from the forces at the end of this one
    x[X.force_x_sum] = rate1[5]
    x[X.force_y_sum] = rate1[6]
    y[Y.ax] += w * 0.5 * (rate0[3] + rate1[3])
    y[Y.ay] += w * 0.5 * (rate0[4] + rate1[4])
    for i in range(4):
        y[Y.fx + i] += w * 0.5 * (fx0[i] + fx1[i])
        y[Y.fy + i] += w * 0.5 * (fy0[i] + fy1[i])

    # sliding torques at the substep's mean slip (predictor–corrector, second order in the step)
    z = (*old, t_ml, t_mr, t_rl, t_rr, tf1, tf2)
    m_ml, m_mr = _mean(p, config, D.omega_ml, z), _mean(p, config, D.omega_mr, z)
    tf1, tf2 = _slide(x, p, config, (fn1, fn2), (kd * m_ml - ko * m_mr, kd * m_mr - ko * m_ml), (tf1, tf2))
    # stick events: a clutch whose slip reached zero within the substep transmits only the torque
    # that brings it to zero, then sticks
    tf1, tf2, event1, event2 = _hold(x, p, config, (fn1, fn2), (dw1_0, dw2_0), (tf1, tf2), (stuck1, stuck2))

    # energy over the substep, exact for the held inputs: motors in, rear tires out, clutch slip and
    # shaft damping lost; the mean speeds and dissipations are linear and quadratic in [x_d; u]
    z = (*old, t_ml, t_mr, t_rl, t_rr, tf1, tf2)
    m_ml, m_mr = _mean(p, config, D.omega_ml, z), _mean(p, config, D.omega_mr, z)
    m_dw1, m_dw2 = kd * m_ml - ko * m_mr, kd * m_mr - ko * m_ml
    x[X.e_motor] += h * (t_ml * m_ml + t_mr * m_mr)
    x[X.e_wheel] += h * (t_rl * _mean(p, config, D.omega_wl, z) + t_rr * _mean(p, config, D.omega_wr, z))
    x[X.e_shaft_damping] += _dissipated(p, config, 0, z)
    # realized T_c (positive from o toward d, eq. 15): −T_f, the coupling's mean torque while sticking
    if stuck1:
        x[X.e_clutch_1] += _dissipated(p, config, 1, z)
        y[Y.clutch_torque_c1] -= w * (p[P.k_lock] * _mean(p, config, D.psi_1, z) + p[P.c_lock] * m_dw1)
    else:
        x[X.e_clutch_1] += h * tf1 * m_dw1
        y[Y.clutch_torque_c1] -= w * tf1
    if stuck2:
        x[X.e_clutch_2] += _dissipated(p, config, 2, z)
        y[Y.clutch_torque_c2] -= w * (p[P.k_lock] * _mean(p, config, D.psi_2, z) + p[P.c_lock] * m_dw2)
    else:
        x[X.e_clutch_2] += h * tf2 * m_dw2
        y[Y.clutch_torque_c2] -= w * tf2
    # the coupling of eq. 49 is a compliance in series with the friction interface: while the
    # interface slides it carries the sliding torque, ψ = T_f/k_c, and its elastic energy is stored,
    # not dissipated; a clutch that stuck now holds from here on by the coupling, continuous in torque
    if not stuck1:
        _load_coupling(x, p, D.psi_1, X.e_clutch_1, tf1)
    if not stuck2:
        _load_coupling(x, p, D.psi_2, X.e_clutch_2, tf2)
    if event1:
        x[X.stuck_1] = 1.0
    if event2:
        x[X.stuck_2] = 1.0

    # tire deflections over the substep from the slip velocities at its start and its end
    om = (x[X.omega_fl], x[X.omega_fr], x[d0 + D.omega_wl], x[d0 + D.omega_wr])
    defl = _deflect(p, defl0, slip0, _contacts(p, x[X.vx], x[X.vy], x[X.yaw_rate], om, geometry))
    for i in range(8):
        x[X.defl_long + i] = defl[i]
    x[X.time] += h


# ---- one plant step -----------------------------------------------------------------------------
@_compiled
def step(
    x: Array,
    p: Array,
    y: Array,
    t_m_left: float,
    t_m_right: float,
    f_n_c1: float,
    f_n_c2: float,
    lock_c1: bool,
    lock_c2: bool,
    steer: float,
) -> None:
    """Advance the plant by one step n_sub·h_sub under held commands and fill ``y``.

    Commands: motor torques T_m* (N·m), ball-ramp normal forces F_N* (N) — a lock request clamps the
    ramp at F_N,max — and the front road-wheel angle δ_f (rad, positive left).
    """
    # ball-ramp dead time and saturation, u_N(t) = sat(F_N*(t − T_d), 0, F_N,max) (eq. 45)
    fn_max = p[P.fn_max]
    c1 = fn_max if lock_c1 else f_n_c1
    c2 = fn_max if lock_c2 else f_n_c2
    n_delay = int(p[P.n_delay])
    if n_delay > 0:
        k = int(x[X.ring_pos])
        d1, d2 = x[X.ring + k], x[X.ring + n_delay + k]
        x[X.ring + k] = c1
        x[X.ring + n_delay + k] = c2
        x[X.ring_pos] = float((k + 1) % n_delay)
    else:
        d1, d2 = c1, c2
    u_n1 = min(max(d1, 0.0), fn_max)
    u_n2 = min(max(d2, 0.0), fn_max)

    # front steering: parallel, blended toward Ackermann (inner wheel steers more)
    delta_l = steer
    delta_r = steer
    if p[P.ackermann] > 0.0 and steer != 0.0:
        wheelbase = p[P.a] + p[P.b]
        tan_d = math.tan(steer)
        half = 0.5 * p[P.track_f] * tan_d
        delta_l = steer + p[P.ackermann] * (math.atan(wheelbase * tan_d / (wheelbase - half)) - steer)
        delta_r = steer + p[P.ackermann] * (math.atan(wheelbase * tan_d / (wheelbase + half)) - steer)
    cos_fl, sin_fl = math.cos(delta_l), math.sin(delta_l)
    cos_fr, sin_fr = math.cos(delta_r), math.sin(delta_r)

    # road friction under each wheel: its own μ, or a patch's left/right μ at the wheel's position
    n_patch = int(p[P.n_patch])
    for i in range(4):
        pos = x[X.distance] + (p[P.a] if i < 2 else -p[P.b])
        mu = p[P.mu + i]
        for j in range(n_patch):
            if p[P.patch + j] <= pos < p[P.patch + n_patch + j]:
                mu = p[P.patch + (2 if i % 2 == 0 else 3) * n_patch + j]
        y[Y.mu + i] = mu

    # quantities held over each substep are reported as their means over the step
    for i in MEANS:
        y[i] = 0.0
    e1, e2 = x[X.e_clutch_1], x[X.e_clutch_2]
    for _ in range(int(p[P.n_sub])):
        _substep(x, p, y, u_n1, u_n2, t_m_left, t_m_right, cos_fl, sin_fl, cos_fr, sin_fr)
    # slip power (eq. 48): the clutches' dissipation over the step, over h
    h = p[P.h_sub] * p[P.n_sub]
    y[Y.clutch_slip_power_c1] = (x[X.e_clutch_1] - e1) / h
    y[Y.clutch_slip_power_c2] = (x[X.e_clutch_2] - e2) / h
    y[Y.clutch_slip_power] = y[Y.clutch_slip_power_c1] + y[Y.clutch_slip_power_c2]
    # the packs heated by that power and cooled to the oil, exact for the power held over the step
    c, ha, oil = p[P.heat_capacity], p[P.heat_transfer], p[P.oil_temperature]
    x[X.temperature_1], rejected_1 = pack_step(x[X.temperature_1], y[Y.clutch_slip_power_c1], oil, ha, c, h)
    x[X.temperature_2], rejected_2 = pack_step(x[X.temperature_2], y[Y.clutch_slip_power_c2], oil, ha, c, h)
    x[X.heat_rejected_1] += rejected_1
    x[X.heat_rejected_2] += rejected_2

    # pose and travelled distance at the plant step
    vx, vy, r = x[X.vx], x[X.vy], x[X.yaw_rate]
    x[X.yaw] += h * r
    x[X.pos_x] += h * (vx * math.cos(x[X.yaw]) - vy * math.sin(x[X.yaw]))
    x[X.pos_y] += h * (vx * math.sin(x[X.yaw]) + vy * math.cos(x[X.yaw]))
    x[X.distance] += h * math.sqrt(vx * vx + vy * vy)
    _outputs(x, p, y, steer)


@_compiled
def _outputs(x: Array, p: Array, y: Array, steer: float) -> None:
    """The AxleState and VehicleState values at the end of the step (forces: those applied over it)."""
    d0 = X.driveline
    kd, ko, kg = p[P.k_d], p[P.k_o], p[P.k_g]
    w_ml, w_mr = x[d0 + D.omega_ml], x[d0 + D.omega_mr]
    w_wl, w_wr = x[d0 + D.omega_wl], x[d0 + D.omega_wr]
    y[Y.motor_speed_left] = w_ml
    y[Y.motor_speed_right] = w_mr
    y[Y.split_ring_speed_left] = kd * w_ml
    y[Y.split_ring_speed_right] = kd * w_mr
    y[Y.output_speed_left] = ko * w_ml
    y[Y.output_speed_right] = ko * w_mr
    y[Y.wheel_speed_left] = w_wl
    y[Y.wheel_speed_right] = w_wr
    g = kg * ko
    y[Y.shaft_torque_left] = p[P.k_s] * x[d0 + D.phi_l] + p[P.c_s] * (g * w_ml - w_wl)
    y[Y.shaft_torque_right] = p[P.k_s] * x[d0 + D.phi_r] + p[P.c_s] * (g * w_mr - w_wr)
    dw1 = kd * w_ml - ko * w_mr
    dw2 = kd * w_mr - ko * w_ml
    stuck1 = x[X.stuck_1] > 0.5
    stuck2 = x[X.stuck_2] > 0.5
    y[Y.clutch_slip_speed_c1] = dw1
    y[Y.clutch_slip_speed_c2] = dw2
    fn1, fn2 = x[X.normal_force_1], x[X.normal_force_2]
    y[Y.clutch_normal_force_c1] = fn1
    y[Y.clutch_normal_force_c2] = fn2
    y[Y.clutch_locked_c1] = 1.0 if stuck1 else 0.0
    y[Y.clutch_locked_c2] = 1.0 if stuck2 else 0.0
    y[Y.clutch_energy] = x[X.e_clutch_1] + x[X.e_clutch_2]
    y[Y.clutch_energy_c1] = x[X.e_clutch_1]
    y[Y.clutch_energy_c2] = x[X.e_clutch_2]
    y[Y.clutch_temperature_c1] = x[X.temperature_1]
    y[Y.clutch_temperature_c2] = x[X.temperature_2]
    state1 = 2 if stuck1 else (1 if fn1 >= p[P.fn_open] else 0)
    state2 = 2 if stuck2 else (1 if fn2 >= p[P.fn_open] else 0)
    y[Y.clutch_state_c1] = float(state1)
    y[Y.clutch_state_c2] = float(state2)
    y[Y.mode] = float(MODE_OF_STATES[3 * state1 + state2])
    y[Y.wheel_torque_left], y[Y.wheel_torque_right] = wheel_torques_of(
        p[P.i_w], p[P.k_1], p[P.k_2], y[Y.motor_torque_left], y[Y.motor_torque_right],
        y[Y.clutch_torque_c1], y[Y.clutch_torque_c2],
    )  # fmt: skip

    y[Y.x] = x[X.pos_x]
    y[Y.y] = x[X.pos_y]
    y[Y.yaw] = x[X.yaw]
    y[Y.vx] = x[X.vx]
    y[Y.vy] = x[X.vy]
    y[Y.yaw_rate] = x[X.yaw_rate]
    y[Y.steer_angle] = steer
    y[Y.distance] = x[X.distance]
    y[Y.wheel_speed] = x[X.omega_fl]
    y[Y.wheel_speed + 1] = x[X.omega_fr]
    y[Y.wheel_speed + 2] = w_wl
    y[Y.wheel_speed + 3] = w_wr
    for i in range(4):
        y[Y.slip_angle + i] = math.atan(y[Y.slip_angle + i])


@_compiled
def run(x: Array, p: Array, y: Array, commands: Array, out: Array, columns: NDArray[np.int64]) -> None:
    """Steps in a compiled loop: row k of ``commands`` = (T_mL*, T_mR*, F_N1*, F_N2*, lock1, lock2, δ_f).

    Row k of ``out`` receives ``y[columns]`` after step k. For benchmarks and batch studies.
    """
    for k in range(commands.shape[0]):
        c = commands[k]
        step(x, p, y, c[0], c[1], c[2], c[3], c[4] > 0.5, c[5] > 0.5, c[6])
        for j in range(columns.shape[0]):
            out[k, j] = y[columns[j]]
