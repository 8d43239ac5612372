"""The driveline's power balance closes in every mode.

∫ΣT_m ω_m dt = ∫ΣT_r ω_w dt + E_slip + ∫c_s Σφ̇² dt + ΔE_stored, with T_r the tire's resisting torque
at each rear wheel, E_slip the clutches' dissipation (eq. 48, sliding, stick events, break-aways and
the engaged coupling's damping) and E_stored the kinetic energy of the motor sides and rear wheels
plus the elastic energy of shafts and couplings. Every term is integrated exactly over each substep
(the driveline is linear under its held inputs), so the balance closes to round-off: the tolerance
is 1e-12 of the motor energy plus 1 µJ (measured ≤ 2.0e-9 J on 25–56 kJ over 2000 steps).
"""

from __future__ import annotations

import pytest

from .helpers import Command, constant, plant, run

SPLIT_MU = {"scenario__mu": [3.2, 0.1, 3.2, 0.1], "scenario__initial_speed": 0.0}
CASES: dict[str, tuple[dict[str, object], Command]] = {
    "mode1_launch_and_steer": ({"scenario__initial_speed": 5.0}, (20.0, 12.0, 0.0, 0.0, False, False, 0.05)),
    "mode2a_c1_slip": ({"scenario__initial_speed": 15.0}, (12.0, 12.0, 500.0, 0.0, False, False, 0.0)),
    "mode2a_c2_slip": ({"scenario__initial_speed": 15.0}, (12.0, 12.0, 0.0, 500.0, False, False, -0.03)),
    "mode2b_c1_lock_split_mu": (SPLIT_MU, (21.0, 21.0, 0.0, 0.0, True, False, 0.0)),
    "mode2b_lock_breaks_away": (
        {"scenario__initial_speed": 10.0, "axle__clutch__capacity_lock": 30.0, "axle__clutch__capacity_slip": 30.0},
        (10.0, 10.0, 0.0, 0.0, True, False, 0.0),
    ),
    "dual_slip_drag": ({"scenario__initial_speed": 20.0}, (10.0, 10.0, 300.0, 300.0, False, False, 0.0)),
    "mode3_hold_on_grade": (
        {"scenario__initial_speed": 0.0, "scenario__grade": 0.15},
        (0.0, 0.0, 0.0, 0.0, True, True, 0.0),
    ),
}  # fmt: skip


@pytest.mark.parametrize("case", list(CASES))
def test_power_balance_closes(case: str) -> None:
    overrides, command = CASES[case]
    p = plant(**overrides)
    start = p.energy()
    run(p, 2.0, constant(command), ())
    end = p.energy()
    assert abs(end.residual(start)) <= 1e-12 * abs(end.motor - start.motor) + 1e-6
    if "slip" in case or "breaks" in case:
        assert end.clutch - start.clutch > 0.05 * (end.motor - start.motor)  # the clutch path was exercised


def test_balance_detects_a_missing_term() -> None:
    """The balance is not vacuous: leaving out the slip energy breaks it in Mode 2A."""
    overrides, command = CASES["mode2a_c1_slip"]
    p = plant(**overrides)
    start = p.energy()
    run(p, 2.0, constant(command), ())
    end = p.energy()
    assert abs(end.residual(start) + (end.clutch - start.clutch)) > 0.05 * (end.motor - start.motor)
