"""``eaxle sweep`` end to end: the shipped smoke sweep on a LocalCluster, determinism across worker
counts, resuming after a killed sweep, a failing point, bad specs, and ``eaxle sweep plot``."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.compute as pc
import pytest

from eaxle_analysis.analyze import evaluate_runs
from eaxle_analysis.report import html_text
from eaxle_bringup.cli import main
from eaxle_bringup.errors import EXIT_TERMINATED
from eaxle_runtime import bagmeta
from eaxle_runtime.bagrecover import inspect
from eaxle_sweep.rows import TIMING
from eaxle_sweep.store import PARTS, read

ROOT = Path(__file__).resolve().parents[3]
SMOKE = ROOT / "sweeps" / "smoke.yaml"
SHIPPED = sorted((ROOT / "sweeps").glob("*.yaml"))


def rows(table: pa.Table) -> list[dict[str, Any]]:
    """The table's rows without the columns that differ between two runs of the same point."""
    return [{k: v for k, v in r.items() if k not in TIMING} for r in table.to_pylist()]


@pytest.fixture(scope="module")
def smoke2(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The smoke sweep on a LocalCluster of two worker processes (its bags kept)."""
    out = tmp_path_factory.mktemp("smoke2")
    assert main(["sweep", str(SMOKE), "--out", str(out), "--workers", "2", "--keep-bags"]) == 0
    return out


def test_the_smoke_sweep_gives_one_row_per_point_with_the_paper_trend(smoke2: Path) -> None:
    t = read(smoke2)
    assert t.num_rows == 4 and set(t.column("status").to_pylist()) == {"ok"}
    by = {(r["mode"], r["sim.vehicle.mass"]): r for r in t.to_pylist()}
    for mass in (260.0, 290.0):
        m1, m2b = by[("1", mass)], by[("2B", mass)]
        assert m2b["clutch"] == "C1" and m1["clutch"] is None
        # paper §5.1: Mode 1 peaks at T_0, 2B aggregates ≈ 2.9·T_0 and escapes ≈ 2.3× sooner (0.43 → 0.19 s)
        assert abs(m1["escape.peak_high_mu_ratio"] - 1.0) < 0.05
        assert 2.4 < m2b["escape.peak_high_mu_ratio"] < 3.4
        assert m1["escape.escape_time"] > 1.8 * m2b["escape.escape_time"]
        assert m1["modes"] == "1" and m2b["modes"] == "2B(C1)"
        assert m1["kind"] == "escape" and m1["paper_case"] == "I" and m1["version"] == m2b["version"]
    # Mode 1's independent drive: a heavier car on the same torque escapes later
    assert by[("1", 290.0)]["escape.escape_time"] > by[("1", 260.0)]["escape.escape_time"]
    assert not list((smoke2 / PARTS).glob("*.parquet"))  # compacted


def test_one_worker_gives_the_same_table_as_two(smoke2: Path, tmp_path: Path) -> None:
    assert main(["sweep", str(SMOKE), "--out", str(tmp_path), "--workers", "1"]) == 0
    assert rows(read(tmp_path)) == rows(read(smoke2))


def test_a_rerun_skips_every_finished_point(smoke2: Path, capsys: pytest.CaptureFixture[str]) -> None:
    before = read(smoke2)
    assert main(["sweep", str(SMOKE), "--out", str(smoke2)]) == 0
    assert "0 ran ok, 0 failed, 4 finished before" in capsys.readouterr().err
    assert read(smoke2).equals(before)


def _sweep_process(out: Path) -> subprocess.Popen[bytes]:
    eaxle = Path(sys.executable).with_name("eaxle")
    cmd = [str(eaxle), "sweep", str(SMOKE), "--out", str(out), "--workers", "2"]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)


def _finished(out: Path) -> dict[str, float]:
    """Key → wall time of every point finished in ``out``."""
    t = read(out)
    return dict(zip(t.column("key").to_pylist(), t.column("wall_time").to_pylist(), strict=True)) if t.num_rows else {}


def _interrupt(out: Path, how: str) -> dict[str, float]:
    """Start the smoke sweep into ``out`` as its own process, stop it once a new point finished, return the rows."""
    before = set(_finished(out))
    proc = _sweep_process(out)
    try:
        deadline = time.monotonic() + 300
        while not {p.stem for p in (out / PARTS).glob("*.parquet")} - before:
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "no point finished in 300 s"
            time.sleep(0.02)
        if how == "SIGTERM":  # what a batch system sends: the sweep stops cleanly
            proc.send_signal(signal.SIGTERM)
            assert proc.wait(120) == EXIT_TERMINATED
        else:  # the machine goes away: the sweep and its workers die at once
            os.killpg(proc.pid, signal.SIGKILL)
            assert proc.wait(60) == -signal.SIGKILL
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        proc.communicate()
    return _finished(out)


def test_a_killed_sweep_resumes_without_computing_a_point_twice(
    smoke2: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    after_term = _interrupt(tmp_path, "SIGTERM")
    assert 1 <= len(after_term) < 4
    after_kill = _interrupt(tmp_path, "SIGKILL")  # resumed, then killed with its workers
    assert len(after_term) < len(after_kill) <= 4
    assert {k: after_kill[k] for k in after_term} == after_term  # finished points kept their rows
    capsys.readouterr()
    assert main(["sweep", str(SMOKE), "--out", str(tmp_path), "--workers", "2"]) == 0
    err = capsys.readouterr().err
    assert f"{4 - len(after_kill)} ran ok, 0 failed, {len(after_kill)} finished before" in err
    final = _finished(tmp_path)
    assert {k: final[k] for k in after_kill} == after_kill  # no point ran twice
    assert rows(read(tmp_path)) == rows(read(smoke2))


def test_a_failing_point_is_recorded_with_its_error_and_not_rerun(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tmp_path / "failing.yaml"
    spec.write_text(
        "scenarios: scenario1_split_mu\nmodes: '1'\nduration: 0.3\n"
        "grid:\n  allocator.yaw_control.kp: [1000.0, -5.0]\n"  # a gain below the allowed range
    )
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1"]) == 1
    by = {r["allocator.yaw_control.kp"]: r for r in read(out).to_pylist()}
    assert by[1000.0]["status"] == "ok" and by[1000.0]["error"] is None
    assert by[-5.0]["status"] == "failed"
    assert "ParameterError" in by[-5.0]["error"] and "kp = -5.0 is outside" in by[-5.0]["error"]
    assert "failed: " in capsys.readouterr().err
    assert main(["sweep", str(spec), "--out", str(out)]) == 1  # still failed; nothing reran
    assert "0 ran ok, 0 failed, 2 finished before" in capsys.readouterr().err


def test_bags_written_in_the_workers_are_whole_and_a_point_cut_before_its_escape_says_partial(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tmp_path / "short.yaml"
    spec.write_text("scenarios: scenario1_split_mu\nmodes: ['1', '2B']\nclutch: C1\nduration: 0.25\n")
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1", "--keep-bags"]) == 0  # partial is not failed
    by = {r["mode"]: r for r in read(out).to_pylist()}
    m1, m2b = by["1"], by["2B"]
    # paper §5.1: Mode 1 escapes at t_e ≈ 0.43 s, after the 0.25 s run: its Scenario I metrics are partial
    assert m1["status"] == "ok" and m1["partial"] is True and m1["escape.escape_time"] is None
    assert m1["partial_reasons"].startswith("the run ends before v_x reached v_e = 1.5 m/s and before its window")
    # Mode 2B escapes at ≈ 0.19 s, inside the run
    assert m2b["partial"] is False and m2b["partial_reasons"] is None and m2b["escape.escape_time"] < 0.25
    assert f"partial: {m1['key']} scenario1_split_mu mode 1: the run ends before" in capsys.readouterr().err
    for r in (m1, m2b):  # each bag written in a Dask worker process: finalized and complete
        bag = out / "bags" / r["key"] / "bag"
        found = inspect(bag)
        assert found.whole and found.lost is None and found.custom_data["eaxle.mode"] == r["mode"]
        listed = bagmeta.read(bag)["topics_with_message_count"]
        assert {t["topic_metadata"]["name"]: t["message_count"] for t in listed} == {
            t.name: t.count for t in found.topics
        }
        (again,) = evaluate_runs([bag]).results  # read back here: the row's metrics
        assert again.metrics is not None and again.metrics.escape is not None and not again.errors
        assert again.metrics.escape.escape_time == r["escape.escape_time"]
        assert again.metrics.is_partial is r["partial"]
        assert json.loads((bag / "metrics.json").read_text())["runs"][0]["partial"] is r["partial"]


BAD: list[tuple[str, str]] = [
    ("scenarios: nowhere\n", "scenarios[0]: unknown scenario 'nowhere'"),
    ("scenarios: scenario1_split_mu\ngrid: {sim.vehicle.mas: [1.0]}\n",
     "grid: sim.vehicle.mas: node 'sim' has no parameter 'vehicle.mas' (did you mean sim.vehicle.mass?)"),
    ("scenarios: scenario1_split_mu\ngrid: {bridge.no_such: [1]}\n", "node 'bridge' has no parameter 'no_such'"),
    ("scenarios: scenario1_split_mu\ngrid: {ecu.interface: [virtual]}\n",
     "unknown node 'ecu'; allowed: sim, supervisor, allocator, bridge, axle"),
    ("scenarios: scenario1_split_mu\nset: {allocator.yaw_control.kp: -1.0}\n", "kp = -1.0 is outside"),
    ("scenarios: scenario1_split_mu\nmodes: [1, 4]\n", "modes: '4' is not a mode"),
    ("scenarios: scenario1_split_mu\ngrid: {axle.motor.t_max: [fast]}\n",
     "grid: axle.motor.t_max: 'fast': the parameter is a number"),
]  # fmt: skip


@pytest.mark.parametrize(("text", "message"), BAD, ids=[m for _, m in BAD])
def test_a_bad_spec_is_one_line_and_exit_status_2(
    tmp_path: Path, text: str, message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tmp_path / "bad.yaml"
    spec.write_text(text)
    assert main(["sweep", str(spec), "--dry-run"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith(f"eaxle sweep: error: {spec}: ") and message in err


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_every_shipped_sweep_is_valid(path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sweep", str(path), "--dry-run"]) == 0
    count = int(capsys.readouterr().out.strip().splitlines()[-1].split()[0])
    expected = {"smoke": 4, "robustness_scenario1": 150, "robustness_scenario2": 96, "design_lambda": 28,
                "robustness_scenario2_local": 18}
    assert count == expected[path.stem]


def test_plot_draws_the_smoke_sweep(smoke2: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    plot = ["sweep", "plot", str(smoke2), "--metric", "escape_time", "--ratio", "1/2B", "--out", str(tmp_path)]
    assert main(plot) == 0
    out = capsys.readouterr().out
    assert "figure: " in out and (tmp_path / "report.html").exists()
    assert main(["sweep", "plot", str(tmp_path / "nothing")]) == 2
    assert "no sweep results here" in capsys.readouterr().err


def _ratios(table: pa.Table, axis: str, metric: str, a: str, b: str) -> list[float]:
    """metric(mode a) / metric(mode b) of the ok points equal but for their mode, straight from the rows."""
    ok = table.filter(pc.equal(table["status"], "ok"))
    sides = [ok.filter(pc.equal(ok["mode"], m)).select([axis, metric]).rename_columns([axis, m]) for m in (a, b)]
    pairs = sides[0].join(sides[1], axis)
    return [float(x) for x in pc.divide(pairs[a], pairs[b]).to_pylist()]


def test_analyze_puts_the_sweeps_maps_and_verdicts_in_the_report(
    smoke2: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bags = sorted(str(p) for p in (smoke2 / "bags").glob("*/bag"))  # the sweep's own runs, beside its map
    assert len(bags) == 4
    out = tmp_path / "analysis"
    assert main(["analyze", *bags, "--sweep", str(smoke2), "--out", str(out), "--no-modal", "--quiet"]) == 0
    stdout = capsys.readouterr().out
    ratios = _ratios(read(smoke2), "sim.vehicle.mass", "escape.escape_time", "1", "2B")
    assert len(ratios) == 2 and all(r > 1.8 for r in ratios)  # paper §5.1: 2B escapes ≈ 2.3× sooner
    (sweep,) = json.loads((out / "metrics.json").read_text())["robustness"]
    assert (sweep["name"], sweep["ok"], sweep["failed"]) == ("smoke", 4, 0)
    (m,) = sweep["maps"]
    (series,) = m["series"]
    assert (series["min"], series["max"]) == (pytest.approx(min(ratios)), pytest.approx(max(ratios)))
    html = (out / "report.html").read_text()
    assert "<h2>Robustness: smoke</h2>" in html and "<h2>Comparison with the paper</h2>" in html
    figure = out / m["figure"]
    assert figure.parent == out / "figures" / "robustness" / "smoke" and figure.stat().st_size > 10_000
    assert f"{figure.name}</figcaption>" in html and html.count('<img alt="') > 1  # the map and the runs' figures
    for verdict, (op, threshold) in zip(series["verdicts"], ((">=", 1.0), (">=", 1.8)), strict=True):
        holds = sum(1 for r in ratios if r >= threshold)
        assert (verdict["op"], verdict["threshold"], verdict["holds"], verdict["points"]) == (op, threshold, holds, 2)
        assert verdict["share"] == pytest.approx(holds / len(ratios))
        line = next(x for x in stdout.splitlines() if f": ≥ {threshold:g} (" in x)
        assert f"({holds} of 2 points)" in line and f"values {min(ratios):.3g}–{max(ratios):.3g}" in line
        assert html_text(line.strip()) in html


def test_analyze_refuses_a_sweep_folder_whose_spec_declares_no_maps(
    smoke2: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "old"
    folder.mkdir()
    shutil.copy(smoke2 / "results.parquet", folder)
    info = json.loads((smoke2 / "sweep.json").read_text())
    (folder / "sweep.json").write_text(json.dumps({k: v for k, v in info.items() if k != "report"}))
    assert main(["analyze", "--sweep", str(folder), "--out", str(tmp_path / "a"), "--no-modal", "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith(f"eaxle analyze: error: --sweep {folder}: its spec ")
    assert "declares no maps; add a report: block" in err


def test_options_of_the_other_form_are_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sweep", str(SMOKE), "--dry-run", "--x", "sim.vehicle.mass"]) == 2
    assert "--x belongs to `eaxle sweep plot DIR`" in capsys.readouterr().err
    assert main(["sweep", str(SMOKE), "--workers", "0", "--out", "x"]) == 2
    assert main(["sweep", str(SMOKE), "--out", str(SMOKE)]) == 2
    assert "exists and is not a directory" in capsys.readouterr().err
