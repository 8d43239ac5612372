"""Free torsional oscillations of the plant against the linear model's eigenvalues (within 5 %)."""

from __future__ import annotations

import numpy as np
import pytest

from eaxle_plant.modalcheck import Agreement, dominant_oscillation, launch_2b, matrix_pencil, mode1_step

from .helpers import params

# the plant's 1 ms step is second order in the tires (Heun): its own share of the 25 Hz wheel mode's
# decay error is ≈ 0.5 % at 1 substep and ≈ 0.04 % at 4. What remains at any step (≈ 1.4 % in the decay,
# 0.2 % in the frequency after the 2 N·m step; 0.4 % and 0.1 % after 0.5 N·m) is the plant's nonlinearity
# over the step's amplitude, which the linear model leaves out. The checks run at 4 substeps.
FINE = {"substeps": 4}


def test_matrix_pencil_recovers_damped_sinusoids() -> None:
    """Two damped sinusoids, a decaying exponential and an offset: poles to 1e-6."""
    t = np.arange(300) * 1e-3
    y = 3.0 * np.exp(-40 * t) * np.cos(2 * np.pi * 25 * t + 0.3) + np.exp(-150 * t) * np.cos(2 * np.pi * 47 * t)
    y += 2.0 * np.exp(-200 * t) + 5.0
    found = dominant_oscillation(y, 1e-3, (10.0, 40.0))
    assert found.frequency == pytest.approx(25.0, rel=1e-6)
    assert found.decay_rate == pytest.approx(40.0, rel=1e-6)
    assert found.amplitude == pytest.approx(3.0, rel=1e-6)
    s, _ = matrix_pencil(y, 1e-3, 6)
    assert min(abs(s - complex(-150.0, 2 * np.pi * 47))) < 1e-4


def test_mode1_step() -> None:
    """A 2 N·m step on both motors at 10 m/s in Mode 1: the wheels' 25 Hz mode on the tires."""
    a = mode1_step(*params("straight_gentle", {"scenario.initial_speed": 10.0, **FINE}))
    assert 20.0 < a.linear_frequency < 30.0
    assert abs(a.frequency_error) < 0.05, a
    assert abs(a.decay_error) < 0.05, a
    # the whole response, not only the mode: linear and plant within 5 % of the 23 N·m step
    assert np.max(np.abs(a.signal - a.linear_signal)) < 0.05 * 2.0 * 11.458


def _mode1_step(substeps: int, step: tuple[float, float] = (2.0, 2.0)) -> Agreement:
    return mode1_step(*params("straight_gentle", {"scenario.initial_speed": 10.0, "substeps": substeps}), step=step)


def test_mode1_step_discrepancy_the_plants_step_adds_is_second_order() -> None:
    """Against the plant at 16 substeps, what the plant's step adds to the discrepancy falls ≥ 8× from 1 to 4
    substeps (second order: 16×; a first-order tire step gives 4×)."""
    coarse, fine, reference = _mode1_step(1), _mode1_step(4), _mode1_step(16)
    for error in ("decay_error", "frequency_error"):
        c, f, r = (getattr(a, error) for a in (coarse, fine, reference))
        assert abs(f - r) < abs(c - r) / 8.0, (error, c, f, r)


def test_mode1_step_remaining_discrepancy_is_the_amplitude() -> None:
    """At a fine step the discrepancy left is the plant's nonlinearity: a 4× smaller step, a ≥ 2× smaller error."""
    large, small = _mode1_step(16), _mode1_step(16, (0.5, 0.5))
    assert abs(small.decay_error) < 0.5 * abs(large.decay_error)
    assert abs(small.frequency_error) < 0.7 * abs(large.frequency_error)


def test_scenario1_2b_launch_small_signal() -> None:
    """The ≈ 8 Hz mode of the locked pair after the 2B launch: a small torque dip at 0.5 s rings as predicted."""
    check = launch_2b(*params("scenario1_split_mu", FINE), start=0.5)
    a = check.small_signal
    assert 7.0 < a.linear_frequency < 9.0
    assert abs(a.frequency_error) < 0.05, a
    assert abs(a.decay_error) < 0.05, a


def test_scenario1_2b_launch_oscillation() -> None:
    """The launch's own oscillation (≈ 40 N·m at 0.3 s) has the linear frequency; it decays more slowly
    than the small-signal mode because the gripping tire swings through the flatter part of its curve."""
    check = launch_2b(*params("scenario1_split_mu"), start=0.3)
    assert check.launch.amplitude > 20.0
    assert abs(check.launch.frequency / check.small_signal.linear_frequency - 1.0) < 0.05
    assert 0.0 < check.launch.decay_rate < check.small_signal.linear_decay
