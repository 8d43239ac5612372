"""The torsional analysis of a design, as tables and figures: what ``eaxle modal`` prints and the report shows.

Per clutch configuration the linearized driveline's modes (:func:`analyse`, :func:`format_result`),
Bode plots, mode shapes and the Campbell diagram (:func:`plot_results`); the Mode 2A stick-slip
boundary with recorded runs' 2A points on it (:func:`stickslip`, :func:`format_stickslip`,
:func:`plot_stickslip`). The analysis itself is ``eaxle_plant.linearize``, ``eaxle_plant.modal``
and ``eaxle_plant.stickslip``; the drawing is :mod:`eaxle_analysis.modal_figures`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from eaxle_analysis import modal_figures as mf
from eaxle_analysis.bagread import BagError, read_bag
from eaxle_model.axle import AxleParams
from eaxle_plant.linearize import LinearModel, OperatingPoint, friction_slope, linearize
from eaxle_plant.modal import NaturalMode, campbell, frequency_response, natural_modes
from eaxle_plant.simparams import SimParams
from eaxle_plant.stickslip import StickSlipBoundary, boundary_table, critical_slope, stickslip_map, straight_speed
from eaxle_runtime import interface

AXLE_STATE, VEHICLE_STATE = interface.AXLE_STATE.name, interface.VEHICLE_STATE.name
DEFAULT_FORCE = 1000.0  # N, the 2A clutch's normal force of the modal tables
TITLES = {
    "open": "Mode 1, both clutches open",
    "2A": "Mode 2A, {c} slipping",
    "2B": "Mode 2B, {c} locked",
    "3": "Mode 3, both clutches locked (at standstill)",
}
CAMPBELL_SPEEDS = np.geomspace(0.5, 40.0, 28)
BODE_FREQS = np.geomspace(0.5, 300.0, 400)


@dataclasses.dataclass(frozen=True)
class ConfigResult:
    """One configuration's linear model, modes and, in 2A, its place relative to the stick-slip boundary."""

    config: str
    model: LinearModel
    modes: list[NaturalMode]
    slope: float | None = None  # c_f at the point (2A)
    critical: float | None = None  # c_crit at the point (2A)
    critical_frequency: float | None = None


def analyse(axle: AxleParams, sim: SimParams, config: str, op: OperatingPoint) -> ConfigResult:
    """Linearize ``op`` in ``config`` (a parse_config name) and find its modes."""
    model = linearize(axle, sim, op, config)
    modes = natural_modes(model, axle, sim)
    if not config.startswith("2A"):
        return ConfigResult(config, model, modes)
    k = 2 if config.endswith("C2") else 1
    opened = linearize(axle, sim, op, config, slip_slope=(0.0, 0.0))
    crit = critical_slope(opened, k)
    slope = friction_slope(axle, op.normal_force[k - 1], op.clutch_slip[k - 1])
    return ConfigResult(config, model, modes, slope, crit.slope, crit.frequency)


# ---- output -------------------------------------------------------------------------------------
def config_title(config: str) -> str:
    name, _, clutch = config.partition(":")
    return TITLES[name].format(c=clutch or "C1")


def describe_point(op: OperatingPoint) -> str:
    """One line on the operating point."""
    mu = "/".join(f"{m:g}" for m in op.mu)
    return (
        f"v_x {op.vx:.2f} m/s ({3.6 * op.vx:.1f} km/h), yaw rate {op.yaw_rate:.3f} rad/s, μ fl/fr/rl/rr {mu}, "
        f"T_m {op.motor_torque[0]:.1f}/{op.motor_torque[1]:.1f} N·m, "
        f"κ' rl/rr {op.slip_ratio[2]:.3f}/{op.slip_ratio[3]:.3f}"
    )


def format_result(r: ConfigResult) -> str:
    """The modal table of one configuration."""
    lines = [
        f"{config_title(r.config)} ({len(r.model.states)} states)",
        f"  {'f_d Hz':>8} {'f_n Hz':>8} {'ζ':>6} {'σ 1/s':>9}  inertias (share of the kinetic energy)",
    ]
    for m in r.modes:
        f_d = f"{m.frequency:8.2f}" if m.oscillatory else f"{'real':>8}"
        lines.append(f"  {f_d} {m.natural_frequency:8.2f} {m.damping_ratio:6.3f} {m.decay_rate:9.2f}  {m.label}")
    if r.slope is not None and r.critical is not None:
        k = 2 if r.config.endswith("C2") else 1
        op = r.model.op
        ratio = r.slope / r.critical if math.isfinite(r.critical) else 0.0
        verdict = "UNSTABLE (stick-slip)" if ratio >= 1.0 else "stable"
        lines.append(
            f"  C{k} slips at Δω = {op.clutch_slip[k - 1]:.2f} rad/s under F_N = {op.normal_force[k - 1]:.0f} N: "
            f"Stribeck slope c_f = {r.slope:.4f} N·m·s/rad"
        )
        lines.append(
            f"  stick-slip: c_crit = {r.critical:.4f} N·m·s/rad at {r.critical_frequency:.1f} Hz; "
            f"c_f/c_crit = {ratio:.3f} → {verdict}"
        )
    return "\n".join(lines)


def result_json(r: ConfigResult) -> dict[str, Any]:
    """One configuration as plain values."""
    out: dict[str, Any] = {"states": list(r.model.states), "modes": [m.as_dict() for m in r.modes]}
    if r.slope is not None:
        out["stickslip"] = {"slope": r.slope, "critical_slope": r.critical, "frequency_hz": r.critical_frequency}
    return out


# ---- figures ------------------------------------------------------------------------------------
def plot_results(
    axle: AxleParams,
    sim: SimParams,
    results: Sequence[ConfigResult],
    out: Path,
    normal_force: float = DEFAULT_FORCE,
    shapes: bool = True,
) -> list[Path]:
    """Bode plots and (``shapes``) mode shapes per configuration, the Campbell diagram over speed (2A at
    ``normal_force``)."""
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for r in results:
        tag = r.config.replace(":", "_")
        k = 2 if r.config.endswith("C2") else 1
        outs = ("shaft_torque_left", "shaft_torque_right", f"clutch_slip_speed_c{k}")
        fr = frequency_response(r.model, BODE_FREQS, ("t_m_left", "t_m_right"), outs)
        names = {"shaft_torque_left": "T_sL", "shaft_torque_right": "T_sR", f"clutch_slip_speed_c{k}": f"Δω_C{k}"}
        resp = {(names[o], i.replace("t_m_", "T_m ")): fr.of(o, i) for o in outs for i in fr.inputs}
        units = {"T_sL": "N·m/N·m", "T_sR": "N·m/N·m", f"Δω_C{k}": "rad/s/N·m"}
        written.append(
            mf.figure_bode(BODE_FREQS, resp, units, f"Bode: {config_title(r.config)}", out / f"bode_{tag}.png")
        )
        bars = [
            mf.ModeBars(f"{m.frequency:.1f} Hz, ζ {m.damping_ratio:.2f}", m.energy)
            for m in r.modes
            if m.oscillatory and m.frequency < 100.0
        ]
        if bars and shapes:
            written.append(
                mf.figure_mode_shapes(bars, f"Mode shapes: {config_title(r.config)}", out / f"modes_{tag}.png")
            )
    series = []
    for r in results:
        name = r.config.partition(":")[0]
        if name == "3":
            continue  # Mode 3 holds the axle: a parked car, no speed
        c = campbell(axle, sim, r.config, CAMPBELL_SPEEDS, normal_force=normal_force)
        pts = [(v, m.frequency, m.damping_ratio) for v, ms in zip(c.speeds, c.modes, strict=True) for m in ms]
        arr = np.array(pts) if pts else np.zeros((0, 3))
        series.append(mf.CampbellSeries(config_title(r.config), arr[:, 0], arr[:, 1], arr[:, 2]))
    if series:
        written.append(mf.figure_campbell(series, out / "campbell.png"))
    return written


# ---- stick-slip ---------------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class RunOverlay:
    """A recorded run's 2A samples of the mapped clutch."""

    label: str
    slip: np.ndarray[Any, np.dtype[np.float64]]
    normal_force: np.ndarray[Any, np.dtype[np.float64]]
    speed: np.ndarray[Any, np.dtype[np.float64]]
    inside: int  # samples inside the predicted unstable region

    @property
    def count(self) -> int:
        return int(self.slip.size)


def read_overlay(path: Path, clutch: int, table: StickSlipBoundary, open_force: float) -> RunOverlay:
    """The 2A samples of ``clutch`` in a recorded run (AxleState.mode = MODE_2A, F_N ≥ the open force).

    Raises :class:`~eaxle_analysis.bagread.BagError` for a bag that cannot be read or is not a plant run.
    """
    fields = {
        AXLE_STATE: ["mode", f"clutch_normal_force_c{clutch}", f"clutch_slip_speed_c{clutch}"],
        VEHICLE_STATE: ["vx"],
    }
    bag = read_bag(path, fields)
    if AXLE_STATE not in bag.tables or bag.missing_fields.get(AXLE_STATE):
        raise BagError(f"{path}: no {AXLE_STATE} with the clutch fields; not a run of the eaxle plant")
    axle_t = bag.tables[AXLE_STATE]
    mode_2a = int(bag.constants.get(interface.MODE.typename, {}).get("MODE_2A", 2))
    f_n = np.asarray(axle_t[f"clutch_normal_force_c{clutch}"], dtype=np.float64)
    pick = (np.asarray(axle_t["mode"]) == mode_2a) & (f_n >= open_force)
    slip = np.abs(np.asarray(axle_t[f"clutch_slip_speed_c{clutch}"], dtype=np.float64))[pick]
    if VEHICLE_STATE in bag.tables and len(bag.tables[VEHICLE_STATE]):
        vt = bag.tables[VEHICLE_STATE]
        idx = np.clip(np.searchsorted(vt.t, axle_t.t[pick]), 0, len(vt) - 1)
        speed = np.abs(np.asarray(vt["vx"], dtype=np.float64))[idx]
    else:
        speed = np.full(slip.size, np.nan)
    inside = sum(
        table.unstable(float(f), float(w), float(v))
        for f, w, v in zip(f_n[pick], slip, speed, strict=True)
        if math.isfinite(v)
    )
    return RunOverlay(path.name or str(path), slip, f_n[pick], speed, int(inside))


@dataclasses.dataclass(frozen=True)
class StickSlipResult:
    """The boundary table, the map and the recorded runs on it."""

    clutch: int
    table: StickSlipBoundary
    slips: np.ndarray[Any, np.dtype[np.float64]]
    forces: np.ndarray[Any, np.dtype[np.float64]]
    bands: list[tuple[float, tuple[float, float] | None]]  # per F_N, at the low-speed c_crit
    runs: list[RunOverlay]
    speed: float | None


def stickslip(
    axle: AxleParams, sim: SimParams, clutch: int = 1, speed: float | None = None, runs: Sequence[Path] = ()
) -> StickSlipResult:
    """Tabulate c_crit of ``clutch`` over speed, the slip band per force (at ``speed``, default 0.5 m/s)
    and the 2A points of the recorded ``runs``."""
    k = clutch
    table = boundary_table(axle, sim, k)
    f_max = axle.clutch.normal_force_max
    forces = np.linspace(50.0, f_max, 50)
    bands = []
    for f in (250.0, 500.0, 1000.0, 2000.0, 3000.0, 4000.0, 6000.0, f_max):
        v = speed if speed is not None else 0.5
        bands.append((f, table.slip_band(f, v)))
    edges = [b[1] for _, b in bands if b is not None]
    overlays = [read_overlay(p, k, table, sim.driveline.clutch_open_force) for p in runs]
    w_max = max([1.5 * max(edges) if edges else 15.0, *(1.2 * float(r.slip.max()) for r in overlays if r.count)])
    return StickSlipResult(k, table, np.geomspace(0.05, w_max, 80), forces, bands, overlays, speed)


def format_stickslip(axle: AxleParams, sim: SimParams, s: StickSlipResult) -> str:
    """The boundary in words and numbers."""
    c = axle.clutch
    lines = [
        f"Stick-slip boundary of C{s.clutch} in Mode 2A (eq. 46: μ_s {c.mu_static:g} → μ_k {c.mu_kinetic:g} over "
        f"ω_s {c.stribeck_speed:g} rad/s, δ {c.stribeck_exponent:g}; K_c {c.torque_coefficient:g} m)",
        "  critical slope c_crit over straight-running speed (the negative damping the drive line tolerates):",
    ]
    t = s.table
    for v in (0.5, 1.0, 2.0, 5.0, 10.0, 22.2, 40.0):
        i = int(np.argmin(np.abs(t.speeds - v)))
        lines.append(
            f"    {3.6 * v:6.1f} km/h  c_crit = {t.critical_slope(v):7.3f} N·m·s/rad  ({t.frequency[i]:.1f} Hz)"
        )
    where = f"at {s.speed:g} m/s" if s.speed is not None else "running slowly (0.5 m/s)"
    lines.append(f"  unstable slip band |Δω_c| by normal force, {where}:")
    for f, band in s.bands:
        text = f"{band[0]:.2f} – {band[1]:.2f} rad/s" if band else "none"
        lines.append(f"    F_N {f:6.0f} N: {text}")
    edges = [b[1] for _, b in s.bands if b is not None]
    if edges:
        per = straight_speed(axle, sim, 1.0)
        lines.append(
            f"  no slip above {max(edges):.2f} rad/s is unstable at any F_N ≤ {c.normal_force_max:g} N: running "
            f"straight, 2A slips that slowly below {per * max(edges):.2f} m/s ({3.6 * per * max(edges):.1f} km/h)"
        )
    else:
        lines.append("  the friction law has no slope the drive line cannot damp: 2A is stable at every point")
    for r in s.runs:
        if r.count:
            lines.append(
                f"  run {r.label}: {r.count} samples in 2A, |Δω| {r.slip.min():.1f}–{r.slip.max():.1f} rad/s, "
                f"F_N {r.normal_force.min():.0f}–{r.normal_force.max():.0f} N; {r.inside} inside the unstable region"
            )
        else:
            lines.append(f"  run {r.label}: no 2A samples of C{s.clutch}")
    return "\n".join(lines)


def plot_stickslip(
    axle: AxleParams, sim: SimParams, s: StickSlipResult, out: Path, edges: Sequence[tuple[float, float]] = ()
) -> Path:
    """The map with the closed-form boundary, the eigenvalue growth and the runs."""
    m = stickslip_map(axle, sim, s.slips, s.forces, s.clutch, s.speed)
    runs = [mf.RunPoints(r.label, r.slip, r.normal_force) for r in s.runs if r.count]
    where = f"at {s.speed:g} m/s" if s.speed is not None else "straight running"
    return mf.figure_stickslip(
        m.slips,
        m.normal_forces,
        m.growth,
        m.boundary,
        m.capacity,
        out / "stickslip.png",
        runs,
        edges,
        title=f"Mode 2A stick-slip boundary of C{s.clutch}, {where}",
    )
