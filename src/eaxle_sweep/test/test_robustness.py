"""The robustness maps ``eaxle analyze --sweep DIR`` draws: the spec's maps from the results folder alone,
each claim counted on every point, one-line errors for a folder that cannot give them."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pytest

from eaxle_sweep import spec
from eaxle_sweep.robustness import RobustnessError, robustness, sweep_maps
from eaxle_sweep.store import Store

ETA, GRADE, KP = "allocator.reference.adhesion_margin", "sim.scenario.grade", "allocator.yaw_control.kp"
#: Mode 1 / Mode 2A yaw-rate error ratio at kp = 1000, by η; it scales with kp / 1000
BASE_RATIO = {0.80: 20.0, 0.85: 6.0, 0.90: 2.0}
GRADES = (0.26, 0.34, 0.38)
KPS = (1000.0, 1200.0)
REPORT: list[dict[str, Any]] = [
    {"title": "yaw-rate error ratio", "x": ETA, "y": GRADE, "metric": "window.yaw_rate_error_mean_abs_deg_s",
     "ratio": "1/2A", "claims": [{"threshold": ">= 5", "says": "2A cuts the error at least 5x"}]},
    {"title": "ΔT_w gain", "x": ETA, "y": GRADE, "metric": "window.delta_tw_mean", "ratio": "2A/1",
     "claims": ["> 1.3"]},
]  # fmt: skip
FAILED = (0.90, 0.38, 1000.0)  # its Mode 2A point failed: no pair there
PARTIAL = (0.85, 0.26, 1200.0)  # its Mode 2A point has no yaw-rate error (a run cut before its window)


def ratio(eta: float, kp: float) -> float:
    return BASE_RATIO[eta] * kp / 1000.0


def gain(grade: float) -> float:
    return 1.0 + grade


def sweep_rows() -> list[dict[str, Any]]:
    """Mode 1 with 3 deg/s of error and ΔT_w = −100 N·m; Mode 2A with the error / ratio and ΔT_w × gain."""
    rows = []
    for eta in BASE_RATIO:
        for grade in GRADES:
            for kp in KPS:
                for mode in ("1", "2A"):
                    two = mode == "2A"
                    row = {"key": f"{eta}-{grade}-{kp}-{mode}", "scenario": "scenario2_80kmh_5deg", "mode": mode,
                           "clutch": "C1" if two else None, ETA: eta, GRADE: grade, KP: kp, "status": "ok",
                           "error": None, "partial": False, "kind": "window",
                           "window.yaw_rate_error_mean_abs_deg_s": 3.0 / ratio(eta, kp) if two else 3.0,
                           "window.delta_tw_mean": -100.0 * (gain(grade) if two else 1.0)}  # fmt: skip
                    if two and (eta, grade, kp) == FAILED:
                        row.update(status="failed", error="ParameterError: refused")
                    if two and (eta, grade, kp) == PARTIAL:
                        row.update(partial=True, **{"window.yaw_rate_error_mean_abs_deg_s": None})
                    rows.append(row)
    return rows


def results(folder: Path, rows: list[dict[str, Any]], report: Any = REPORT) -> Path:
    """A results folder as ``eaxle sweep`` leaves it: the table, and sweep.json with the spec's maps."""
    store = Store(folder)
    for r in rows:
        store.add(r)
    store.compact()
    info = {"name": "robust2", "description": "synthetic Scenario II", "spec": "sweeps/x.yaml",
            "axes": [ETA, GRADE, KP], "nominal": {ETA: 0.85, GRADE: 0.34, KP: 1000.0}, "modes": ["1", "2A"],
            "points": len(rows), "version": "v1"}  # fmt: skip
    if report is not None:
        info["report"] = report
    store.write_sweep(info)
    return folder


def test_each_claim_is_counted_on_every_pair_and_the_maps_are_drawn(tmp_path: Path) -> None:
    out = tmp_path / "report"
    maps = sweep_maps(results(tmp_path / "sweep", sweep_rows()), out)
    assert maps.counts == {"rows": 36, "ok": 35, "failed": 1, "partial": 1}
    yaw, gains = maps.maps
    pairs = [(e, g, k) for e in BASE_RATIO for g in GRADES for k in KPS if (e, g, k) != FAILED]
    # the yaw-rate error ratio: the pair of the partial 2A point has no value
    (s,) = yaw.series
    assert len(s.values) == len(pairs) == 17 and len(s.finite) == 16
    (v,) = s.verdicts
    expected = sum(1 for e, g, k in pairs if (e, g, k) != PARTIAL and ratio(e, k) >= 5.0)
    assert (v.holds, v.points) == (expected, 16) and math.isclose(v.share, expected / 16)
    assert sorted(s.finite) == pytest.approx(sorted(ratio(e, k) for e, g, k in pairs if (e, g, k) != PARTIAL))
    assert s.operating_point == pytest.approx(ratio(0.85, 1000.0))  # η 0.85, grade 0.34, kp 1000 is a point
    # the ΔT_w gain, > 1.3 on the two steeper grades
    (g,) = gains.series
    (w,) = g.verdicts
    assert (w.holds, w.points) == (sum(1 for _, grade, _ in pairs if gain(grade) > 1.3), 17)
    line = gains.lines()[0]
    assert line.startswith(f"ΔT_w gain: > 1.3 holds on {w.holds} of 17 points ({100 * w.holds / 17:.0f} %)")
    assert "values 1.26–1.38, 1.34 at the paper's operating point" in line
    # both claims at once, on the points where both maps have a value
    both = [(e, gr, k) for e, gr, k in pairs if (e, gr, k) != PARTIAL]
    assert maps.together() is not None
    text, count = maps.together() or ("", None)
    assert text == "≥ 5 and > 1.3" and count is not None and count.points == len(both) == 16
    assert count.holds == sum(1 for e, gr, k in both if ratio(e, k) >= 5.0 and gain(gr) > 1.3)
    assert maps.lines()[-1] == f"Every claim at once (≥ 5 and > 1.3) holds {count.where}"
    # heatmaps under the report's figures, with the section and the numbers for metrics.json
    for m in maps.maps:
        assert m.plot.path.parent == out / "figures" / "robustness" / "robust2" and m.plot.path.stat().st_size > 10_000
    section = maps.section()
    assert section.title == "Robustness: robust2" and len(section.plots) == 2
    assert maps.lines()[0] in section.paragraphs and "1 failed (not counted)" in section.paragraphs[1]
    doc = json.loads(json.dumps(maps.as_json(out), allow_nan=False))
    verdict = doc["maps"][0]["series"][0]["verdicts"][0]
    assert (verdict["claim"], verdict["holds"], verdict["points"]) == ("≥ 5", v.holds, 16)
    assert (doc["together"]["holds"], doc["together"]["points"]) == (count.holds, 16)
    assert doc["maps"][0]["figure"] == "figures/robustness/robust2/" + yaw.plot.path.name


def test_two_sweeps_of_one_name_draw_into_folders_of_their_own(tmp_path: Path) -> None:
    a = results(tmp_path / "a", sweep_rows())
    b = results(tmp_path / "b", sweep_rows())
    first, second = robustness([a, b], tmp_path / "out")
    assert first.maps[0].plot.path.parent != second.maps[0].plot.path.parent
    assert first.lines() == second.lines()


def _without_2a(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{**r, "status": "failed"} if r["mode"] == "2A" else r for r in rows]


BAD: list[tuple[str, Any, Any, str]] = [
    ("no sweep.json", None, REPORT, "no sweep results here"),
    ("no report", sweep_rows(), None, "its spec sweeps/x.yaml declares no maps; add a report: block"),
    ("nothing finished", [{**r, "status": "failed"} for r in sweep_rows()], REPORT,
     "no finished point with status ok in "),
    ("empty table", [], REPORT, "no finished point with status ok in "),
    ("missing column", sweep_rows(), [{**REPORT[0], "metric": "window.alpha_mean"}],
     "report[0] (yaw-rate error ratio): "),
    ("mode never ok", _without_2a(sweep_rows()), REPORT, "ratio 1/2A: no ok point in mode 2A; modes here: 1"),
    ("bad report in sweep.json", sweep_rows(), [{**REPORT[0], "claims": ["about 5"]}],
     "sweep.json: report[0]: claims[0]: 'about 5': give a threshold"),
]  # fmt: skip


@pytest.mark.parametrize(("case", "rows", "report", "message"), BAD, ids=[c[0] for c in BAD])
def test_a_folder_that_cannot_give_its_maps_is_one_line(
    tmp_path: Path, case: str, rows: list[dict[str, Any]] | None, report: Any, message: str
) -> None:
    folder = tmp_path / "sweep"
    if rows is not None:
        results(folder, rows, report)
    with pytest.raises((RobustnessError, spec.SpecError)) as err:
        sweep_maps(folder, tmp_path / "out")
    text = str(err.value)
    assert "\n" not in text and text.startswith(f"--sweep {folder}: ") and message in text
    if case == "missing column":
        assert f"{folder / 'results.parquet'} has no column 'window.alpha_mean' in its ok points" in text
