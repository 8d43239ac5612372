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
from eaxle_analysis.torsional import (
    AXLE_STATE,
    DEFAULT_FORCE,
    VEHICLE_STATE,
    StickSlipResult,
    analyse,
    describe_point,
    format_result,
    format_stickslip,
    plot_results,
    plot_stickslip,
    result_json,
    stickslip,
)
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
    OperatingPoint,
    config_of,
    rolling_point,
)
from eaxle_plant.simparams import SimParams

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
    try:
        ss = stickslip(axle, sim, 2 if args.clutch == "C2" else 1, args.speed, args.runs) if args.stickslip else None
    except BagError as exc:
        raise UserError(str(exc)) from None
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
        figs = [*checks, *plot_results(axle, sim, results, args.plot, args.normal_force)]
        if ss is not None:
            figs.append(plot_stickslip(axle, sim, ss, args.plot, [(e.measured, e.normal_force) for e in edges]))
        doc["figures"] = [str(f) for f in figs]
        text.append("Figures: " + ", ".join(str(f) for f in figs))
    print(json.dumps(doc, indent=2, default=float) if args.json else "\n\n".join(text))
    return status
