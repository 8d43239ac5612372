"""``eaxle modal`` end to end: tables, JSON, figures, recorded operating points, the stick-slip map, errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

from eaxle_bringup.cli import main, parser


def not_blank(path: Path) -> bool:
    img = imread(path)
    return bool(img.shape[0] > 100 and img.shape[1] > 100 and np.std(img[..., :3]) > 0.05)


@pytest.fixture(scope="module")
def run_2a(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Scenario II at 80 km/h forced into 2A on C1, its steering step moved to 0.1 s and cut at 2 s
    (the closed loop recorded as eaxle run records it; C1 slips from ≈ 1.15 s on)."""
    bag = tmp_path_factory.mktemp("runs") / "s2_2a"
    args = ["run", "scenario2_80kmh_5deg", "--mode", "2A", "--clutch", "C1", "--duration", "2.0",
            "--set", "sim.scenario.steer_start=0.1", "--record", str(bag)]  # fmt: skip
    main(args)  # exit 1: the cut run has no evaluation window for its metrics; the bag is whole
    assert (bag / "metadata.yaml").exists()
    return bag


def test_json_modes_of_mode_1(capsys: pytest.CaptureFixture[str]) -> None:
    """Mode 1 at 10 m/s: the motors swing on their half-shafts near 47 Hz, ζ ≈ 0.47 (plant README: ζ ≈ 0.5)."""
    assert main(["modal", "--config", "open", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc["configs"]) == {"open"}
    modes = doc["configs"]["open"]["modes"]
    motor = [m for m in modes if m["energy"]["motor L"] + m["energy"]["motor R"] > 0.5 and m["frequency_hz"] > 0]
    assert len(motor) == 2
    for m in motor:
        assert 44.0 < m["frequency_hz"] < 50.0 and 0.4 < m["damping_ratio"] < 0.55
        assert sum(m["energy"].values()) == pytest.approx(1.0)
    assert doc["operating_points"]["open"]["vx"] == pytest.approx(10.0)


def test_tables_of_every_configuration(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["modal", "--speed", "20"]) == 0
    out = capsys.readouterr().out
    for title in ("Mode 1, both clutches open", "Mode 2A, C1 slipping", "Mode 2B, C1 locked", "Mode 3, both clutches"):
        assert title in out
    assert "straight running at 20 m/s (72.0 km/h)" in out
    assert "→ stable" in out  # 2A at 20 m/s slips ≈ 113 rad/s: no Stribeck slope


def test_2a_near_stick_is_flagged(capsys: pytest.CaptureFixture[str]) -> None:
    """At 3 rad/s slip under 1 kN the Stribeck slope exceeds the critical one: stick-slip."""
    assert main(["modal", "--config", "2A", "--speed", "0.5", "--slip", "-3", "--normal-force", "1000"]) == 0
    out = capsys.readouterr().out
    assert "UNSTABLE (stick-slip)" in out
    assert "C1 slips at Δω = -3.00 rad/s under F_N = 1000 N" in out


def test_c2_and_torques(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["modal", "--config", "2A", "--clutch", "C2", "--torque", "6,4", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc["configs"]) == {"2A:C2"}
    assert doc["operating_points"]["2A:C2"]["motor_torque"] == [6.0, 4.0]


def test_plots(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["modal", "--config", "open", "--config", "2B", "--plot", str(tmp_path)]) == 0
    names = {p.name for p in tmp_path.iterdir()}
    assert names == {"bode_open.png", "modes_open.png", "bode_2B_C1.png", "modes_2B_C1.png", "campbell.png"}
    assert all(not_blank(tmp_path / n) for n in names)
    assert "Figures:" in capsys.readouterr().out


def test_recorded_operating_point(run_2a: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The state of a recorded run: its own parameters, its own clutch configuration."""
    assert main(["modal", "--run", str(run_2a), "--at", "1.8", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert list(doc["configs"]) == ["2A:C1"]
    op = doc["operating_points"]["2A:C1"]
    assert op["vx"] == pytest.approx(22.2, abs=0.3)
    assert op["mu"] == [1.6, 1.6, 1.6, 1.6]
    ss = doc["configs"]["2A:C1"]["stickslip"]
    assert ss["slope"] / ss["critical_slope"] < 1e-3  # ≈ 125 rad/s of slip: far from the Stribeck hump


def test_stickslip_map_with_runs(run_2a: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = ["modal", "--config", "2A", "--stickslip", "--runs", str(run_2a), "--plot", str(tmp_path), "--json"]
    assert main(args) == 0
    doc = json.loads(capsys.readouterr().out)
    ss = doc["stickslip"]
    assert ss["clutch"] == "C1"
    assert all(c < 0.0 for c in ss["critical_slope"])
    bands = {b["normal_force"]: b["slip"] for b in ss["bands"]}
    assert bands[1000.0][1] == pytest.approx(5.0, rel=0.03)  # the upper edge at 1 kN (≈ 5.0 rad/s)
    assert bands[8000.0] is None  # the torque sits on T_c,max(slip): no slope
    (run,) = ss["runs"]
    assert run["label"] == "s2_2a" and run["samples"] > 100 and run["inside"] == 0
    assert not_blank(tmp_path / "stickslip.png")


def test_verify(capsys: pytest.CaptureFixture[str]) -> None:
    """The time-domain checks pass at 4 substeps (the plant's own step error is ≈ 3 % on the wheel mode's decay)."""
    assert main(["modal", "--config", "open", "--verify", "--set", "sim.substeps=4", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [v["name"] for v in doc["verify"]] == ["Mode 1 motor-torque step", "Scenario I 2B launch (small signal)"]
    for v in doc["verify"]:
        assert v["plant"]["frequency"] == pytest.approx(v["linear_frequency_hz"], rel=0.05)
        assert v["plant"]["decay_rate"] == pytest.approx(v["linear_decay"], rel=0.05)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--at", "1.0"], "--at needs --run BAG"),
        (["--runs", "x"], "--runs overlays runs on the stick-slip map: add --stickslip"),
        (["--torque", "10"], "--torque '10': give two motor torques TL,TR"),
        (["--set", "allocator.kp=1.0"], "eaxle modal reads the plant's (sim.*) and the axle's (axle.*) parameters"),
        (["--scenario", "nowhere"], "unknown scenario 'nowhere'"),
        (["--set", "axle.clutch.mu_static=5.0"], "mu_static"),
        (["--teeth", "30,111,87"], "give seven tooth numbers"),
        (["--config", "open", "--torque", "21,21", "--scenario", "scenario1_split_mu"], "would spin, not roll"),
    ],
)
def test_bad_input_is_one_line(args: list[str], message: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["modal", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("eaxle modal: error:") and message in err and "\n" not in err


def test_bad_runs(run_2a: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["modal", "--run", str(run_2a), "--at", "99"]) == 2
    err = capsys.readouterr().err
    assert "--at 99: " in err and "runs from t = 0.001 to 2.000 s" in err
    assert main(["modal", "--run", str(run_2a)]) == 2
    assert "--run needs --at T" in capsys.readouterr().err
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["modal", "--run", str(empty), "--at", "0.1"]) == 2
    assert "eaxle modal: error:" in capsys.readouterr().err


def test_help_explains(capsys: pytest.CaptureFixture[str]) -> None:
    assert "modal" in parser().format_help()
    assert main(["modal", "--help"]) == 0
    text = capsys.readouterr().out
    for option in ("--stickslip", "--runs", "--run", "--at", "--verify", "--plot", "--speed", "--slip", "--config"):
        assert option in text
    assert "src/eaxle_plant/README.md" in text
