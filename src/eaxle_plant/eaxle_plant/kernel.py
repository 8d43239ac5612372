"""The compiled plant kernel: one fixed step of motors, clutches, driveline, tires and body.

Every function numba compiles lives in this one file; the arrays it works on are laid out by
:mod:`eaxle_plant.layout` and addressed only through its index tuples (``x[X.vx]``, ``p[P.k_d]``,
``y[Y.fx + i]``), which numba freezes into the machine code as constants. Three functions come
from eaxle_model and are compiled from eaxle_model's own code: the motor envelope
``envelope.torque_limit`` and the clutch law ``friction.mu_eq``/``friction.slip_torque``.

The on-disk cache invalidates itself. numba keys a cached function by its own file (modification
time, size) and bytecode; it would not notice an edit to the eaxle_model functions compiled in or
to the layouts frozen in. Every function here is therefore compiled with
:func:`eaxle_plant.jitcache.stamped_njit` under :data:`CACHE_STAMP`, a SHA-256 over the source of
the eaxle_model modules in :data:`COMPILED_IN` and the layouts' description: a change to any of
them compiles the kernel anew (≈ 3.5 s) on the next import instead of loading stale code.

Arrays (float64, no Python objects in the loop; :mod:`eaxle_plant.plant` packs and reads them):
the state ``x`` (:data:`eaxle_plant.layout.STATE_LAYOUT`), the parameters ``p`` (``PARAM_LAYOUT``: scalars,
the driveline transition matrices Φ, Γ of the four clutch configurations, the μ patches), the
outputs ``y`` (``OUTPUT_LAYOUT``: the AxleState and VehicleState fields in message order).

One call of :func:`step` advances one plant step h = n_sub·h_sub:

1. ball-ramp delay line (eq. 45), the steering geometry and the road μ per wheel, once per step;
2. per substep (semi-implicit, fixed h_sub):
   ball-ramp lag (eq. 44, exact), motor lag and envelope; loads from the previous tire forces;
   tire forces from the transient deflections; body velocities; front wheels; clutch stick/slip
   decisions; the driveline by its exact transition (stable at the lock stiffness); stick events;
   tire deflections from the new velocities; energy accounting;
3. pose and distance, outputs.

Clutch friction is a reset-integrator model (as the paper's AMESim submodel, §4.4): sliding, the
torque is eq. 46 with the Stribeck μ_eq; when the slip reverses against the friction torque within
a substep the clutch sticks (the members' relative speed is removed by an inelastic projection that
conserves momentum, its kinetic-energy loss counted as slip energy) and from then on transmits the
lock coupling of eq. 49 from ψ = 0; it breaks away when that torque exceeds the static capacity
min(K_c μ_s F_N, T_c,max(lock)), releasing the coupling's elastic energy as slip energy. μ_s > μ_k,
so stick–slip appears where a clutch is driven near its capacity.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numba.extending import register_jitable
from numba.np.unsafe.ndarray import to_fixed_tuple as _to_fixed_tuple
from numpy.typing import NDArray

from eaxle_model import envelope, friction
from eaxle_plant.jitcache import stamp, stamped_njit
from eaxle_plant.layout import LAYOUTS, N_INPUT, N_STATE, D, P, X, Y

#: The eaxle_model modules whose functions the kernel compiles in.
COMPILED_IN = (envelope, friction)
#: The key of the kernel's cache entries: those modules' source and every layout.
CACHE_STAMP = stamp(COMPILED_IN, (layout.describe() for layout in LAYOUTS))
_compiled = stamped_njit(CACHE_STAMP)

# eaxle_model's scalar kernels, compiled from their own source (no copies)
register_jitable(friction.mu_eq)
torque_limit = _compiled(envelope.torque_limit)
slip_torque = _compiled(friction.slip_torque)

Array = NDArray[np.float64]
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


# ---- motors and clutches ------------------------------------------------------------------------
@_compiled
def _motor(p: Array, lag: float, command: float, omega: float) -> tuple[float, float, float]:
    """(new lag state, realized torque, envelope limit applied) of one motor over a substep.

    The electromagnetic torque follows the command clamped to [−regen·T_lim, T_lim] through a
    first-order lag (exact for the held command) and is clamped to the envelope at the speed.
    """
    lim = torque_limit(omega, p[P.t_max], p[P.p_max], p[P.speed_max], p[P.taper])
    low = -p[P.regen] * lim
    target = min(max(command, low), lim)
    lag = target + (lag - target) * p[P.inv_decay]
    return lag, min(max(lag, low), lim), lim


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
def _stick(x: Array, p: Array, event1: bool, event2: bool) -> None:
    """Remove the relative speed of the clutches that stick now by a momentum-conserving projection.

    The impulse acts on the motor shafts along M⁻¹cᵀ (c: the slip's row over [ω_mL, ω_mR]); its
    kinetic-energy loss ½Δωᵀ(C M⁻¹ Cᵀ)⁻¹Δω is slip energy. A clutch already sticking is held too.
    """
    d0 = X.driveline
    kd, ko, jm = p[P.k_d], p[P.k_o], p[P.j_m]
    wl, wr = x[d0 + D.omega_ml], x[d0 + D.omega_mr]
    dw1 = kd * wl - ko * wr
    dw2 = kd * wr - ko * wl
    g = (kd * kd + ko * ko) / jm
    hold1 = event1 or x[X.stuck_1] > 0.5
    hold2 = event2 or x[X.stuck_2] > 0.5
    if hold1 and hold2:
        g12 = -2.0 * kd * ko / jm
        det = g * g - g12 * g12
        l1 = (g * dw1 - g12 * dw2) / det
        l2 = (g * dw2 - g12 * dw1) / det
        loss = 0.5 * (l1 * dw1 + l2 * dw2)
        single1 = 0.5 * dw1 * dw1
        single2 = 0.5 * dw2 * dw2
        share1 = single1 / (single1 + single2) if single1 + single2 > 0.0 else 0.5
        x[X.e_clutch_1] += loss * share1
        x[X.e_clutch_2] += loss * (1.0 - share1)
    elif hold1:
        l1, l2 = dw1 / g, 0.0
        x[X.e_clutch_1] += 0.5 * dw1 * l1
    else:
        l1, l2 = 0.0, dw2 / g
        x[X.e_clutch_2] += 0.5 * dw2 * l2
    x[d0 + D.omega_ml] = wl - (kd * l1 - ko * l2) / jm
    x[d0 + D.omega_mr] = wr - (kd * l2 - ko * l1) / jm
    if event1:
        x[X.stuck_1] = 1.0
        x[d0 + D.psi_1] = 0.0
    if event2:
        x[X.stuck_2] = 1.0
        x[d0 + D.psi_2] = 0.0


@_compiled
def _clutch_input(x: Array, p: Array, stuck: int, psi: int, fn: float, slip: float) -> float:
    """Sliding torque of one clutch for this substep (0 while it sticks), after the break-away test."""
    if x[stuck] > 0.5:
        held = p[P.k_lock] * x[X.driveline + psi] + p[P.c_lock] * slip
        if abs(held) <= _static_capacity(p, fn):
            return 0.0
        # break away: the coupling's elastic energy is dissipated, friction takes over continuously
        energy = X.e_clutch_1 if stuck == X.stuck_1 else X.e_clutch_2
        x[energy] += 0.5 * p[P.k_lock] * x[X.driveline + psi] ** 2
        x[stuck] = 0.0
        x[X.driveline + psi] = 0.0
        if slip * held <= 0.0:
            slip = math.copysign(1.0e-12, held)
    return _friction(p, fn, slip)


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
    d0 = X.driveline
    kd, ko, g = p[P.k_d], p[P.k_o], p[P.k_g] * p[P.k_o]
    r_w = p[P.r_w]

    # ball-ramp normal force, τ_a Ḟ_N + F_N = u_N (eq. 44), exact for the held input
    fn1 = u_n1 + (x[X.normal_force_1] - u_n1) * p[P.act_decay]
    fn2 = u_n2 + (x[X.normal_force_2] - u_n2) * p[P.act_decay]
    x[X.normal_force_1] = fn1
    x[X.normal_force_2] = fn2

    # motors (eqs. 50–51 inputs): inverter lag, envelope at the current speed, traction only
    w_ml0, w_mr0 = x[d0 + D.omega_ml], x[d0 + D.omega_mr]
    lag_l, t_ml, lim_l = _motor(p, x[X.motor_torque_l], cmd_l, w_ml0)
    lag_r, t_mr, lim_r = _motor(p, x[X.motor_torque_r], cmd_r, w_mr0)
    x[X.motor_torque_l] = lag_l
    x[X.motor_torque_r] = lag_r
    y[Y.motor_torque_left] = t_ml
    y[Y.motor_torque_right] = t_mr
    # the limit that bound the torque over this step (AxleState's motor_torque_limit_*)
    y[Y.motor_torque_limit_left] = lim_l
    y[Y.motor_torque_limit_right] = lim_r

    # loads: weight, downforce, quasi-static load transfer from the last tire forces
    vx, vy, r = x[X.vx], x[X.vy], x[X.yaw_rate]
    a, b = p[P.a], p[P.b]
    wheelbase = a + b
    lift = p[P.lift] * vx * vx
    fz_front = (p[P.gravity_z] * b - x[X.force_x_sum] * p[P.h_cg]) / wheelbase + lift * p[P.aero_front]
    fz_rear = (p[P.gravity_z] * a + x[X.force_x_sum] * p[P.h_cg]) / wheelbase + lift * (1.0 - p[P.aero_front])
    roll = x[X.force_y_sum] * p[P.h_cg]
    dfz_f = p[P.roll_front] * roll / p[P.track_f]
    dfz_r = (1.0 - p[P.roll_front]) * roll / p[P.track_r]
    fz = (
        max(0.5 * fz_front - dfz_f, 0.0),
        max(0.5 * fz_front + dfz_f, 0.0),
        max(0.5 * fz_rear - dfz_r, 0.0),
        max(0.5 * fz_rear + dfz_r, 0.0),
    )

    # tire forces from the transient deflections (tire.py); wheel order fl, fr, rl, rr
    half_f, half_r = 0.5 * p[P.track_f], 0.5 * p[P.track_r]
    xs = (a, a, -b, -b)
    ys = (half_f, -half_f, half_r, -half_r)
    cs = (cos_fl, cos_fr, 1.0, 1.0)
    sn = (sin_fl, sin_fr, 0.0, 0.0)
    omega = (x[X.omega_fl], x[X.omega_fr], x[d0 + D.omega_wl], x[d0 + D.omega_wr])
    sig_x, sig_y = p[P.sigma_x], p[P.sigma_y]
    fx_sum = 0.0
    fy_sum = 0.0
    mz = 0.0
    for i in range(4):
        vxb = vx - r * ys[i]
        vyb = vy + r * xs[i]
        vxw = vxb * cs[i] + vyb * sn[i]
        vyw = -vxb * sn[i] + vyb * cs[i]
        vsx = vxw - omega[i] * r_w
        kappa = x[X.defl_long + i] / sig_x
        tan_alpha = x[X.defl_lat + i] / sig_y
        k_x = p[P.c_kx] * fz[i]
        k_y = cornering_stiffness(fz[i], p[P.ky1], p[P.ky2], p[P.fz0])
        speed = abs(vxw)
        if speed < p[P.v_low] and fz[i] > 0.0:
            damping = p[P.k_vlow] * 0.5 * (1.0 + math.cos(math.pi * speed / p[P.v_low]))
            kappa -= damping * vsx / k_x
            tan_alpha -= damping * vyw / k_y
        f_x, f_y = tire_forces(
            kappa, tan_alpha, fz[i], y[Y.mu + i], k_x, k_y,
            p[P.c_x], p[P.c_y], p[P.e_x], p[P.e_y], p[P.peak_x], p[P.peak_y],
        )  # fmt: skip
        fxb = f_x * cs[i] - f_y * sn[i]
        fyb = f_x * sn[i] + f_y * cs[i]
        fx_sum += fxb
        fy_sum += fyb
        mz += xs[i] * fyb - ys[i] * fxb
        y[Y.normal_load + i] = fz[i]
        y[Y.slip_ratio + i] = x[X.defl_long + i] / sig_x
        y[Y.slip_angle + i] = x[X.defl_lat + i] / sig_y  # tan α', turned into α' in step()
        y[Y.fx + i] = f_x
        y[Y.fy + i] = f_y

    # rolling resistance: a wheel moment f_r F_z R_w with a smooth sign over ±rolling_speed
    m_rr = (
        p[P.f_r] * fz[0] * r_w * min(max(omega[0] * r_w / p[P.v_rr], -1.0), 1.0),
        p[P.f_r] * fz[1] * r_w * min(max(omega[1] * r_w / p[P.v_rr], -1.0), 1.0),
        p[P.f_r] * fz[2] * r_w * min(max(omega[2] * r_w / p[P.v_rr], -1.0), 1.0),
        p[P.f_r] * fz[3] * r_w * min(max(omega[3] * r_w / p[P.v_rr], -1.0), 1.0),
    )

    # body (planar, body axes): m(v̇_x − r v_y) = ΣF_x − F_D − m g sin θ, m(v̇_y + r v_x) = ΣF_y, I_z ṙ = M_z
    m = p[P.mass]
    ax = (fx_sum - p[P.drag] * vx * abs(vx) - p[P.gravity_x]) / m
    ay = fy_sum / m
    x[X.vx] = vx + h * (ax + r * vy)
    x[X.vy] = vy + h * (ay - r * vx)
    x[X.yaw_rate] = r + h * mz / p[P.i_z]
    x[X.force_x_sum] = fx_sum
    x[X.force_y_sum] = fy_sum
    y[Y.ax] = ax
    y[Y.ay] = ay

    # front wheels roll freely: J_w ω̇ = −R_w F_x − M_rr
    x[X.omega_fl] = omega[0] - h * (r_w * y[Y.fx] + m_rr[0]) / p[P.j_w]
    x[X.omega_fr] = omega[1] - h * (r_w * y[Y.fx + 1] + m_rr[1]) / p[P.j_w]

    # clutches: break-away test, sliding torques (eqs. 46–47)
    w_wl0, w_wr0 = omega[2], omega[3]
    dw1_0 = kd * w_ml0 - ko * w_mr0
    dw2_0 = kd * w_mr0 - ko * w_ml0
    tf1 = _clutch_input(x, p, X.stuck_1, D.psi_1, fn1, dw1_0)
    tf2 = _clutch_input(x, p, X.stuck_2, D.psi_2, fn2, dw2_0)
    stuck1 = x[X.stuck_1] > 0.5
    stuck2 = x[X.stuck_2] > 0.5
    dphi_l0 = g * w_ml0 - w_wl0
    dphi_r0 = g * w_mr0 - w_wr0

    # driveline, exact for the held inputs (stable at the lock stiffness)
    t_rl = r_w * y[Y.fx + 2] + m_rr[2]
    t_rr = r_w * y[Y.fx + 3] + m_rr[3]
    config = (1 if stuck1 else 0) + (2 if stuck2 else 0)
    _advance_driveline(x, p, config, (t_ml, t_mr, t_rl, t_rr, tf1, tf2))
    w_ml, w_mr = x[d0 + D.omega_ml], x[d0 + D.omega_mr]
    w_wl, w_wr = x[d0 + D.omega_wl], x[d0 + D.omega_wr]
    dw1 = kd * w_ml - ko * w_mr
    dw2 = kd * w_mr - ko * w_ml

    # energy: motors in, rear tires out, clutch slip and shaft damping lost (trapezoidal)
    x[X.e_motor] += 0.5 * h * (t_ml * (w_ml0 + w_ml) + t_mr * (w_mr0 + w_mr))
    x[X.e_wheel] += 0.5 * h * (t_rl * (w_wl0 + w_wl) + t_rr * (w_wr0 + w_wr))
    dphi_l = g * w_ml - w_wl
    dphi_r = g * w_mr - w_wr
    x[X.e_shaft_damping] += (
        0.5 * h * p[P.c_s] * (dphi_l0 * dphi_l0 + dphi_l * dphi_l + dphi_r0 * dphi_r0 + dphi_r * dphi_r)
    )
    if stuck1:
        x[X.e_clutch_1] += 0.5 * h * p[P.c_lock] * (dw1_0 * dw1_0 + dw1 * dw1)
    else:
        x[X.e_clutch_1] += 0.5 * h * tf1 * (dw1_0 + dw1)
    if stuck2:
        x[X.e_clutch_2] += 0.5 * h * p[P.c_lock] * (dw2_0 * dw2_0 + dw2 * dw2)
    else:
        x[X.e_clutch_2] += 0.5 * h * tf2 * (dw2_0 + dw2)

    # realized T_c (positive from o toward d, eq. 15): −T_f, the coupling's torque while sticking
    y[Y.clutch_torque_c1] = -(p[P.k_lock] * x[d0 + D.psi_1] + p[P.c_lock] * dw1) if stuck1 else -tf1
    y[Y.clutch_torque_c2] = -(p[P.k_lock] * x[d0 + D.psi_2] + p[P.c_lock] * dw2) if stuck2 else -tf2

    # stick events: the slip reversed against the friction torque (or the members were at rest)
    fn_open = p[P.fn_open]
    event1 = not stuck1 and fn1 > 0.0 and fn1 >= fn_open and (tf1 == 0.0 or dw1 * tf1 <= 0.0)
    event2 = not stuck2 and fn2 > 0.0 and fn2 >= fn_open and (tf2 == 0.0 or dw2 * tf2 <= 0.0)
    if event1 or event2:
        _stick(x, p, event1, event2)

    # tire deflections from the new velocities: u̇ = −V_sx − |V_x| u/σ (implicit in the decay)
    vx, vy, r = x[X.vx], x[X.vy], x[X.yaw_rate]
    omega = (x[X.omega_fl], x[X.omega_fr], x[d0 + D.omega_wl], x[d0 + D.omega_wr])
    lim_x = sig_x * p[P.slip_limit]
    lim_y = sig_y * p[P.slip_limit]
    for i in range(4):
        vxb = vx - r * ys[i]
        vyb = vy + r * xs[i]
        vxw = vxb * cs[i] + vyb * sn[i]
        vyw = -vxb * sn[i] + vyb * cs[i]
        vsx = vxw - omega[i] * r_w
        speed = abs(vxw)
        u = (x[X.defl_long + i] - h * vsx) / (1.0 + h * speed / sig_x)
        v = (x[X.defl_lat + i] - h * vyw) / (1.0 + h * speed / sig_y)
        x[X.defl_long + i] = min(max(u, -lim_x), lim_x)
        x[X.defl_lat + i] = min(max(v, -lim_y), lim_y)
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

    for _ in range(int(p[P.n_sub])):
        _substep(x, p, y, u_n1, u_n2, t_m_left, t_m_right, cos_fl, sin_fl, cos_fr, sin_fr)

    # pose and travelled distance at the plant step
    h = p[P.h_sub] * p[P.n_sub]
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
    # slip power P_slip = |T_c·Δω_c| (eq. 48)
    p1 = abs(y[Y.clutch_torque_c1] * dw1)
    p2 = abs(y[Y.clutch_torque_c2] * dw2)
    y[Y.clutch_slip_power] = p1 + p2
    y[Y.clutch_slip_power_c1] = p1
    y[Y.clutch_slip_power_c2] = p2
    y[Y.clutch_energy] = x[X.e_clutch_1] + x[X.e_clutch_2]
    y[Y.clutch_energy_c1] = x[X.e_clutch_1]
    y[Y.clutch_energy_c2] = x[X.e_clutch_2]
    y[Y.clutch_state_c1] = 2.0 if stuck1 else (1.0 if fn1 >= p[P.fn_open] else 0.0)
    y[Y.clutch_state_c2] = 2.0 if stuck2 else (1.0 if fn2 >= p[P.fn_open] else 0.0)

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
