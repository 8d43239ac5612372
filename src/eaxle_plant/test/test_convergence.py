"""Step choice: halving the integration step moves the Scenario I results by less than the stated tolerances.

Tolerances: peak high-μ wheel torque 0.5 %, escape time one plant step (1 ms), speed after 1 s 0.1 %.
Measured: 0.07 %, 0 ms and 0.001 % (Mode 2B), 0 %, 0 ms and 0.0002 % (Mode 1). The closed-loop runs
of every shipped scenario are compared at 1 and 10 substeps in ``tests/test_step_convergence.py``.
"""

from __future__ import annotations

import pytest

from eaxle_model.statics import wheel_torques
from eaxle_plant.plant import Plant

from .helpers import constant, first_time, params, run


def scenario1(mode: str, substeps: int) -> tuple[float, float, float]:
    """(peak T_wL/T_0, escape time, v_x at 1 s) of the open-loop Scenario I launch."""
    axle, sim = params("scenario1_split_mu", {"substeps": substeps})
    p = Plant(axle, sim)
    t_max = axle.motor.t_max
    rec = run(p, 1.0, constant((t_max, t_max, 0.0, 0.0, mode == "2B", False, 0.0)),
              ("vx", "motor_torque_left", "motor_torque_right", "clutch_torque_c1"))  # fmt: skip
    t_wl = wheel_torques(p.ratios, rec["motor_torque_left"], rec["motor_torque_right"], rec["clutch_torque_c1"])[0]
    escape = first_time(rec["time"], rec["vx"] >= sim.scenario.escape_speed)
    return float(t_wl.max() / axle.t0), escape, float(rec["vx"][-1])


@pytest.mark.parametrize("mode", ["1", "2B"])
def test_halving_the_step(mode: str) -> None:
    peak, escape, speed = scenario1(mode, 1)
    peak2, escape2, speed2 = scenario1(mode, 2)
    assert peak2 == pytest.approx(peak, rel=5e-3)
    assert abs(escape2 - escape) <= 1e-3 + 1e-9
    assert speed2 == pytest.approx(speed, rel=1e-3)
