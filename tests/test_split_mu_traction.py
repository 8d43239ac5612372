"""Scenario I over the high-μ side's friction: with traction control, forced 2B escapes sooner than Mode 1.

The escape advantage must not hang on the calibrated μ_high = 3.2: with a slip limit per driven
wheel (``allocator.traction``) the locked pair no longer spins up on the falling side of the Magic
Formula, so 2B escapes sooner than Mode 1 wherever the gripping wheel can carry more than Mode 1
gives it, and ≥ 1.8× sooner where it carries most of (1 + λ)·T_0. In auto the same limit holds
the low-μ wheel while the supervisor decides, so the lock engages onto a wheel that has not spun up.
While the lock engages the limit acts through the slipping clutch (the plates' torque at the measured
normal force counts against the gripping wheel's bound), and a limit that binds is never lifted by
its own rise, so where the tire and not the axle limits the escape 2B ties Mode 1.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from eaxle_analysis.bagread import read_bag
from eaxle_analysis.metrics import EscapeMetrics

from .closedloop import metrics_of, record

SCENARIO = "scenario1_split_mu"
WHEEL_RADIUS = 0.225  # m, R_w of the plant (sim.yaml vehicle.wheel_radius)


def escape(root: Path, mu_high: float, mode: str, clutch: str | None = None) -> EscapeMetrics:
    path = root / f"mu{mu_high}_{mode}"
    mu = [mu_high, 0.1, mu_high, 0.1]
    record(path, SCENARIO, mode, clutch, **{"sim.scenario.mu": mu, "sim.scenario.patch_mu_left": [mu_high]})
    e = metrics_of(path).escape
    assert e is not None and e.escape_time is not None
    return e


@pytest.mark.parametrize(("mu_high", "ratio"), [(1.6, 1.0), (2.0, 1.0), (2.5, 1.0), (3.0, 1.8), (3.5, 1.8)])
def test_2b_escapes_sooner_than_mode_1_over_mu_high(tmp_path: Path, mu_high: float, ratio: float) -> None:
    """2B escapes sooner (t_e(Mode 1) > ratio·t_e(2B)) wherever the gripping tire carries more than T_0, and
    ≥ 1.8× sooner from μ_high = 3.0, where μ_high·F_z·R_w reaches (1 + λ)·T_0 (the paper's 2.3× within 20 %)."""
    m1, m2b = escape(tmp_path, mu_high, "1"), escape(tmp_path, mu_high, "2B", "C1")
    assert m1.escape_time is not None and m2b.escape_time is not None
    assert m1.escape_time > ratio * m2b.escape_time
    assert m2b.peak_high_mu_ratio <= m2b.a_uni * 1.25  # no clutch slam: the lock's aggregation, nothing above


def test_at_mu_high_1_2_the_tire_not_the_axle_limits_the_escape(tmp_path: Path) -> None:
    """μ_high·F_z·R_w < T_0: Mode 1's own motor already saturates the gripping tire, so no mode escapes sooner.

    The best 2B can do is a tie (0.488 against 0.486 s): the traction limit acts through the
    slipping clutch while the lock engages, so the locked pair does not spin the gripping wheel up
    (src/eaxle_tv/README.md, Traction control). Without that 2B was 11 % slower.
    """
    m1, m2b = escape(tmp_path, 1.2, "1"), escape(tmp_path, 1.2, "2B", "C1")
    bag = read_bag(tmp_path / "mu1.2_1", {"/eaxle/vehicle_state": ["fx_rl", "normal_load_rl"]})
    tire = bag.tables["/eaxle/vehicle_state"]
    capacity = 1.2 * tire["normal_load_rl"]  # N, the gripping tire's friction at each instant
    assert float(np.max(tire["fx_rl"] / capacity)) > 0.95  # Mode 1 uses all the tire has
    assert float(np.max(capacity)) * WHEEL_RADIUS < m1.t0  # and that is less than one motor gives (T_0)
    assert m1.escape_time is not None and m2b.escape_time is not None
    assert m2b.escape_time <= 1.02 * m1.escape_time


def test_auto_engages_like_forced_2b(tmp_path: Path) -> None:
    """Shipped split-μ escape in auto: peak (mapped, half-shaft) within 5 % of forced 2B's, escape within 10 %."""
    auto, forced = escape(tmp_path, 3.2, "auto"), escape(tmp_path, 3.2, "2B", "C1")
    assert auto.escape_time is not None and forced.escape_time is not None
    assert auto.escape_time <= 1.10 * forced.escape_time
    assert auto.peak_high_mu_torque == pytest.approx(forced.peak_high_mu_torque, rel=0.05)
    assert auto.peak_high_mu_torque_shaft == pytest.approx(forced.peak_high_mu_torque_shaft, rel=0.05)
