"""``eaxle run`` asked for a run that ends inside its scenario's evaluation window."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from eaxle_bringup.cli import main


def test_a_run_shorter_than_its_window_succeeds_and_says_partial(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--duration 24.5 of a t ∈ [24, 28] s window: the run did what was asked; its metrics say partial."""
    bag = tmp_path / "short"
    args = ["run", "scenario2_80kmh_5deg", "--mode", "2A", "--clutch", "C1", "--duration", "24.5"]
    assert main([*args, "--record", str(bag)]) == 0
    out = capsys.readouterr().out
    assert "(partial)" in out
    (run,) = json.loads((bag / "metrics.json").read_text())["runs"]
    assert run["partial"] is True and run["errors"] == []
    window = run["metrics"]["window"]
    assert window["partial"] is True and window["covered"] == [pytest.approx(24.0), pytest.approx(24.5)]
    assert "only partly recorded" in run["partial_reasons"][0]


def test_a_run_that_ends_before_its_window_succeeds_and_says_so(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--duration 0.3 of a t ∈ [24, 28] s window: exit 0, and the terminal says the window was not reached."""
    args = ["run", "scenario2_80kmh_5deg", "--mode", "2A", "--clutch", "C1", "--duration", "0.3"]
    assert main([*args, "--record", str(tmp_path / "short")]) == 0
    notes = [line for line in capsys.readouterr().err.splitlines() if line.startswith("eaxle run: note: ")]
    assert "the run ends at t = 0.3 s, before the end of its evaluation window t ∈ [24, 28] s" in notes[0]
    assert any("holds no /eaxle/tv_status sample" in line for line in notes[1:])
