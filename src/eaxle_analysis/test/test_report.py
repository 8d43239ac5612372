"""Figures, report, metrics.json and the paper comparison of a full set of synthetic runs."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

from eaxle_analysis.analyze import Analysis, analyze
from eaxle_analysis.paper import PAPER, case_of
from eaxle_analysis.runinfo import ScenarioInfo

from .conftest import S1_MODE1, S1_MODE2B, S2_MODE1, S2_MODE2A, Runs
from .synthetic import I_W, LAMBDA, T_0

#: every number of the abstract and §5, and the structural ones
PAPER_TEXTS = ("241.72", "695.57", "1.004", "2.890", "0.43", "0.19", "2.93", "0.08", "6.75", "0.20", "1.41",
               "1.83", "3.86", "1.59", "2.70", "1.70", "11.46")  # fmt: skip


@pytest.fixture(scope="module")
def analysis(runs: Runs, tmp_path_factory: pytest.TempPathFactory) -> Analysis:
    paths = [runs.s1_mode1, runs.s1_mode2b, runs.s2_mode1, runs.s2_mode2a]
    return analyze(paths, tmp_path_factory.mktemp("report"))


def not_blank(path: Path) -> bool:
    img = imread(path)
    return bool(img.shape[0] > 100 and img.shape[1] > 100 and np.std(img[..., :3]) > 0.05)


def test_every_figure_is_drawn_and_not_blank(analysis: Analysis) -> None:
    names = {key: sorted(p.path.name.removeprefix(key + "_") for p in plots) for key, plots in analysis.plots.items()}
    assert names == {
        "scenario1_split_mu": ["clutch_temperatures.png", "clutches.png", "fig07_trajectory.png", "fig10_escape.png",
                               "fig11_motors.png"],
        "scenario2_80kmh_5deg": ["clutch_temperatures.png", "clutches.png", "fig07_trajectory.png", "fig12_inputs.png",
                                 "fig13_yaw_rate.png", "fig16_wheel_torques.png", "fig21_motors.png"],
    }  # fmt: skip
    for plots in analysis.plots.values():
        for p in plots:
            assert not_blank(p.path), p.path


def test_report_lists_every_paper_number_and_embeds_the_figures(analysis: Analysis) -> None:
    text = analysis.report_path.read_text(encoding="utf-8")
    printed = {n.text: n for n in PAPER}
    for number in PAPER_TEXTS:
        n = printed[number]
        cell = f"{number} {n.unit}" if n.unit != "1" else number
        assert f'<td class="n">{cell}</td>' in text, number  # in the table's paper column
    n_plots = sum(len(p) for p in analysis.plots.values()) + len(analysis.torsional_plots)
    assert text.count('src="data:image/png;base64,') == n_plots
    assert 'src="http' not in text and "<link" not in text  # self-contained
    for label in ("s1_mode1", "s1_mode2b", "s2_mode1", "s2_mode2a"):
        assert label in text
    assert "yaw demand beyond Mode 1" in text  # the mode timeline with its reasons


def test_the_report_holds_the_torsional_section(analysis: Analysis) -> None:
    """Modal table per configuration, Bode, Campbell, both stick-slip maps with the 2A run on them."""
    text = analysis.report_path.read_text(encoding="utf-8")
    assert "Torsional modes and the Mode 2A stick-slip boundary" in text
    for title in ("Mode 1, both clutches open", "Mode 2A, C1 slipping", "Mode 2B, C1 locked", "Mode 3, both"):
        assert f"<h3>{title}" in text and title in analysis.torsional
    names = sorted(str(p.path.relative_to(p.path.parents[1])) for p in analysis.torsional_plots)
    configs = ("2A_C1", "2B_C1", "3", "open")
    assert names == sorted(
        [*(f"modal/bode_{c}.png" for c in configs), "modal/campbell.png", "c1/stickslip.png", "c2/stickslip.png"]
    )  # fmt: skip
    for p in analysis.torsional_plots:
        assert not_blank(p.path), p.path
    for clutch in ("C1", "C2"):  # every run is on both maps (the synthetic ones carry no clutch force)
        assert f"Stick-slip boundary of {clutch} in Mode 2A" in analysis.torsional
    assert analysis.torsional.count("run s2_mode2a:") == 2


def test_paper_table_takes_ours_from_the_matching_runs(analysis: Analysis) -> None:
    assert analysis.ok, analysis.errors
    rows = {r.number.key: r for r in analysis.comparison}
    assert {n.key for n in PAPER} == set(rows)
    expect = {
        "s1_peak_m1": (S1_MODE1["peak"], "s1_mode1"),
        "s1_peak_2b": (S1_MODE2B["peak"], "s1_mode2b"),
        "s1_ratio_2b": (S1_MODE2B["peak"] / T_0, "s1_mode2b"),
        "s1_te_m1": (1.5 / S1_MODE1["accel"], "s1_mode1"),
        "s1_te_2b": (1.5 / S1_MODE2B["accel"], "s1_mode2b"),
        "s2_80_err_m1": (S2_MODE1["error_deg"], "s2_mode1"),
        "s2_80_err_2a": (S2_MODE2A["error_deg"], "s2_mode2a"),
        "s2_80_gain": (141.0 / 100.0, "s2_mode2a"),
    }
    for key, (ours, source) in expect.items():
        assert rows[key].ours == pytest.approx(ours, rel=1e-9) and rows[key].source == source, key
        assert rows[key].ratio == pytest.approx(ours / rows[key].number.value, rel=1e-9)  # type: ignore[operator]
    for key in ("s2_70_err_m1", "s2_70_err_2a", "s2_70_gain", "s2_60_gain"):
        assert rows[key].ours is None and rows[key].source.startswith("no Mode")
    # structure from eaxle_model: Table 3 in closed form (eqs. 27, 29, 35, 40)
    for key, value in (("lambda", LAMBDA), ("i_w", I_W), ("G_tv", (LAMBDA + 1) / (LAMBDA - 1)),
                       ("A_con", 1 + 1 / LAMBDA), ("A_uni", 1 + LAMBDA), ("T0", T_0)):  # fmt: skip
        assert rows[key].ours == pytest.approx(value, rel=1e-12), key


def test_metrics_json_is_strict_and_complete(analysis: Analysis) -> None:
    doc = json.loads(analysis.metrics_path.read_text(), parse_constant=lambda c: pytest.fail(f"non-JSON {c}"))
    assert doc["format"] == "eaxle-analysis/1" and doc["errors"] == []
    runs = {r["label"]: r for r in doc["runs"]}
    assert runs["s1_mode2b"]["metrics"]["escape"]["peak_high_mu_torque"] == pytest.approx(695.57)
    assert runs["s1_mode2b"]["role"] == "2B" and runs["s1_mode2b"]["paper_case"] == "I"
    assert runs["s2_mode2a"]["metrics"]["window"]["delta_tw_gain"] == pytest.approx(1.41)
    assert runs["s2_mode2a"]["paper_case"] == "II-80"
    assert runs["s2_mode2a"]["timeline"][1]["reason"] == "yaw demand beyond Mode 1"
    assert len(doc["comparison"]) == len(PAPER)
    gains = [c for c in doc["comparison"] if c["key"] == "s2_70_gain"]
    assert gains[0]["ours"] is None and gains[0]["paper"] == 1.83


def test_summary_table(analysis: Analysis) -> None:
    lines = analysis.summary.splitlines()
    assert any(line.startswith("s1_mode2b") and "695.6" in line and "2B" in line for line in lines)
    assert any(line.startswith("II-80") and "2.93 deg/s" in line and "s2_mode1" in line for line in lines)


@pytest.mark.parametrize(
    ("speed_kmh", "steer_deg", "ratio", "case"),
    [(80.0, 5.0, 1.0, "II-80"), (70.0, 7.5, 1.0, "II-70"), (60.0, 10.0, 1.0, "II-60"),
     (80.0, 5.0, 15.0, "II-80"),  # the amplitude read as a steering-wheel angle
     (80.0, 5.0 * 15.0, 15.0, "II-80"),  # or the road-wheel angle after the ratio
     (100.0, 5.0, 1.0, None), (80.0, 3.0, 1.0, None)],
)  # fmt: skip
def test_cases_match_by_speed_and_step(speed_kmh: float, steer_deg: float, ratio: float, case: str | None) -> None:
    scen = ScenarioInfo(
        escape_speed=0.0, eval_start=24.0, eval_end=28.0, driver="speed_pi", target_speed=speed_kmh / 3.6,
        steer_amplitude=math.radians(steer_deg), steer_ratio=ratio, from_bag=True,
    )  # fmt: skip
    found = case_of(scen)
    assert (found.key if found else None) == case
    assert case_of(ScenarioInfo(escape_speed=1.5, from_bag=True)) is not None
