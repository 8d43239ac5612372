"""Clutch friction: the Stribeck law μ_eq(Δω), the slip torque (eq. 46) and its inverse.

One definition shared by the plant (which adds the stiction/sliding state machine and the lock
coupling of eq. 49) and the allocator (which turns a clutch-torque target into a normal-force
command). The scalar functions are plain arithmetic so a compiled plant kernel can use them as they
are.
"""

from __future__ import annotations

import math

from eaxle_params.schema import schema, spec


@schema
class ClutchParams:
    """A cross-axle multi-plate clutch with its ball-ramp actuator (paper §4.3–4.4)."""

    capacity_slip: float = spec("N·m", "T_c,max(slip), slip torque capacity (eq. 41)", 0.0, 1.0e4)
    capacity_lock: float = spec("N·m", "T_c,max(lock), locked torque capacity (eq. 41)", 0.0, 1.0e4)
    torque_coefficient: float = spec("m", "K_c: friction surfaces × effective radius (eq. 46)", 1.0e-3, 10.0)
    mu_static: float = spec("1", "μ_s, static friction coefficient of the plates", 0.01, 1.0)
    mu_kinetic: float = spec("1", "μ_k, sliding friction coefficient far from stick", 0.01, 1.0)
    stribeck_speed: float = spec("rad/s", "ω_s, slip speed of the Stribeck decay", 1.0e-3, 100.0)
    stribeck_exponent: float = spec("1", "δ, shape of the Stribeck decay (2: Gaussian)", 0.5, 4.0)
    normal_force_max: float = spec("N", "F_N,max, ball-ramp clamp-force saturation (eq. 45)", 1.0, 1.0e6)
    actuator_time_constant: float = spec("s", "τ_a, ball-ramp first-order lag (eq. 44)", 1.0e-4, 1.0)
    actuator_delay: float = spec("s", "T_d, ball-ramp dead time (eq. 45)", 0.0, 1.0)


def mu_eq(slip_speed: float, mu_s: float, mu_k: float, omega_s: float, delta: float) -> float:
    """Stribeck curve μ_eq(Δω) = μ_k + (μ_s − μ_k)·exp(−(|Δω|/ω_s)^δ): μ_s at stick, μ_k sliding."""
    return mu_k + (mu_s - mu_k) * math.exp(-((abs(slip_speed) / omega_s) ** delta))


def slip_torque(
    f_n: float, slip_speed: float, k_c: float, mu_s: float, mu_k: float, omega_s: float, delta: float, cap: float
) -> float:
    """T_c = sat(K_c μ_eq(Δω) F_N sgn(Δω), ±T_c,max(slip)) (eq. 46), the sliding branch.

    As the paper writes it: the magnitude with the sign of the signed slip speed Δω_c (eq. 47).
    The friction torque on the first member (d_L for C1) is −T_c and on the second (o_R) +T_c: it
    opposes their relative motion. In the static mapping's convention (positive from the output
    ring toward the split ring, §3.2) the same torque has the sign of
    :func:`eaxle_model.statics.transfer_sign`. Zero at Δω_c = 0 (the stick branch is the plant's).
    """
    if slip_speed == 0.0:
        return 0.0
    t = k_c * mu_eq(slip_speed, mu_s, mu_k, omega_s, delta) * f_n
    t = min(t, cap)
    return t if slip_speed > 0.0 else -t


def slip_torque_of(p: ClutchParams, f_n: float, slip_speed: float) -> float:
    """:func:`slip_torque` with the parameters of ``p``."""
    return slip_torque(
        f_n, slip_speed, p.torque_coefficient, p.mu_static, p.mu_kinetic, p.stribeck_speed,
        p.stribeck_exponent, p.capacity_slip,
    )  # fmt: skip


def normal_force(
    t_c: float, slip_speed: float, k_c: float, mu_s: float, mu_k: float, omega_s: float, delta: float, f_n_max: float
) -> float:
    """F_N* = |T_c*|/(K_c μ_eq(Δω_c)), saturated at F_N,max: the inverse of eq. 46."""
    mu = mu_eq(slip_speed, mu_s, mu_k, omega_s, delta)
    return min(abs(t_c) / (k_c * mu), f_n_max)


def normal_force_for(p: ClutchParams, t_c: float, slip_speed: float) -> float:
    """:func:`normal_force` with the parameters of ``p``."""
    return normal_force(
        t_c, slip_speed, p.torque_coefficient, p.mu_static, p.mu_kinetic, p.stribeck_speed,
        p.stribeck_exponent, p.normal_force_max,
    )  # fmt: skip
