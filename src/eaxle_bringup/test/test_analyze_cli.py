"""``eaxle analyze`` end to end on recorded synthetic runs: outputs, summary, exit status on bad input."""

from __future__ import annotations

import importlib.util
import json
import shutil
import sys
from pathlib import Path
from types import ModuleType

import pytest

from eaxle_bringup.cli import main


def _synthetic() -> ModuleType:
    """eaxle_analysis's known-answer run recorder (its test helper), loaded from the source tree."""
    path = Path(__file__).resolve().parents[2] / "eaxle_analysis" / "test" / "synthetic.py"
    spec = importlib.util.spec_from_file_location("eaxle_analysis_synthetic", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def bags(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    syn = _synthetic()
    root = tmp_path_factory.mktemp("bags")
    scen1, scen2 = syn.escape_scenario(), syn.window_scenario()
    return {
        "m1": syn.record(root / "m1", syn.escape_trajectory(3.7, 241.72, 0.2, 5.0), 1.0, scen1, mode="1"),
        "m2b": syn.record(root / "m2b", syn.escape_trajectory(7.9, 695.57, 0.15, 2.0), 1.0, scen1, mode="2B"),
        "w1": syn.record(root / "w1", syn.window_trajectory(-100.0, 400.0, 2.93), 1.0, scen2, mode="1"),
        "w2a": syn.record(root / "w2a", syn.window_trajectory(-141.0, 410.0, 0.08, 60.0), 1.0, scen2, mode="2A"),
        "long": syn.record(root / "long", syn.escape_trajectory(3.7, 241.72, 0.2, 5.0), 3.0, scen1, mode="1"),
        # killed at t = 0.65 s inside its window t ∈ [0.6, 0.9] s (as a run killed at 24.5 s of [24, 28] s)
        "w2a_cut": syn.record(
            root / "w2a_cut", syn.window_trajectory(-141.0, 410.0, 0.08, 60.0), 0.65, scen2, mode="2A"
        ),
    }


def test_two_scenarios_four_runs(bags: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    runs = [str(bags[k]) for k in ("m1", "m2b", "w1", "w2a")]
    assert main(["analyze", *runs, "--out", str(tmp_path)]) == 0
    cap = capsys.readouterr()
    assert "Comparison with the paper" in cap.out and f"Report:  {tmp_path / 'report.html'}" in cap.out
    assert "Torsional modes and the stick-slip boundary" in cap.out and "Mode 2A, C1 slipping" in cap.out
    assert (tmp_path / "figures" / "modal" / "campbell.png").is_file()
    assert "read m1: 2100 messages" in cap.err  # progress: one line per run off a terminal
    doc = json.loads((tmp_path / "metrics.json").read_text())
    by = {r["label"]: r for r in doc["runs"]}
    assert by["m2b"]["metrics"]["escape"]["escape_time"] == pytest.approx(1.5 / 7.9)
    assert by["w2a"]["metrics"]["window"]["delta_tw_gain"] == pytest.approx(1.41)
    assert (tmp_path / "figures").is_dir() and any((tmp_path / "figures").glob("*fig10_escape.png"))


def test_bare_mcap_and_explicit_baseline(bags: dict[str, Path], tmp_path: Path) -> None:
    (mcap,) = bags["w2a"].glob("*.mcap")
    args = ["analyze", str(mcap), "--baseline", str(bags["w1"]), "--out", str(tmp_path), "--quiet", "--no-modal"]
    assert main(args) == 0
    assert not (tmp_path / "figures" / "modal").exists()  # --no-modal
    doc = json.loads((tmp_path / "metrics.json").read_text())
    window = next(r for r in doc["runs"] if r["label"] == "w2a")["metrics"]["window"]
    assert (window["delta_tw_gain"], window["baseline"]) == (pytest.approx(1.41), "w1")


def test_truncated_bag_exits_non_zero_with_partial_results(
    bags: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cut = tmp_path / "cut"
    shutil.copytree(bags["long"], cut)
    (mcap,) = cut.glob("*.mcap")
    mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size * 3 // 4])
    out = tmp_path / "out"
    assert main(["analyze", str(cut), str(bags["m2b"]), "--out", str(out), "--quiet", "--no-modal"]) == 1
    err = capsys.readouterr().err
    (line,) = err.strip().splitlines()  # one line for the one damaged run
    assert line.startswith(f"eaxle analyze: {cut}: truncated")
    doc = json.loads((out / "metrics.json").read_text())
    cut_run = next(r for r in doc["runs"] if r["label"] == "cut")
    assert cut_run["metrics"]["escape"]["escape_time"] == pytest.approx(1.5 / 3.7)
    assert cut_run["truncated"] and doc["errors"]


def test_out_must_be_a_directory(bags: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    afile = tmp_path / "f"
    afile.write_text("x")
    assert main(["analyze", str(bags["m1"]), "--out", str(afile)]) == 2
    assert "is not a directory" in capsys.readouterr().err


def test_missing_run_exits_one(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", str(tmp_path / "nope"), "--out", str(tmp_path / "o"), "--quiet", "--no-modal"]) == 1
    assert "no such file" in capsys.readouterr().err


def test_a_partly_recorded_window_exits_non_zero_unless_accepted(
    bags: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    runs = [str(bags["w1"]), str(bags["w2a_cut"])]
    assert main(["analyze", *runs, "--out", str(tmp_path / "strict"), "--quiet", "--no-modal"]) == 1
    cap = capsys.readouterr()
    (line,) = cap.err.strip().splitlines()
    assert line.startswith("eaxle analyze: partial: ") and line.endswith("exit status 1 unless --accept-partial")
    assert "t ∈ [0.6, 0.9] s is only partly recorded (data t ∈ [0.600, 0.650] s, 17 % of it)" in cap.err
    assert "0.08 (partial)" in cap.out and "partial" in cap.out.split("Comparison with the paper")[0]
    assert "(PARTIAL: its window is only partly recorded)" in cap.out  # the paper table's source
    doc = json.loads((tmp_path / "strict" / "metrics.json").read_text())
    by = {r["label"]: r for r in doc["runs"]}
    assert by["w2a_cut"]["partial"] is True and by["w1"]["partial"] is False
    assert by["w2a_cut"]["metrics"]["window"]["partial"] is True
    assert by["w2a_cut"]["metrics"]["window"]["covered"] == [pytest.approx(0.6), pytest.approx(0.65)]
    assert doc["partial"] == by["w2a_cut"]["partial_reasons"] and doc["errors"] == []
    rows = {r["key"]: r for r in doc["comparison"]}
    assert rows["s2_80_err_2a"]["partial"] is True and rows["s2_80_err_m1"]["partial"] is False
    html = (tmp_path / "strict" / "report.html").read_text()
    assert "Partial runs" in html and "w2a_cut (Mode 2A) — PARTIAL" in html
    assert "PARTIAL: t ∈ [0.600, 0.650] of [0.6, 0.9] s" in html

    accepted = ["--out", str(tmp_path / "accepted"), "--quiet", "--no-modal", "--accept-partial"]
    assert main(["analyze", *runs, *accepted]) == 0
    assert "accepted (--accept-partial)" in capsys.readouterr().err


def test_accept_partial_does_not_hide_errors(bags: dict[str, Path], tmp_path: Path) -> None:
    cut = tmp_path / "cut"
    shutil.copytree(bags["long"], cut)
    (mcap,) = cut.glob("*.mcap")
    mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])
    assert main(["analyze", str(cut), "--out", str(tmp_path / "out"), "--quiet", "--no-modal", "--accept-partial"]) == 1
