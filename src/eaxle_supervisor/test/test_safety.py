"""Safety properties of the mode logic over random input sequences (hypothesis).

The sequences are the soak's (``eaxle_supervisor.soak``: forward and reversing speeds, split-μ,
TV requests, park, /diagnostics faults, SetMode requests, inputs that stop arriving, NaN, negative
or infinite input ages, non-finite numbers, bad dt), drawn here by hypothesis so that a failure
shrinks to a short counterexample. Every step is checked against every property of
``eaxle_supervisor.safety`` (each states itself in its docstring): among them, never LOCK above the
2B speed limit in either direction, never a dual lock rolling in either direction, a non-finite
input or dt leads to SAFE on the step that sees it, a NaN or negative input age is a timeout, and
the state stays finite whatever dt is.
"""

from __future__ import annotations

import collections
import math
import random
from collections.abc import Sequence
from typing import TypeVar

import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

from eaxle_model.modes import Clutch, ClutchState, Mode
from eaxle_supervisor import safety
from eaxle_supervisor.fsm import Supervisor
from eaxle_supervisor.safety import PROPERTIES, Monitor, statement
from eaxle_supervisor.soak import Segment, draw_sequence, main, run_sequence

from .support import DT, PARAMS, sample

T = TypeVar("T")
RATIOS = PARAMS.axle.ratios


class Draws:
    """The soak's :class:`~eaxle_supervisor.soak.Chooser` on hypothesis's draws."""

    def __init__(self, draw: st.DrawFn) -> None:
        self._draw = draw

    def choice(self, seq: Sequence[T]) -> T:
        return self._draw(st.sampled_from(seq))

    def uniform(self, a: float, b: float) -> float:
        return self._draw(st.floats(a, b))

    def randint(self, a: int, b: int) -> int:
        return self._draw(st.integers(a, b))


@st.composite
def sequences(draw: st.DrawFn) -> list[Segment]:
    return draw_sequence(Draws(draw), RATIOS)


@settings(max_examples=600)
@given(sequences())
def test_every_safety_property_on_every_step(sequence: list[Segment]) -> None:
    """Each property of ``eaxle_supervisor.safety`` holds on every step of every sequence."""
    tally: collections.Counter[str] = collections.Counter()
    found = run_sequence(Supervisor(PARAMS), Monitor(PARAMS), sequence, tally)
    for kind in tally:
        event(kind)
    if found:
        step, name, inp = found[0]
        pytest.fail(f"step {step}: {statement(getattr(safety, name))}\n{inp}")


def test_the_soak_checks_every_property_and_finds_no_violation(capsys: pytest.CaptureFixture[str]) -> None:
    """A short soak: every property is checked (none is vacuous) and none is violated; exit status 0."""
    assert main(["--sequences", "300", "--seed", "7", "--quiet"]) == 0
    lines = capsys.readouterr().out.splitlines()
    counts = {w[1]: (int(w[3]), int(w[5])) for w in (line.split() for line in lines) if w[0] == "property"}
    assert list(counts) == [p.__name__ for p in PROPERTIES]
    assert all(checks > 0 and violations == 0 for checks, violations in counts.values()), counts
    assert lines[-1] == "violations 0"
    assert any("reversing in mode 2B" in line for line in lines)
    assert any("after 2A was left for the clutch temperature limit" in line for line in lines)


def test_the_monitor_catches_a_lock_reversing_beyond_the_limit() -> None:
    """The property that found the reverse bug: a 2B output at v_x = −8.5 m/s is a violation."""
    monitor = Monitor(PARAMS)
    sup = Supervisor(PARAMS)
    inp = sample(-8.5)
    state, out = sup.step(sup.initial(), inp, DT)
    locked = out._replace(mode=Mode.MODE_2B, active_clutch=Clutch.C2, clutch_state=ClutchState.LOCK)
    violated = {p.__name__ for p in monitor.observe(inp, DT, state, locked)}
    assert violated == {"no_lock_above_the_lock_speed", "lock_engages_slow_or_synchronous"}


def test_the_monitor_catches_a_slip_on_a_hot_clutch() -> None:
    """2A on C1 at the leave temperature is a violation, and so it stays until C1 has cooled to the resume
    temperature; 2A on the cold C2 meanwhile is none."""
    t = PARAMS.thermal
    leave, resume = t.temperature_limit - t.leave_margin, t.temperature_limit - t.resume_margin
    monitor = Monitor(PARAMS)
    sup = Supervisor(PARAMS)
    state, out = sup.step(sup.initial(), sample(10.0), DT)
    slip = out._replace(mode=Mode.MODE_2A, clutch_state=ClutchState.SLIP)

    def flagged(temperature_c1: float, clutch: Clutch) -> bool:
        inp = sample(10.0, temperature_c1=temperature_c1, temperature_c2=80.0)
        violated = monitor.observe(inp, DT, state, slip._replace(active_clutch=clutch))
        return safety.no_slip_on_a_hot_clutch in violated

    assert not flagged(leave - 0.01, Clutch.C1)
    assert flagged(leave, Clutch.C1)
    assert flagged(resume + 0.01, Clutch.C1)
    assert not flagged(resume + 0.01, Clutch.C2)
    assert not flagged(resume, Clutch.C1)
    assert flagged(math.nan, Clutch.C1)


def test_the_monitor_expects_safe_for_a_nan_age_and_a_nan_dt() -> None:
    """Mode 1 on a step with a NaN input age, or with a NaN dt, is a violation (the unfixed supervisor's output)."""
    monitor = Monitor(PARAMS)
    sup = Supervisor(PARAMS)
    state, healthy = sup.step(sup.initial(), sample(1.0), DT)
    assert healthy.mode == Mode.MODE_1
    violated = {p.__name__ for p in monitor.observe(sample(1.0, age=math.nan), DT, state, healthy)}
    assert violated == {"timeout_is_safe"}
    violated = {p.__name__ for p in monitor.observe(sample(1.0), math.nan, state, healthy)}
    assert violated == {"non_finite_is_safe"}


def test_a_sequence_number_replays_the_same_sequence(capsys: pytest.CaptureFixture[str]) -> None:
    """Sequence K of a seed is the same alone (``--first K --sequences 1``) as within a longer soak."""
    whole = draw_sequence(random.Random("3:4"), RATIOS)
    assert main(["--seed", "3", "--first", "4", "--sequences", "1", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert f"steps {sum(seg.steps for seg in whole)} seed 3" in out
