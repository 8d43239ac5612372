"""The stick-slip guard: the allocator's 2A clutch stays outside the predicted unstable region."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from eaxle_model.friction import slip_torque_of
from eaxle_model.modes import Clutch, Mode
from eaxle_params import paramfile
from eaxle_params.schema import ParameterError, build
from eaxle_plant import simparams
from eaxle_plant.linearize import friction_slope
from eaxle_plant.stickslip import boundary_table, guard_calibration
from eaxle_tv.allocation import Allocator
from eaxle_tv.allocator_node import AllocatorNode
from eaxle_tv.step import AllocatorConfig
from eaxle_tv.stickguard import StickGuard, StickGuardParams

VALUES = paramfile.for_node("allocator", AllocatorNode.DEFAULTS)
P = build(AllocatorConfig, VALUES.values, VALUES.sources)
GUARD = StickGuard(P.axle, P.stick_guard)
AXLE, SIM = simparams.load()


def test_the_shipped_calibration_is_the_plants() -> None:
    """allocator.yaml's c_crit table is guard_calibration of the shipped plant (to its 4 decimals, rounded toward 0)."""
    g = P.stick_guard
    fresh = guard_calibration(AXLE, SIM, g.speeds)
    shipped = np.array(g.critical_slope)
    hint = f"recompute stick_guard.critical_slope: {np.round(fresh, 4).tolist()}"
    assert np.all(shipped >= fresh - 1e-12), hint
    assert np.allclose(shipped, fresh, atol=1.1e-4), hint


def test_the_interpolated_calibration_is_conservative() -> None:
    """Between the calibration speeds the interpolated c_crit lies at or above the plant's (a guard can trust it)."""
    fine = boundary_table(AXLE, SIM, 1, np.arange(0.0, 45.0, 0.25))
    for v, c in zip(fine.speeds, fine.critical, strict=True):
        assert GUARD.boundary.critical_slope(float(v)) >= c - 1e-9, v


@given(
    slip=st.floats(-200.0, 200.0),
    v_x=st.floats(0.0, 45.0),
    fraction=st.floats(0.0, 1.0),
)
def test_a_guarded_clutch_keeps_the_margin(slip: float, v_x: float, fraction: float) -> None:
    """Any |T_c| within the limit, as F_N (eq. 46), has c_f ≥ (1 − margin)·c_crit: outside the region, with margin."""
    limit = GUARD.torque_limit(slip, v_x)
    c = P.axle.clutch
    capacity = abs(slip_torque_of(c, c.normal_force_max, slip))
    torque = fraction * min(limit, capacity)
    if slip == 0.0 or torque == 0.0:
        return
    mu_force = abs(slip_torque_of(c, 1.0, slip))  # |T_c| per N below the capacity edge
    force = min(torque / mu_force, c.normal_force_max)
    margin = P.stick_guard.margin
    assert friction_slope(P.axle, force, slip) >= (1.0 - margin) * GUARD.boundary.critical_slope(v_x) - 1e-12
    assert abs(slip) >= GUARD.steepest_slip  # none on the rising side of the Stribeck law


def test_the_guard_stays_off_far_from_stick() -> None:
    """Scenario II's 2A slips at ≈ 125 rad/s: far above the ceiling, no limit; near stick the limit is tight."""
    assert 6.0 < GUARD.slip_ceiling < 15.0
    assert GUARD.torque_limit(-125.0, 22.2) == math.inf
    assert GUARD.torque_limit(-1.0, 3.5) == 0.0  # the rising side, below ω_s·√(1/2) = 2.12 rad/s
    near = GUARD.torque_limit(-4.0, 3.5)
    assert 0.0 < near < 0.1 * P.axle.clutch.capacity_slip
    f_lim = GUARD.boundary.max_normal_force(-4.0, 3.5, P.stick_guard.margin)
    assert near == pytest.approx(abs(slip_torque_of(P.axle.clutch, f_lim, -4.0)))


def test_a_larger_margin_caps_harder() -> None:
    loose = StickGuard(P.axle, dataclasses.replace(P.stick_guard, margin=0.1))
    tight = StickGuard(P.axle, dataclasses.replace(P.stick_guard, margin=0.6))
    assert tight.torque_limit(-4.0, 3.5) < GUARD.torque_limit(-4.0, 3.5) < loose.torque_limit(-4.0, 3.5)
    assert tight.slip_ceiling > loose.slip_ceiling


def test_the_allocator_solves_with_the_guards_limit() -> None:
    """A bounded clutch torque is re-allocated: T_Σ first, the motors make up what the clutch cannot move (eq. 15)."""
    alloc = Allocator(P.axle, P.allocation)
    args = (420.0, -300.0, Mode.MODE_2A, Clutch.C1, 300.0, 300.0, -4.0)
    free = alloc.allocate(*args)
    capped = alloc.allocate(*args, clutch_limit=2.0)
    assert free.t_c1 > 2.0 and 0.0 <= capped.t_c1 <= 2.0 + 1e-12
    assert capped.t_sum == pytest.approx(free.t_sum, rel=1e-12) == 420.0  # T_Σ* still met
    assert capped.delta_tw > free.delta_tw  # less ΔT_w toward the left-turn request
    # the realized wheel torques are what eq. 15 gives for the capped commands (T_wL = u − k_1 c)
    r, i_w = P.axle.ratios, P.axle.ratios.i_w
    t_wl = i_w * capped.t_m_left - r.k1 * capped.t_c1
    t_wr = i_w * capped.t_m_right + r.k2 * capped.t_c1
    assert t_wl + t_wr == pytest.approx(capped.t_sum) and t_wl - t_wr == pytest.approx(capped.delta_tw)
    assert alloc.allocate(*args, clutch_limit=math.inf) == free


def test_bad_calibrations_are_refused() -> None:
    with pytest.raises(ParameterError, match="same length"):
        dataclasses.replace(P.stick_guard, speeds=(0.0, 1.0, 2.0))
    with pytest.raises(ParameterError, match="increase"):
        dataclasses.replace(P.stick_guard, speeds=tuple(reversed(P.stick_guard.speeds)))


def test_a_disabled_guard_never_limits() -> None:
    off = StickGuard(P.axle, dataclasses.replace(P.stick_guard, enabled=False))
    assert off.torque_limit(-4.0, 3.5) == math.inf and off.torque_limit(-1.0, 3.5) == math.inf
    assert isinstance(P.stick_guard, StickGuardParams) and P.stick_guard.enabled
