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

from eaxle_params.schema import schema, spec
from eaxle_tv.clip import clip
from eaxle_tv.vehicle import G, VehicleModel

#: |κ'| beyond which the contact patch slides (the deflection does not grow further).
SLIP_BOUND = 1.0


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
        return max(0.0, min(2.0 * self.limit_left - delta_tw, 2.0 * self.limit_right + delta_tw))


class TractionControl:
    """``step(state, v_x, a_x, yaw_rate, ω_w, T_s, T_w, dt) → (state, output)``, no side effects."""

    def __init__(self, vehicle: VehicleModel, params: TractionParams) -> None:
        self.params = params
        self._radius = vehicle.wheel_radius
        self._half_track = 0.5 * vehicle.track_rear
        m, big_l = vehicle.mass, vehicle.wheelbase
        self._load_static = 0.5 * m * G * vehicle.cg_to_front / big_l  # N per rear wheel at rest
        self._load_per_accel = 0.5 * m * vehicle.cg_height / big_l  # N per m/s² of a_x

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
        if not (self.params.enabled and math.isfinite(v_x) and math.isfinite(yaw_rate) and dt > 0.0):
            return state, self._hold(state)
        turn = yaw_rate * self._half_track
        load = max(self._load_static + self._load_per_accel * (a_x if math.isfinite(a_x) else 0.0), 1.0)
        left, lim_l, k_l = self._wheel(state.left, v_x - turn, omega_w[0], shaft_torque[0], load, wheel_torque[0], dt)
        right, lim_r, k_r = self._wheel(state.right, v_x + turn, omega_w[1], shaft_torque[1], load, wheel_torque[1], dt)
        return TractionState(left, right), TractionOutput(k_l, k_r, left.friction, right.friction, lim_l, lim_r)

    def _hold(self, state: TractionState) -> TractionOutput:
        sigma = self.params.relaxation_length
        left, right = state
        return TractionOutput(
            left.deflection / sigma,
            right.deflection / sigma,
            left.friction,
            right.friction,
            left.integral if left.limited else math.inf,
            right.integral if right.limited else math.inf,
        )

    def _wheel(
        self, w: WheelSlip, ground_speed: float, omega_w: float, t_s: float, load: float, t_w: float, dt: float
    ) -> tuple[WheelSlip, float, float]:
        """(state, T_w,max, κ') of one wheel."""
        p = self.params
        sigma = p.relaxation_length
        if not (math.isfinite(omega_w) and math.isfinite(t_w) and math.isfinite(t_s)):
            return w, (w.integral if w.limited else math.inf), w.deflection / sigma
        r = self._radius
        slip_speed = omega_w * r - ground_speed
        rate = abs(ground_speed) / sigma  # 1/s, the observer's relaxation
        if rate * dt > 1e-9:
            decay = math.exp(-rate * dt)
            u = w.deflection * decay + slip_speed / rate * (1.0 - decay)
        else:
            u = w.deflection + slip_speed * dt
        u = clip(u, -SLIP_BOUND * sigma, SLIP_BOUND * sigma)
        kappa = u / sigma
        accel = (omega_w - w.wheel_speed) / dt if math.isfinite(w.wheel_speed) else 0.0
        used = abs(t_s - p.wheel_inertia * accel) / (r * load)  # |F̂_x|/F̂_z
        friction = w.friction + (1.0 - math.exp(-dt / p.estimate_time)) * (used - w.friction)
        slip_max = p.slip_margin * p.peak_slip_per_mu * max(friction, p.mu_min)
        allowed = (slip_max * sigma - u) / p.time_constant + rate * u  # s*, m/s
        excess = slip_speed - allowed
        limited, integral = w.limited, w.integral
        if not limited and excess > 0.0:
            limited, integral = True, max(t_w, 0.0)  # bumpless: start from the torque the wheel carries
        if limited:
            integral = max(0.0, integral - p.ki * excess * dt)
            bound = max(0.0, integral - p.kp * excess)
            if excess < 0.0 and w.bound > t_w + p.release_margin:
                limited = False  # the last bound did not bind: the road carries more than is asked
        if not limited:
            return WheelSlip(u, 0.0, False, omega_w, friction), math.inf, kappa
        return WheelSlip(u, integral, True, omega_w, friction, bound), bound, kappa
