"""The design summary ``eaxle design`` prints: ratios, indices, DOF, T_0 and boundary breakpoints."""

from __future__ import annotations

from typing import Any

from eaxle_model.axle import AxleParams
from eaxle_model.boundaries import clutch_capacity_ok, clutch_torque_on_mode2a_boundary, mode2a_knee
from eaxle_model.indices import a_con, a_uni, g_tv
from eaxle_model.kinematics import dof_by_mode


def summary(p: AxleParams) -> dict[str, Any]:
    """One JSON-ready object: the design table of `eaxle design --json`, breakpoints of eqs. 23, 30, 32, 34."""
    r = p.ratios
    t_0 = p.t0
    knee = mode2a_knee(t_0, r)
    c_knee = float(clutch_torque_on_mode2a_boundary(knee, t_0, r))
    t_w_2b = (1.0 + r.lam) * t_0
    return {
        "teeth": dict(zip(("z_s", "z_rd", "z_ro", "z_pd", "z_po", "z_p", "z_f"), p.teeth.as_tuple(), strict=True)),
        "k_d": r.k_d,
        "k_o": r.k_o,
        "k_g": r.k_g,
        "kappa_d": r.kappa_d,
        "kappa_o": r.kappa_o,
        "kappa_g": r.kappa_g,
        "lambda": r.lam,
        "i_w": r.i_w,
        "k1": r.k1,
        "k2": r.k2,
        "G_tv": float(g_tv(r.lam)),
        "A_con": float(a_con(r.lam)),
        "A_uni": float(a_uni(r.lam)),
        "dof": dof_by_mode(r),
        "T_m_max": p.motor.t_max,
        "T0": t_0,
        "breakpoints": {
            "mode1": [[0.0, 0.0], [t_0, t_0], [2.0 * t_0, 0.0]],
            "mode2a": [[0.0, 0.0], [knee, knee], [2.0 * t_0, 0.0]],
            "mode2a_clutch_torque_at_knee": c_knee,
            "mode2a_clutch_capacity_ok": clutch_capacity_ok(t_0, r, p.clutch.capacity_slip),
            "mode2b_wheel_torque_max": t_w_2b,
        },
        "clutch_capacity_slip": p.clutch.capacity_slip,
        "clutch_capacity_lock": p.clutch.capacity_lock,
        "motor_base_speed": p.motor.base_speed,
        "motor_speed_max": p.motor.speed_max,
    }


def format_summary(s: dict[str, Any]) -> str:
    """The human-readable table ``eaxle design`` prints."""
    t = s["teeth"]
    bp = s["breakpoints"]
    lines = [
        "Tooth set (zS, zRd, zRo, zPd, zPo, zp, zf): "
        + ", ".join(str(t[k]) for k in ("z_s", "z_rd", "z_ro", "z_pd", "z_po", "z_p", "z_f")),
        "",
        "Ratios (eqs. 6–10)",
        f"  k_d = {s['k_d']:+.5f}   k_o = {s['k_o']:+.5f}   k_g = {s['k_g']:+.5f}",
        f"  κ_d = {s['kappa_d']:.5f}    κ_o = {s['kappa_o']:.5f}    κ_g = {s['kappa_g']:.5f}",
        f"  λ   = {s['lambda']:.4f}     i_w = {s['i_w']:.4f}      k1 = {s['k1']:.4f}   k2 = {s['k2']:.4f}",
        "",
        "Structural indices (eqs. 27, 29, 35)",
        f"  G_tv = {s['G_tv']:.3f}   A_con = {s['A_con']:.3f}   A_uni = {s['A_uni']:.3f}",
        "",
        "Degrees of freedom M = 6 − rank A (eq. 5)",
        "  open (Mode 1, 2A) {open}   C1 lock (2B) {c1_lock}   "
        "C2 lock (2B) {c2_lock}   dual lock (3) {dual_lock}".format(**s["dof"]),
        "",
        f"Motor T_m,max = {s['T_m_max']:.2f} N·m → T_0 = i_w·T_m,max = {s['T0']:.2f} N·m (eq. 21)",
        "",
        "Boundary breakpoints (T_Σ, |ΔT_w|) in N·m",
        "  Mode 1  (eq. 23): " + "  ".join(f"({a:.1f}, {b:.1f})" for a, b in bp["mode1"]),
        "  Mode 2A (eq. 30): " + "  ".join(f"({a:.1f}, {b:.1f})" for a, b in bp["mode2a"]),
        f"  Mode 2A clutch torque at the knee (eq. 32): {bp['mode2a_clutch_torque_at_knee']:.1f} N·m "
        f"≤ T_c,max(slip) {s['clutch_capacity_slip']:.0f} N·m: {'yes' if bp['mode2a_clutch_capacity_ok'] else 'NO'}",
        f"  Mode 2B high-μ wheel bound (eq. 34): {bp['mode2b_wheel_torque_max']:.1f} N·m = A_uni·T_0",
    ]
    return "\n".join(lines)
