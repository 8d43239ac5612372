"""Linear-program reference of the allocation priority (scipy.optimize.linprog, HiGHS).

Written from the static mapping (eq. 15) and the priority alone, independent of the closed forms:
stage 1 minimizes |T_Σ − T_Σ*|, stage 2 |ΔT_w − ΔT_w*| with stage 1's optimum held, stage 3
|T_c1| + |T_c2| with both held.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import linprog

from eaxle_model.gears import Ratios

Bounds = tuple[float, float]


def lexicographic(
    r: Ratios,
    limits: tuple[float, float],
    c1: Bounds,
    c2: Bounds,
    t_sum: float,
    delta_tw: float,
    zero_wheel: str | None = None,
    wheel_max: tuple[float, float] = (math.inf, math.inf),
) -> np.ndarray:
    """(T_mL, T_mR, T_c1, T_c2) of the lexicographic optimum.

    ``zero_wheel`` ("left"/"right") pins that wheel's torque to zero (the Mode 2B design case);
    ``wheel_max`` bounds T_wL and T_wR from above (traction limits; ∞: none).
    Variables x = (T_mL, T_mR, T_c1, T_c2, e_Σ, e_Δ, a_1, a_2): e_Σ ≥ |T_Σ − T_Σ*|,
    e_Δ ≥ |ΔT_w − ΔT_w*|, a_i ≥ |T_ci|.
    """
    k1 = r.lam / r.kappa_g
    k2 = 1.0 / r.kappa_g
    w_left = np.array([r.i_w, 0.0, -k1, k2, 0, 0, 0, 0])
    w_right = np.array([0.0, r.i_w, k2, -k1, 0, 0, 0, 0])
    s_row = w_left + w_right
    d_row = w_left - w_right
    unit = np.eye(8)
    e_s, e_d, a1, a2 = unit[4], unit[5], unit[6], unit[7]
    rows = [
        -w_left,  # T_wL ≥ 0
        -w_right,  # T_wR ≥ 0
        s_row - e_s,  # T_Σ − T_Σ* ≤ e_Σ
        -s_row - e_s,  # T_Σ* − T_Σ ≤ e_Σ
        d_row - e_d,
        -d_row - e_d,
        unit[2] - a1,
        -unit[2] - a1,
        unit[3] - a2,
        -unit[3] - a2,
    ]
    rhs = [0.0, 0.0, t_sum, -t_sum, delta_tw, -delta_tw, 0.0, 0.0, 0.0, 0.0]
    for row, bound in ((w_left, wheel_max[0]), (w_right, wheel_max[1])):
        if math.isfinite(bound):
            rows.append(row)  # T_w ≤ T_w,max
            rhs.append(bound)
    a_eq = []
    b_eq = []
    if zero_wheel is not None:
        a_eq.append(w_left if zero_wheel == "left" else w_right)
        b_eq.append(0.0)
    bounds = [(0.0, limits[0]), (0.0, limits[1]), c1, c2, (0, None), (0, None), (0, None), (0, None)]
    scale = 1.0 + abs(t_sum) + abs(delta_tw) + r.i_w * (limits[0] + limits[1])
    x = None
    for objective in (e_s, e_d, a1 + a2):
        res = linprog(
            objective,
            A_ub=np.array(rows),
            b_ub=np.array(rhs),
            A_eq=np.array(a_eq) if a_eq else None,
            b_eq=np.array(b_eq) if b_eq else None,
            bounds=bounds,
            method="highs",
            # HiGHS's presolve calls a feasible stage infeasible when a bound is narrower than its
            # feasibility tolerance (1e-7): a lock capacity of 6e-8 N·m with the zero request
            options={"presolve": False},
        )
        assert res.status == 0, res.message
        x = res.x
        # hold this stage's optimum (with a little slack for the solver's tolerances)
        rows.append(objective)
        rhs.append(float(res.fun) + 1e-9 * scale)
    assert x is not None
    return np.asarray(x[:4])
