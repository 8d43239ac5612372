"""Axle torsional dynamics in signed form and its exact discretization (paper §4.4, eqs. 41–53).

Per side a motor-side inertia J_m (rotor, sun, planets and rings reflected to the motor shaft; the
unit's members are rigid, ω_d = k_d ω_m and ω_o = k_o ω_m, eq. 2), the final pair k_g, a compliant
half-shaft and the wheel inertia J_w. The state is

    x = [ω_mL, ω_mR, ω_wL, ω_wR, φ_L, φ_R, ψ_1, ψ_2]

with the shaft twists φ_i = θ_oi − θ_wi (eq. 42, θ_oi referred to the wheel through k_g, so
φ̇_i = k_g k_o ω_mi − ω_wi) and the lock-coupling angles ψ_1 = θ_dL − θ_oR, ψ_2 = θ_dR − θ_oL
(eq. 49, used only while a clutch sticks); ``layout.DRIVELINE_STATE`` names them. Signed ratios
(the sign conventions of the package README), reflected by virtual power:

- shaft torque T_si = k_s φ_i + c_s φ̇_i (eq. 43) acts on the wheel as +T_si and on the motor as
  −k_g k_o T_si;
- clutch C1 (d_L ↔ o_R) applies −T_f1 to d_L and +T_f1 to o_R, where T_f1 has the sign of the slip
  Δω_1 = ω_dL − ω_oR (eq. 47): k_d·(−T_f1) on the left motor, k_o·T_f1 on the right one; C2 mirrors
  it (d_R ↔ o_L). The realized T_c of the static mapping (positive from o_R toward d_L, eq. 15) is
  −T_f. Sliding, T_f is an input (eq. 46); sticking, T_f = k_c ψ + c_c Δω (eq. 49).

J_m ω̇_m = T_m − T_g and J_w ω̇_w = T_w − T_r (eqs. 50–53) then read

    J_m ω̇_mL = T_mL − k_g k_o T_sL − k_d T_f1 + k_o T_f2
    J_m ω̇_mR = T_mR − k_g k_o T_sR − k_d T_f2 + k_o T_f1
    J_w ω̇_wi = T_si − T_ri

For held inputs u = [T_mL, T_mR, T_rL, T_rR, T_f1, T_f2] (``layout.DRIVELINE_INPUT``) the system
is linear, ẋ = A x + B u, and one step of length h is exact: x⁺ = e^{Ah} x + (∫₀ʰ e^{As} ds) B u.
The four clutch configurations (none, C1, C2 or both sticking) each get their pair of matrices
once, so the stiff lock coupling (≈1 kHz) and the shaft modes (≈50 Hz) are stable and exact at any
step; only the held inputs (tire torque, slip torque, motor torque) are sampled. The integrals over a
step are as exact: ∫x ds is linear in (x, u), the dampers' dissipation a quadratic form in (x, u)
(:func:`step_integrals`), so the plant's energy account closes to round-off.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import expm

from eaxle_model.gears import Ratios
from eaxle_params.schema import schema, spec
from eaxle_plant.layout import N_CONFIG, N_INPUT, N_STATE, D, U


@schema
class DrivelineParams:
    """Inertias, compliances and actuator dynamics of the plant (not axle design: paper §4.4)."""

    motor_inertia: float = spec("kg·m²", "rotor inertia of one motor", 1.0e-6, 1.0)
    gear_inertia: float = spec("kg·m²", "sun, planets, rings and pinion of one side reflected to its motor", 0.0, 1.0)
    shaft_stiffness: float = spec("N·m/rad", "k_s, half-shaft torsional stiffness (eq. 43)", 10.0, 1.0e7)
    shaft_damping: float = spec("N·m·s/rad", "c_s, half-shaft torsional damping (eq. 43)", 0.0, 1.0e5)
    lock_stiffness: float = spec("N·m/rad", "k_c, engaged-clutch coupling stiffness (eq. 49)", 10.0, 1.0e9)
    lock_damping: float = spec("N·m·s/rad", "c_c, engaged-clutch coupling damping (eq. 49)", 0.0, 1.0e6)
    inverter_time_constant: float = spec("s", "first-order lag of the electromagnetic torque", 1.0e-5, 1.0)
    regen_fraction: float = spec("1", "allowed braking torque as a share of the envelope (0: traction only)", 0.0, 1.0)
    clutch_open_force: float = spec(
        "N", "normal force below which a clutch can neither stick nor report slip", 0.0, 1.0e5
    )

    @property
    def motor_side_inertia(self) -> float:
        """J_m of eqs. 50–51: rotor plus reflected gears, kg·m²."""
        return self.motor_inertia + self.gear_inertia


def continuous_model(
    r: Ratios, d: DrivelineParams, wheel_inertia: float, stuck1: bool, stuck2: bool
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(A, B) of ẋ = A x + B u for one clutch configuration (module docstring)."""
    jm, jw = d.motor_side_inertia, wheel_inertia
    kd, ko, g = r.k_d, r.k_o, r.k_g * r.k_o
    e = np.eye(N_STATE)
    # relative speeds and torques as row vectors over x
    dphi_l = g * e[D.omega_ml] - e[D.omega_wl]
    dphi_r = g * e[D.omega_mr] - e[D.omega_wr]
    dw1 = kd * e[D.omega_ml] - ko * e[D.omega_mr]
    dw2 = kd * e[D.omega_mr] - ko * e[D.omega_ml]
    ts_l = d.shaft_stiffness * e[D.phi_l] + d.shaft_damping * dphi_l
    ts_r = d.shaft_stiffness * e[D.phi_r] + d.shaft_damping * dphi_r
    zero = np.zeros(N_STATE)
    tf1 = d.lock_stiffness * e[D.psi_1] + d.lock_damping * dw1 if stuck1 else zero
    tf2 = d.lock_stiffness * e[D.psi_2] + d.lock_damping * dw2 if stuck2 else zero
    a = np.zeros((N_STATE, N_STATE))
    b = np.zeros((N_STATE, N_INPUT))
    a[D.omega_ml] = (-g * ts_l - kd * tf1 + ko * tf2) / jm
    a[D.omega_mr] = (-g * ts_r - kd * tf2 + ko * tf1) / jm
    a[D.omega_wl] = ts_l / jw
    a[D.omega_wr] = ts_r / jw
    a[D.phi_l] = dphi_l
    a[D.phi_r] = dphi_r
    a[D.psi_1] = dw1 if stuck1 else zero
    a[D.psi_2] = dw2 if stuck2 else zero
    b[D.omega_ml, U.t_ml] = b[D.omega_mr, U.t_mr] = 1.0 / jm
    b[D.omega_wl, U.t_rl] = b[D.omega_wr, U.t_rr] = -1.0 / jw
    b[D.omega_ml, U.t_f1], b[D.omega_mr, U.t_f1] = -kd / jm, ko / jm
    b[D.omega_mr, U.t_f2], b[D.omega_ml, U.t_f2] = -kd / jm, ko / jm
    return a, b


def transition_matrices(
    r: Ratios, d: DrivelineParams, wheel_inertia: float, h: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(Φ, Γ) per configuration: Φ = e^{Ah}, Γ = ∫₀ʰ e^{As} ds B, from expm([[A, B], [0, 0]]·h).

    Shapes (4, 8, 8) and (4, 8, 6); configuration index = stuck1 + 2·stuck2.
    """
    phi = np.zeros((N_CONFIG, N_STATE, N_STATE))
    gam = np.zeros((N_CONFIG, N_STATE, N_INPUT))
    n = N_STATE + N_INPUT
    for config in range(N_CONFIG):
        a, b = continuous_model(r, d, wheel_inertia, bool(config & 1), bool(config & 2))
        aug = np.zeros((n, n))
        aug[:N_STATE, :N_STATE] = a * h
        aug[:N_STATE, N_STATE:] = b * h
        e = expm(aug)
        phi[config] = e[:N_STATE, :N_STATE]
        gam[config] = e[:N_STATE, N_STATE:]
    return phi, gam



def step_integrals(
    r: Ratios, d: DrivelineParams, wheel_inertia: float, h: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(S, W) per configuration: the exact integrals over one step of the state and of the dissipation.

    With z = [x; u] (u held), ż = M z, M = [[A, B], [0, 0]]: ∫₀ʰ x ds = S z, S the top rows of
    ∫₀ʰ e^{Ms} ds (top-right block of expm([[M, I], [0, 0]]·h)), and the energy a damper
    dissipates, ∫₀ʰ c (qᵀx)² ds = zᵀ W z with W = ∫₀ʰ e^{Mᵀs} Q e^{Ms} ds. W is built by doubling
    W(2t) = W(t) + e^{Mᵀt} W(t) e^{Mt} from a step short against the lock coupling's time constant
    (stable where Van Loan's block exponential of −Mᵀ would overflow). W[c, 0] is the shafts'
    damping c_s(φ̇_L² + φ̇_R²) (eq. 43), W[c, 1 + j] the lock coupling's damping c_c Δω_j² of clutch j
    while it sticks (eq. 49; zero where it slides). Shapes (4, 8, 14) and (4, 3, 14, 14).
    """
    kd, ko, g = r.k_d, r.k_o, r.k_g * r.k_o
    n = N_STATE + N_INPUT
    e = np.eye(n)
    rates = (
        (g * e[D.omega_ml] - e[D.omega_wl], g * e[D.omega_mr] - e[D.omega_wr]),
        (kd * e[D.omega_ml] - ko * e[D.omega_mr],),
        (kd * e[D.omega_mr] - ko * e[D.omega_ml],),
    )
    s_out = np.zeros((N_CONFIG, N_STATE, n))
    w_out = np.zeros((N_CONFIG, 3, n, n))
    for config in range(N_CONFIG):
        a, b = continuous_model(r, d, wheel_inertia, bool(config & 1), bool(config & 2))
        m = np.zeros((n, n))
        m[:N_STATE, :N_STATE] = a
        m[:N_STATE, N_STATE:] = b
        big = np.zeros((2 * n, 2 * n))
        big[:n, :n] = m * h
        big[:n, n:] = np.eye(n) * h
        s_out[config] = expm(big)[:N_STATE, n:]
        coefficient = (d.shaft_damping, d.lock_damping if config & 1 else 0.0, d.lock_damping if config & 2 else 0.0)
        for k, rows in enumerate(rates):
            q = coefficient[k] * np.sum([np.outer(row, row) for row in rows], axis=0)
            w_out[config, k] = _quadratic_integral(m, q, h)
    return s_out, w_out


def _quadratic_integral(m: NDArray[np.float64], q: NDArray[np.float64], h: float) -> NDArray[np.float64]:
    """∫₀ʰ e^{Mᵀs} Q e^{Ms} ds by doubling from h/2^k, where Van Loan's block exponential is well conditioned."""
    n = m.shape[0]
    rate = max(float(np.max(np.abs(np.linalg.eigvals(m)))), 1.0 / h)
    k = max(0, int(np.ceil(np.log2(rate * h / 0.1))))
    t = h / 2**k
    block = np.zeros((2 * n, 2 * n))
    block[:n, :n] = -m.T * t
    block[:n, n:] = q * t
    block[n:, n:] = m * t
    f: NDArray[np.float64] = expm(block)
    e_t: NDArray[np.float64] = f[n:, n:]
    w: NDArray[np.float64] = e_t.T @ f[:n, n:]
    for _ in range(k):
        w = w + e_t.T @ w @ e_t
        e_t = e_t @ e_t
    sym: NDArray[np.float64] = 0.5 * (w + w.T)
    return sym
