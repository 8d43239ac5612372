"""Traction control: a slip-ratio limit per driven wheel, acting as an upper bound on its torque in the allocation.

The same in every mode: each rear wheel gets a bound T_w,max on its drive torque, which the allocator
honours as one more linear constraint (:mod:`eaxle_tv.allocation`); in Mode 2B that bound caps the
aggregated torque on the gripping wheel, the overdriven one carrying nothing anyway.

**Slip as the tire sees it.** The controller observes the tire's transient longitudinal slip κ'
(Pacejka 2012 §7.2, the plant's model) from the wheel speed ω_w and the wheel centre's ground speed
V = v_x ∓ r·t_r/2 (left −, right +) with the relaxation length σ_κ:

    u̇ = (ω_w R_w − V) − |V|·u/σ_κ,   κ' = u/σ_κ,   |κ'| ≤ 1 (beyond, the contact patch slides).

At speed κ' settles to the kinematic slip ratio (ω_w R_w − V)/|V|; in a launch from standstill,
where that ratio is undefined, it is the slip distance accumulated over σ_κ, which is what the
tire's force follows. The step is the exact solution over Δt for a constant slip speed.

**Where the peak is.** With the Magic Formula's similarity for friction (Pacejka 2012 §4.3.2: the
road's μ scales the peak, the slip stiffness stays the tire's) the slip of the force peak is
proportional to μ: κ_peak = (Bx_peak·C_x/c_x)·μ (``peak_slip_per_mu``; 0.077 for the plant's tire,
κ_peak = 0.09 at μ = 1.2, 0.27 at μ = 3.5), so no fixed slip limit suits every road. The
controller estimates the friction the wheel uses, μ̂ = F̂_x/F̂_z, from the half-shaft torque T_s and
the wheel's acceleration, R_w F̂_x = T_s − J_w ω̇_w, and the normal load with the longitudinal
transfer, F̂_z = m(g·a + a_x h)/(2L) (low-passed with ``estimate_time``), and limits the slip to
κ_max = ρ·(κ_peak/μ)·max(μ̂, μ_min). Below the peak the force grows with slip and μ̂ with it, and
κ_max stays ahead of κ' (the Magic Formula's initial slope is C_x·Bx_peak = 2.3 times the
secant to the peak); at the peak μ̂ = μ and κ_max = ρ·κ_peak: the iteration settles on the peak
whatever μ is.

**Limit.** The deflection is to approach σ_κ·κ_max no faster than with the time constant τ:
u̇* = (σ_κ κ_max − u)/τ, i.e. the wheel may slip at s* = u̇* + |V|·u/σ_κ. When its slip speed
s = ω_w R_w − V exceeds s*, a PI on the excess (the wheel's speed responds to its torque as an
integrator, J ω̇_w = T_w − R_w F_x) bounds the torque: I ← I − k_i (s − s*) Δt, T_w,max =
max(0, I − k_p (s − s*)), started bumplessly at the torque the wheel carried (I = T_w). At the
limit I settles on the torque the road carries at κ_max plus what accelerates the wheel. Once the
bound the last allocation was given stood ``release_margin`` above the torque it gave the wheel
while s < s* (the limit did not bind: the driver asks less than the road carries) the limit is
lifted (T_w,max = ∞). The comparison is with that step's bound, not the new one: as the slip falls
back below s* the proportional term raises the bound by k_p·|s − s*| within one step, and read
against the torque the old bound allowed that looked like a request below the limit; behind the
locked pair of Mode 2B (both motors, the overdriven wheel and the lock's inertia on one tire) the
lifted limit let the whole aggregated torque onto a wheel already at its slip limit, which spun it
onto the falling side of the Magic Formula for ≈ 0.1 s at every release.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from eaxle_params.schema import schema, spec
from eaxle_plant.jitcache import stamp, stamped_njit, vector
from eaxle_tv import clip as clip_module
from eaxle_tv.vehicle import G, VehicleModel

_compiled = stamped_njit(stamp((clip_module,), ()))
clip = _compiled(clip_module.clip)

#: |κ'| beyond which the contact patch slides (the deflection does not grow further).
SLIP_BOUND = 1.0

#: Indices of the parameter vector (:func:`parameters`).
ENABLED, PEAK_SLIP, MARGIN, MU_MIN, TAU_MU, J_W, SIGMA, TAU, KP, KI, RELEASE = range(11)
RADIUS, HALF_TRACK, LOAD_STATIC, LOAD_PER_ACCEL = range(11, 15)
N_PARAMS = 15


@schema
class TractionParams:
    """Slip-ratio limit of the driven (rear) wheels."""

    enabled: bool = spec("1", "limit each driven wheel's torque so that it stays below its tire's force peak")
    peak_slip_per_mu: float = spec("1", "κ_peak/μ of the tire, Bx_peak·C_x/c_x (Magic Formula similarity)", 0.001, 1.0)
    slip_margin: float = spec("1", "ρ, the slip limit as a fraction of the estimated peak slip", 0.1, 3.0)
    mu_min: float = spec("1", "μ_min, the least friction the slip limit assumes", 0.01, 5.0)
    estimate_time: float = spec("s", "low-pass time constant of the friction estimate μ̂", 1.0e-4, 1.0)
    wheel_inertia: float = spec("kg·m²", "J_w, one rear wheel with hub and disc", 0.01, 10.0)
    relaxation_length: float = spec("m", "σ_κ of the slip observer (the tire's)", 0.005, 2.0)
    time_constant: float = spec("s", "τ, how fast the slip may approach its limit", 1.0e-3, 1.0)
    kp: float = spec("N·m·s/m", "proportional gain, wheel torque per m/s of slip speed above s*", 0.0, 1.0e6)
    ki: float = spec("N·m/m", "integral gain, wheel torque per m of slip above s*", 0.0, 1.0e8)
    release_margin: float = spec("N·m", "lift the limit once it stands this far above the wheel's torque", 0.0, 1.0e4)


class WheelSlip(NamedTuple):
    """One wheel's observer and limiter state."""

    deflection: float = 0.0  # u, the contact patch's longitudinal deflection, m
    integral: float = 0.0  # I, N·m of wheel torque (meaningful while limited)
    limited: bool = False
    wheel_speed: float = math.nan  # ω_w of the last step, rad/s (NaN: none yet)
    friction: float = 0.0  # μ̂, the friction the wheel uses (low-passed), 1
    bound: float = math.inf  # T_w,max given to the last allocation, N·m (∞: not limited)


class TractionState(NamedTuple):
    """Both driven wheels."""

    left: WheelSlip = WheelSlip()
    right: WheelSlip = WheelSlip()


class TractionOutput(NamedTuple):
    """One step's slip estimates and the wheel-torque bounds for the allocation."""

    slip_left: float  # κ'_L, 1
    slip_right: float  # κ'_R, 1
    friction_left: float  # μ̂_L, 1
    friction_right: float  # μ̂_R, 1
    limit_left: float  # T_wL,max, N·m (∞: not limited)
    limit_right: float  # T_wR,max, N·m (∞: not limited)

    @property
    def limits(self) -> tuple[float, float]:
        """(T_wL,max, T_wR,max) as :meth:`~eaxle_tv.allocation.Allocator.allocate` takes them."""
        return self.limit_left, self.limit_right

    def drive_limit(self, delta_tw: float) -> float:
        """The largest T_Σ = T_wL + T_wR whose wheel torques at ΔT_w = T_wL − T_wR keep both bounds, ≥ 0.

        Traction control takes drive torque away; it never adds a yaw moment. Given the bounds alone,
        the allocation would keep T_Σ first and shift the capped wheel's share onto the other one,
        turning a slipping inner wheel into an unrequested ΔT_w toward oversteer.
        """
        return float(drive_limit(self.limit_left, self.limit_right, delta_tw))


def parameters(vehicle: VehicleModel, p: TractionParams) -> NDArray[np.float64]:
    """The traction control as the compiled step reads it."""
    m, big_l = vehicle.mass, vehicle.wheelbase
    values = {
        ENABLED: float(p.enabled), PEAK_SLIP: p.peak_slip_per_mu, MARGIN: p.slip_margin, MU_MIN: p.mu_min,
        TAU_MU: p.estimate_time, J_W: p.wheel_inertia, SIGMA: p.relaxation_length, TAU: p.time_constant,
        KP: p.kp, KI: p.ki, RELEASE: p.release_margin, RADIUS: vehicle.wheel_radius,
        HALF_TRACK: 0.5 * vehicle.track_rear,
        LOAD_STATIC: 0.5 * m * G * vehicle.cg_to_front / big_l,  # N per rear wheel at rest
        LOAD_PER_ACCEL: 0.5 * m * vehicle.cg_height / big_l,  # N per m/s² of a_x
    }  # fmt: skip
    return vector(values, N_PARAMS)


#: One wheel after a step: the :class:`WheelSlip` fields, then T_w,max and κ'.
Wheel = tuple[float, float, bool, float, float, float, float, float]


@_compiled
def wheel_step(
    p: NDArray[np.float64],
    deflection: float,
    integral_last: float,
    limited_last: bool,
    wheel_speed: float,
    friction_last: float,
    bound_last: float,
    ground_speed: float,
    omega_w: float,
    t_s: float,
    load: float,
    t_w: float,
    dt: float,
) -> Wheel:
    """One wheel's observer and limiter (module docstring); the state comes in field by field."""
    sigma = p[SIGMA]
    if not (math.isfinite(omega_w) and math.isfinite(t_w) and math.isfinite(t_s)):
        bound = integral_last if limited_last else math.inf
        return (
            deflection, integral_last, limited_last, wheel_speed, friction_last, bound_last, bound, deflection / sigma
        )
    r = p[RADIUS]
    slip_speed = omega_w * r - ground_speed
    rate = abs(ground_speed) / sigma  # 1/s, the observer's relaxation
    if rate * dt > 1e-9:
        decay = math.exp(-rate * dt)
        u = deflection * decay + slip_speed / rate * (1.0 - decay)
    else:
        u = deflection + slip_speed * dt
    u = clip(u, -SLIP_BOUND * sigma, SLIP_BOUND * sigma)
    kappa = u / sigma
    accel = (omega_w - wheel_speed) / dt if math.isfinite(wheel_speed) else 0.0
    used = abs(t_s - p[J_W] * accel) / (r * load)  # |F̂_x|/F̂_z
    friction = friction_last + (1.0 - math.exp(-dt / p[TAU_MU])) * (used - friction_last)
    slip_max = p[MARGIN] * p[PEAK_SLIP] * max(friction, p[MU_MIN])
    allowed = (slip_max * sigma - u) / p[TAU] + rate * u  # s*, m/s
    excess = slip_speed - allowed
    limited, integral = limited_last, integral_last
    bound = math.inf
    if not limited and excess > 0.0:
        limited, integral = True, max(t_w, 0.0)  # bumpless: start from the torque the wheel carries
    if limited:
        integral = max(0.0, integral - p[KI] * excess * dt)
        bound = max(0.0, integral - p[KP] * excess)
        if excess < 0.0 and bound_last > t_w + p[RELEASE]:
            limited = False  # the last bound did not bind: the road carries more than is asked
    if not limited:
        return u, 0.0, False, omega_w, friction, math.inf, math.inf, kappa
    return u, integral, True, omega_w, friction, bound, bound, kappa


#: Both wheels after a step: the left and the right :class:`WheelSlip` fields, then the
#: :class:`TractionOutput` fields.
Step = tuple[
    float, float, bool, float, float, float, float, float, bool, float, float, float,
    float, float, float, float, float, float,
]  # fmt: skip
#: One wheel's :class:`WheelSlip` fields.
Slip = tuple[float, float, bool, float, float, float]


@_compiled
def step(
    p: NDArray[np.float64],
    left: Slip,
    right: Slip,
    v_x: float,
    a_x: float,
    yaw_rate: float,
    omega_left: float,
    omega_right: float,
    shaft_left: float,
    shaft_right: float,
    wheel_torque_left: float,
    wheel_torque_right: float,
    dt: float,
) -> Step:
    """Both wheels' step (:meth:`TractionControl.step` states the arguments)."""
    sigma = p[SIGMA]
    if not (p[ENABLED] != 0.0 and math.isfinite(v_x) and math.isfinite(yaw_rate) and dt > 0.0):
        lim_l = left[1] if left[2] else math.inf
        lim_r = right[1] if right[2] else math.inf
        return (
            left[0], left[1], left[2], left[3], left[4], left[5], right[0], right[1], right[2], right[3], right[4],
            right[5], left[0] / sigma, right[0] / sigma, left[4], right[4], lim_l, lim_r,
        )  # fmt: skip
    turn = yaw_rate * p[HALF_TRACK]
    load = max(p[LOAD_STATIC] + p[LOAD_PER_ACCEL] * (a_x if math.isfinite(a_x) else 0.0), 1.0)
    u_l, i_l, on_l, w_l, f_l, b_l, lim_l, k_l = wheel_step(
        p, left[0], left[1], left[2], left[3], left[4], left[5], v_x - turn, omega_left, shaft_left, load,
        wheel_torque_left, dt,
    )  # fmt: skip
    u_r, i_r, on_r, w_r, f_r, b_r, lim_r, k_r = wheel_step(
        p, right[0], right[1], right[2], right[3], right[4], right[5], v_x + turn, omega_right, shaft_right, load,
        wheel_torque_right, dt,
    )  # fmt: skip
    return u_l, i_l, on_l, w_l, f_l, b_l, u_r, i_r, on_r, w_r, f_r, b_r, k_l, k_r, f_l, f_r, lim_l, lim_r


@_compiled
def drive_limit(limit_left: float, limit_right: float, delta_tw: float) -> float:
    """:meth:`TractionOutput.drive_limit` of the bounds (T_wL,max, T_wR,max)."""
    return max(0.0, min(2.0 * limit_left - delta_tw, 2.0 * limit_right + delta_tw))


class TractionControl:
    """``step(state, v_x, a_x, yaw_rate, ω_w, T_s, T_w, dt) → (state, output)``, no side effects."""

    def __init__(self, vehicle: VehicleModel, params: TractionParams) -> None:
        self.params = params
        self.p = parameters(vehicle, params)

    def step(
        self,
        state: TractionState,
        v_x: float,
        a_x: float,
        yaw_rate: float,
        omega_w: tuple[float, float],
        shaft_torque: tuple[float, float],
        wheel_torque: tuple[float, float],
        dt: float,
    ) -> tuple[TractionState, TractionOutput]:
        """Advance by ``dt``: (left, right) wheel speeds ω_w, half-shaft torques T_s (eq. 43) and the wheel
        torques T_w the last allocation gave (eq. 15).

        Non-finite inputs or ``dt ≤ 0`` hold the state and lift no limit that holds.
        """
        out = step(
            self.p, state.left, state.right, v_x, a_x, yaw_rate, omega_w[0], omega_w[1],
            shaft_torque[0], shaft_torque[1], wheel_torque[0], wheel_torque[1], dt,
        )  # fmt: skip
        left, right = WheelSlip._make(out[:6]), WheelSlip._make(out[6:12])
        return TractionState(left, right), TractionOutput._make(out[12:])
