"""``eaxle modal``: torsional modes, frequency responses, Campbell diagram and the 2A stick-slip boundary."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from eaxle_analysis import modal_figures as mf
from eaxle_analysis.bagread import BagError, read_bag
from eaxle_analysis.runinfo import run_info
from eaxle_bringup import paramcheck, scenarios
from eaxle_bringup.design_cmd import teeth_values
from eaxle_bringup.errors import UserError
from eaxle_model.axle import AxleParams
from eaxle_params import argtypes, paramfile
from eaxle_params.schema import ParameterError
from eaxle_plant import modalcheck, simparams
from eaxle_plant.linearize import (
    CONFIGS,
    LinearizationError,
    LinearModel,
    OperatingPoint,
    config_of,
    friction_slope,
    linearize,
    rolling_point,
)
from eaxle_plant.modal import NaturalMode, campbell, frequency_response, natural_modes
from eaxle_plant.simparams import SimParams
from eaxle_plant.stickslip import StickSlipBoundary, boundary_table, critical_slope, stickslip_map, straight_speed
from eaxle_runtime import interface

AXLE_STATE, VEHICLE_STATE = interface.AXLE_STATE.name, interface.VEHICLE_STATE.name
#: AxleState and VehicleState fields an operating point is read from (OperatingPoint.from_outputs)
_WHEEL_FIELDS = ("wheel_speed", "slip_ratio", "slip_angle", "normal_load", "mu")
OP_FIELDS = {
    AXLE_STATE: [
        "mode",
        "motor_speed_left",
        "motor_speed_right",
        "motor_torque_left",
        "motor_torque_right",
        "clutch_normal_force_c1",
        "clutch_normal_force_c2",
        "clutch_slip_speed_c1",
        "clutch_slip_speed_c2",
        "clutch_locked_c1",
        "clutch_locked_c2",
    ],
    VEHICLE_STATE: [
        "vx",
        "vy",
        "yaw_rate",
        "steer_angle",
        *(f"{q}_{w}" for q in _WHEEL_FIELDS for w in ("fl", "fr", "rl", "rr")),
    ],
}
DEFAULT_SPEED = 10.0  # m/s
DEFAULT_FORCE = 1000.0  # N
TITLES = {
    "open": "Mode 1, both clutches open",
    "2A": "Mode 2A, {c} slipping",
    "2B": "Mode 2B, {c} locked",
    "3": "Mode 3, both clutches locked (at standstill)",
}
CAMPBELL_SPEEDS = np.geomspace(0.5, 40.0, 28)
BODE_FREQS = np.geomspace(0.5, 300.0, 400)
MODAL_TOLERANCE, EDGE_TOLERANCE = 0.05, 0.10


def add_parser(sub: Any) -> None:
    """Register ``modal``."""
    p = sub.add_parser(
        "modal",
        help="torsional modes, Bode and Campbell plots, the Mode 2A stick-slip boundary",
        description=(
            "Linearize the plant (motors, planetary units, half-shafts, clutches, wheels on their tires' slip "
            "stiffness, the vehicle's mass and yaw inertia) at an operating point and print, per clutch "
            "configuration, the natural frequencies, damping ratios and mode shapes (each inertia's share of "
            "the mode's kinetic energy). --plot adds Bode plots (motor torques to half-shaft torques and clutch "
            "slip speed), mode shapes and a Campbell diagram over speed; --stickslip maps where the Stribeck "
            "slope of a slipping clutch destabilizes Mode 2A over (slip speed, normal force); --verify checks "
            "the linear results against time-domain runs of the plant. The operating point is straight "
            "running at --speed, or the state of a recorded run (--run BAG --at T). Equations and method: "
            "src/eaxle_plant/README.md."
        ),
    )
    p.add_argument("--teeth", metavar="zS,zRd,zRo,zPd,zPo,zp,zf", help="tooth set (Table 3 order)")
    p.add_argument("--scenario", help="a shipped scenario or a scenario YAML for μ, grade (default: sim.yaml's)")
    p.add_argument("--params", metavar="FILE", type=Path, action="append", default=[], help="as for eaxle run")
    p.add_argument("--set", metavar="NODE.PARAM=VALUE", action="append", default=[], dest="overrides",
                   help="a plant (sim.*) or axle (axle.*) parameter, e.g. --set axle.clutch.mu_static=0.2")  # fmt: skip
    p.add_argument(
        "--config",
        action="append",
        choices=CONFIGS,
        help="clutch configuration to analyse (repeatable; default all four, or the run's own)",
    )
    p.add_argument("--clutch", choices=("C1", "C2"), default="C1", help="the clutch of 2A and 2B (default C1)")
    p.add_argument(
        "--speed",
        type=argtypes.non_negative,
        metavar="V",
        help=f"straight-running speed, m/s, ≥ 0 (default {DEFAULT_SPEED:g})",
    )
    p.add_argument(
        "--slip",
        type=argtypes.finite,
        metavar="W",
        help="2A: clutch slip speed Δω_c for the friction slope, rad/s (default: straight running's)",
    )
    p.add_argument(
        "--normal-force",
        type=argtypes.non_negative,
        metavar="F",
        default=DEFAULT_FORCE,
        help=f"2A: the clutch's normal force F_N, N, ≥ 0 (default {DEFAULT_FORCE:g})",
    )
    p.add_argument(
        "--torque", metavar="TL,TR", help="motor torques, N·m (default: equal wheel torques holding the speed)"
    )
    p.add_argument("--run", metavar="BAG", type=Path, help="take the operating point from a recorded run")
    p.add_argument(
        "--at", type=argtypes.finite, metavar="T", help="with --run: the run time of the operating point, s"
    )
    p.add_argument("--stickslip", action="store_true", help="map the Mode 2A stick-slip boundary of --clutch")
    p.add_argument(
        "--runs",
        metavar="BAG",
        type=Path,
        nargs="+",
        default=[],
        help="with --stickslip: overlay the 2A operating points of these recorded runs",
    )
    p.add_argument(
        "--verify",
        action="store_true",
        help="check against the plant in the time domain (Mode 1 step at 10 m/s, Scenario I 2B launch; with "
        "--stickslip the bisected boundary); exit 1 if outside 5 %% (modes) or 10 %% (edge)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the tables")
    p.add_argument("--plot", metavar="DIR", type=Path, help="write the figures (PNG) into DIR")
    p.set_defaults(handler=run)


# ---- parameters and operating points ------------------------------------------------------------
def _overrides(items: Sequence[str], teeth: str | None) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for item in items:
        node, name, value = paramfile.parse_override(item)
        if node == "axle":
            out[f"axle.{name}"] = value
        elif node == "sim":
            out[name] = value
        else:
            raise ParameterError(
                f"--set {item!r}: eaxle modal reads the plant's (sim.*) and the axle's (axle.*) parameters"
            )
    out.update(teeth_values(teeth, prefix="axle."))
    return out


def load_params(args: argparse.Namespace) -> tuple[AxleParams, SimParams]:
    """(axle, sim) from the shipped files, --scenario, --params and --set (--teeth)."""
    files: list[Path] = [scenarios.resolve(args.scenario)] if args.scenario else []
    return simparams.load([*files, *args.params], _overrides(args.overrides, args.teeth))


def check_files(files: Sequence[Path]) -> None:
    """Refuse a section naming no node; note the sections of nodes other than the plant (not read here)."""
    for note in paramcheck.check_files(files, running=("sim",), unused="eaxle modal reads the plant's parameters"):
        print(f"eaxle modal: note: {note}", file=sys.stderr)


def _pair(text: str) -> tuple[float, float]:
    try:
        left, right = (float(x) for x in text.split(","))
    except ValueError:
        raise UserError(f"--torque {text!r}: give two motor torques TL,TR in N·m, e.g. 10,10") from None
    if not (math.isfinite(left) and math.isfinite(right)):
        raise UserError(f"--torque {text!r}: the motor torques must be finite numbers, N·m")
    return left, right


def recorded_point(path: Path, at: float) -> tuple[OperatingPoint, dict[str, Any], str]:
    """The operating point of a recorded run at time ``at``, its plant parameters and a description."""
    try:
        bag = read_bag(path, OP_FIELDS)
    except BagError as exc:
        raise UserError(str(exc)) from None
    for topic in OP_FIELDS:
        if topic not in bag.tables or not len(bag.tables[topic]):
            raise UserError(f"{path}: no {topic} messages; an operating point needs AxleState and VehicleState")
        if bag.missing_fields.get(topic):
            raise UserError(f"{path}: {topic} lacks {', '.join(bag.missing_fields[topic])}")
    axle_t, vehicle_t = bag.tables[AXLE_STATE], bag.tables[VEHICLE_STATE]
    start, end = float(axle_t.t[0]), float(axle_t.t[-1])
    if not start <= at <= end:
        raise UserError(f"--at {at:g}: {path} runs from t = {start:.3f} to {end:.3f} s")
    ia = int(np.argmin(np.abs(axle_t.t - at)))
    iv = int(np.argmin(np.abs(vehicle_t.t - at)))
    values = {f: float(axle_t[f][ia]) for f in OP_FIELDS[AXLE_STATE]}
    values.update({f: float(vehicle_t[f][iv]) for f in OP_FIELDS[VEHICLE_STATE]})
    info = run_info(bag.custom_data, str(path))
    sim_values = dict(info.parameters.get("sim") or info.parameters.get("/sim") or {})
    if not sim_values:
        raise UserError(f"{path}: the bag carries no plant (sim) parameters; it was not recorded by eaxle run")
    what = (
        f"run {path} at t = {float(axle_t.t[ia]):.3f} s ({info.scenario_name or 'unknown scenario'}, mode {info.mode})"
    )
    return OperatingPoint.from_outputs(values.__getitem__), sim_values, what


def _config_name(config: str, clutch: str) -> str:
    return f"{config}:{clutch}" if config in ("2A", "2B") else config


def rolling_for(axle: AxleParams, sim: SimParams, config: str, args: argparse.Namespace) -> OperatingPoint:
    """The straight-running point of one configuration from the command line (Mode 3 at standstill)."""
    speed = DEFAULT_SPEED if args.speed is None else args.speed
    torque = _pair(args.torque) if args.torque else None
    return rolling_point(
        axle,
        sim,
        0.0 if config == "3" else speed,
        _config_name(config, args.clutch),
        motor_torque=torque,
        normal_force=args.normal_force,
        slip=args.slip,
    )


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
def _title(config: str) -> str:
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
        f"{_title(r.config)} ({len(r.model.states)} states)",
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
    axle: AxleParams, sim: SimParams, results: Sequence[ConfigResult], args: argparse.Namespace, out: Path
) -> list[Path]:
    """Bode plots and mode shapes per configuration, the Campbell diagram over speed."""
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
        written.append(mf.figure_bode(BODE_FREQS, resp, units, f"Bode: {_title(r.config)}", out / f"bode_{tag}.png"))
        bars = [
            mf.ModeBars(f"{m.frequency:.1f} Hz, ζ {m.damping_ratio:.2f}", m.energy)
            for m in r.modes
            if m.oscillatory and m.frequency < 100.0
        ]
        if bars:
            written.append(mf.figure_mode_shapes(bars, f"Mode shapes: {_title(r.config)}", out / f"modes_{tag}.png"))
    series = []
    for r in results:
        name = r.config.partition(":")[0]
        if name == "3":
            continue  # Mode 3 holds the axle: a parked car, no speed
        c = campbell(axle, sim, r.config, CAMPBELL_SPEEDS, normal_force=args.normal_force)
        pts = [(v, m.frequency, m.damping_ratio) for v, ms in zip(c.speeds, c.modes, strict=True) for m in ms]
        arr = np.array(pts) if pts else np.zeros((0, 3))
        series.append(mf.CampbellSeries(_title(r.config), arr[:, 0], arr[:, 1], arr[:, 2]))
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
    """The 2A samples of ``clutch`` in a recorded run (AxleState.mode = MODE_2A, F_N ≥ the open force)."""
    fields = {
        AXLE_STATE: ["mode", f"clutch_normal_force_c{clutch}", f"clutch_slip_speed_c{clutch}"],
        VEHICLE_STATE: ["vx"],
    }
    try:
        bag = read_bag(path, fields)
    except BagError as exc:
        raise UserError(str(exc)) from None
    if AXLE_STATE not in bag.tables or bag.missing_fields.get(AXLE_STATE):
        raise UserError(f"{path}: no {AXLE_STATE} with the clutch fields; not a run of the eaxle plant")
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


def stickslip(axle: AxleParams, sim: SimParams, args: argparse.Namespace) -> StickSlipResult:
    """Tabulate c_crit over speed, the slip band per force, and the runs' 2A points."""
    k = 2 if args.clutch == "C2" else 1
    table = boundary_table(axle, sim, k)
    f_max = axle.clutch.normal_force_max
    forces = np.linspace(50.0, f_max, 50)
    bands = []
    for f in (250.0, 500.0, 1000.0, 2000.0, 3000.0, 4000.0, 6000.0, f_max):
        v = args.speed if args.speed is not None else 0.5
        bands.append((f, table.slip_band(f, v)))
    edges = [b[1] for _, b in bands if b is not None]
    runs = [read_overlay(p, k, table, sim.driveline.clutch_open_force) for p in args.runs]
    w_max = max([1.5 * max(edges) if edges else 15.0, *(1.2 * float(r.slip.max()) for r in runs if r.count)])
    return StickSlipResult(k, table, np.geomspace(0.05, w_max, 80), forces, bands, runs, args.speed)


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


# ---- time-domain checks -------------------------------------------------------------------------
def verify(
    axle: AxleParams, sim: SimParams, args: argparse.Namespace
) -> tuple[list[modalcheck.Agreement], modalcheck.Oscillation]:
    """The Mode 1 step at 10 m/s (at a crawl the wheel modes are overdamped: no free oscillation to
    identify), the Scenario I 2B launch's small-signal mode (from 0.5 s) and the launch's own
    oscillation (from 0.3 s), as modalcheck runs them."""
    step_sim = dataclasses.replace(sim, scenario=dataclasses.replace(sim.scenario, initial_speed=DEFAULT_SPEED))
    launch_axle, launch_sim = simparams.load(
        [scenarios.resolve("scenario1_split_mu"), *args.params], _overrides(args.overrides, args.teeth)
    )
    small = modalcheck.launch_2b(launch_axle, launch_sim, start=0.5).small_signal
    own = modalcheck.launch_2b(launch_axle, launch_sim, start=0.3).launch
    return [modalcheck.mode1_step(axle, step_sim), small], own


def verify_edges(axle: AxleParams, sim: SimParams, s: StickSlipResult) -> list[modalcheck.StickSlipEdge]:
    """The band's upper edge bisected in the plant at three forces (motor limit lifted to hold the point)."""
    strong = dataclasses.replace(axle, motor=dataclasses.replace(axle.motor, t_max=max(axle.motor.t_max, 80.0)))
    table = dataclasses.replace(s.table, axle=strong)
    out = []
    for f in (500.0, 1000.0, 3000.0):
        if s.table.slip_band(f, 0.5) is not None:
            out.append(modalcheck.stickslip_edge(strong, sim, table, f))
    return out


def _agreement_line(a: modalcheck.Agreement) -> str:
    return (
        f"  {a.name}: plant {a.plant.frequency:.2f} Hz, σ {a.plant.decay_rate:.2f} 1/s; linear "
        f"{a.linear_frequency:.2f} Hz, σ {a.linear_decay:.2f} 1/s; error {100 * a.frequency_error:+.1f} % / "
        f"{100 * a.decay_error:+.1f} %"
    )


# ---- the command --------------------------------------------------------------------------------
def run(args: argparse.Namespace) -> int:
    """Print the modal tables; figures, stick-slip map and checks as asked."""
    if args.at is not None and args.run is None:
        raise UserError("--at needs --run BAG (the recorded run to take the operating point from)")
    if args.runs and not args.stickslip:
        raise UserError("--runs overlays runs on the stick-slip map: add --stickslip")
    try:
        return _run(args)
    except LinearizationError as exc:
        raise UserError(str(exc)) from None


def _run(args: argparse.Namespace) -> int:
    check_files(args.params)
    doc: dict[str, Any] = {}
    text: list[str] = []
    if args.run is not None:
        if args.at is None:
            raise UserError("--run needs --at T (the run time of the operating point, s)")
        op, sim_values, what = recorded_point(args.run, args.at)
        axle, sim = simparams.load(args.params, {**sim_values, **_overrides(args.overrides, args.teeth)})
        configs = (
            [_config_name(c, args.clutch) for c in args.config]
            if args.config
            else [config_of(op, sim.driveline.clutch_open_force)]
        )
        points = dict.fromkeys(configs, op)
        text.append(f"Operating point: {what}\n  {describe_point(op)}")
    else:
        axle, sim = load_params(args)
        names = args.config or list(CONFIGS)
        points = {_config_name(c, args.clutch): rolling_for(axle, sim, c, args) for c in names}
        speed = DEFAULT_SPEED if args.speed is None else args.speed
        text.append(
            f"Operating point: straight running at {speed:g} m/s ({3.6 * speed:.1f} km/h), "
            f"μ {'/'.join(f'{m:g}' for m in sim.scenario.mu)}, grade {sim.scenario.grade:g} rad"
        )
    results = [analyse(axle, sim, c, op) for c, op in points.items()]
    doc["operating_points"] = {r.config: dataclasses.asdict(r.model.op) for r in results}
    doc["configs"] = {r.config: result_json(r) for r in results}
    text += [format_result(r) for r in results]

    status = 0
    edges: list[modalcheck.StickSlipEdge] = []
    checks: list[Path] = []
    ss = stickslip(axle, sim, args) if args.stickslip else None
    if ss is not None:
        text.append(format_stickslip(axle, sim, ss))
        doc["stickslip"] = {
            "clutch": f"C{ss.clutch}",
            "speeds": ss.table.speeds.tolist(),
            "critical_slope": ss.table.critical.tolist(),
            "frequency_hz": ss.table.frequency.tolist(),
            "bands": [{"normal_force": f, "slip": list(b) if b else None} for f, b in ss.bands],
            "runs": [{"label": r.label, "samples": r.count, "inside": r.inside} for r in ss.runs],
        }
    if args.verify:
        agreements, own = verify(axle, sim, args)
        lines = ["Time domain against the linear model:", *(_agreement_line(a) for a in agreements)]
        lines.append(
            f"  Scenario I 2B launch's own oscillation from 0.3 s: {own.frequency:.2f} Hz, σ "
            f"{own.decay_rate:.2f} 1/s (amplitude {own.amplitude:.0f} N·m; not checked: large signal)"
        )
        bad = [a for a in agreements if max(abs(a.frequency_error), abs(a.decay_error)) > MODAL_TOLERANCE]
        doc["verify"] = [
            {
                "name": a.name,
                "plant": dataclasses.asdict(a.plant),
                "linear_frequency_hz": a.linear_frequency,
                "linear_decay": a.linear_decay,
            }
            for a in agreements
        ]
        if ss is not None:
            edges = verify_edges(axle, sim, ss)
            lines += [
                f"  stick-slip edge at F_N {e.normal_force:.0f} N: plant {e.measured:.2f} rad/s, predicted "
                f"{e.predicted:.2f} rad/s ({100 * e.error:+.1f} %)"
                for e in edges
            ]
            doc["verify_edges"] = [dataclasses.asdict(e) for e in edges]
            bad += [e for e in edges if abs(e.error) > EDGE_TOLERANCE]  # type: ignore[misc]
        text.append("\n".join(lines))
        status = 1 if bad else 0
        if args.plot is not None:
            args.plot.mkdir(parents=True, exist_ok=True)
            traces = [
                mf.CheckTrace(
                    a.name,
                    a.time,
                    a.signal,
                    a.linear_signal,
                    f"f {100 * a.frequency_error:+.1f} %, σ {100 * a.decay_error:+.1f} %",
                )
                for a in agreements
            ]
            checks.append(mf.figure_checks(traces, args.plot / "checks.png"))
    if args.plot is not None:
        figs = [*checks, *plot_results(axle, sim, results, args, args.plot)]
        if ss is not None:
            figs.append(plot_stickslip(axle, sim, ss, args.plot, [(e.measured, e.normal_force) for e in edges]))
        doc["figures"] = [str(f) for f in figs]
        text.append("Figures: " + ", ".join(str(f) for f in figs))
    print(json.dumps(doc, indent=2, default=float) if args.json else "\n\n".join(text))
    return status
