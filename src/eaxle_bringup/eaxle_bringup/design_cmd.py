"""``eaxle design``: ratios, indices, DOF, boundaries and figures of a tooth set; ``design search``."""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path
from typing import Any

from eaxle_analysis.design_figures import figure_boundaries, figure_indices
from eaxle_bringup import paramcheck
from eaxle_bringup.errors import UserError, writing
from eaxle_model.axle import PREFIX, AxleParams, load_axle
from eaxle_model.design import format_summary, summary
from eaxle_model.gears import GearError, ToothSet
from eaxle_model.toothsearch import DEFAULT_LIMITS, SearchLimits, search
from eaxle_params import argtypes, paramfile
from eaxle_params.schema import ParameterError, build, check, flatten

#: why ``eaxle design`` does not read a node's section of a parameter file
UNUSED = "eaxle design reads the axle.* parameters of the '/**' entries"
#: the search limits: the option that sets each and what it bounds
LIMIT_OPTIONS = {
    "z_min": ("--z-min", "least teeth of any external gear"),
    "z_sun_max": ("--z-sun-max", "most sun teeth"),
    "z_planet_max": ("--z-planet-max", "most planet teeth"),
    "z_ring_max": ("--z-ring-max", "most ring teeth"),
    "z_final_max": ("--z-final-max", "most final-gear teeth"),
    "ring_planet_min": ("--ring-planet-min", "least z_ring − z_planet of an internal mesh"),
    "mismatch_max": ("--mismatch-max", "largest centre-distance mismatch of a ring mesh, modules"),
}


def add_parser(sub: Any) -> None:
    """Register ``design`` and ``design search``."""
    p = sub.add_parser(
        "design",
        help="evaluate a tooth set: ratios, indices, DOF, boundaries, figures",
        description=(
            "Evaluate the axle design: signed ratios and λ, i_w (eqs. 6–10), DOF per clutch state "
            "(eq. 5), G_tv, A_con, A_uni (eqs. 27, 29, 35), T_0 (eq. 21) and the Mode 1 / Mode 2A "
            "boundary breakpoints (eqs. 23, 30, 32, 34). Defaults: the paper's Table 3 with 21 N·m "
            "motors and 300 N·m clutches (src/eaxle_model/eaxle_model/config/axle.yaml)."
        ),
    )
    p.add_argument("--teeth", metavar="zS,zRd,zRo,zPd,zPo,zp,zf", help="tooth set to evaluate (Table 3 order)")
    p.add_argument(
        "--params",
        metavar="FILE",
        action="append",
        default=[],
        help="ROS 2 parameter file with axle.* values (repeatable; later files win)",
    )
    p.add_argument(
        "--set",
        metavar="axle.NAME=VALUE",
        action="append",
        default=[],
        dest="overrides",
        help="override one axle parameter, e.g. --set axle.motor.t_max=20.0",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    p.add_argument(
        "--plot",
        metavar="DIR",
        type=Path,
        help="write Figure 6 (indices vs λ) and Figure 7 (boundaries) as PNG into DIR",
    )
    p.set_defaults(handler=run)
    search_sub = p.add_subparsers(dest="design_command", metavar="search")
    s = search_sub.add_parser(
        "search",
        help="enumerate integer tooth sets for a target (λ, i_w)",
        description=(
            "Enumerate integer tooth sets whose λ and i_w (eq. 40) lie within tolerance of the targets, "
            "checking the least tooth count (no undercut), ring > planet + margin and the ring meshes' "
            "centre-distance mismatch at a common module; best first."
        ),
    )
    s.add_argument("--lambda", dest="lam", type=argtypes.real(above=1.0), required=True, help="target λ (> 1)")
    s.add_argument("--iw", type=argtypes.positive, required=True, help="target total reduction i_w (> 0)")
    s.add_argument(
        "--lambda-tol", type=argtypes.positive, default=0.01, help="relative λ tolerance, > 0 (default 0.01)"
    )
    s.add_argument("--iw-tol", type=argtypes.positive, default=0.01, help="relative i_w tolerance, > 0 (default 0.01)")
    s.add_argument(
        "--count", type=argtypes.integer(at_least=0), default=20, help="how many sets to list, 0 for all (default 20)"
    )
    for name, (option, text) in LIMIT_OPTIONS.items():
        default = getattr(DEFAULT_LIMITS, name)
        kind = argtypes.finite if isinstance(default, float) else argtypes.integer()
        s.add_argument(option, dest=name, type=kind, default=default, help=f"{text} (default {default})")
    s.add_argument("--json", action="store_true", help="print a JSON list")
    s.set_defaults(handler=run_search)


def _overrides(items: list[str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for item in items:
        node, name, value = paramfile.parse_override(item)
        if node != PREFIX:
            raise ParameterError(f"--set {item!r}: design parameters start with '{PREFIX}.'")
        out[name] = value
    return out


def teeth_values(text: str | None, prefix: str = "") -> dict[str, Any]:
    """``--teeth zS,…,zf`` as parameter values (``teeth.z_s`` …); {} when the option was not given."""
    if text is None:
        return {}
    try:
        teeth = ToothSet.parse(text)
    except GearError as exc:
        raise UserError(f"--teeth {exc}") from None
    values = {f"teeth.{k}": v for k, v in flatten(teeth).items()}
    for name, value in values.items():
        check(AxleParams, name, value, "--teeth")
    return {prefix + name: value for name, value in values.items()}


def run(args: argparse.Namespace) -> int:
    """Print the design summary and write the figures."""
    overrides = _overrides(args.overrides)
    overrides.update(teeth_values(args.teeth))
    for note in paramcheck.check_files(args.params, running=(), unused=UNUSED):
        print(f"eaxle design: note: {note}", file=sys.stderr)
    params = load_axle(args.params, overrides)
    s = summary(params)
    if args.json:
        print(json.dumps(s, indent=2))
    else:
        print(format_summary(s))
    if args.plot is not None:
        r = params.ratios
        with writing(args.plot):
            args.plot.mkdir(parents=True, exist_ok=True)
            f6 = figure_indices(r.lam, args.plot / "fig06_indices.png")
            f7 = figure_boundaries(params.t0, r, args.plot / "fig07_boundaries.png", params.clutch.capacity_slip)
        if not args.json:
            print(f"\nFigures: {f6}\n         {f7}")
    return 0


def search_limits(args: argparse.Namespace) -> SearchLimits:
    """The search's bounds from the options, each checked against its range and the others."""
    values = {name: getattr(args, name) for name in LIMIT_OPTIONS}
    limits = build(SearchLimits, values, {name: option for name, (option, _) in LIMIT_OPTIONS.items()})
    for name in ("z_sun_max", "z_planet_max", "z_final_max"):
        if getattr(limits, name) < limits.z_min:
            raise UserError(
                f"--z-min {limits.z_min} exceeds {LIMIT_OPTIONS[name][0]} {getattr(limits, name)}: no gear fits; "
                f"give {LIMIT_OPTIONS[name][0]} ≥ --z-min"
            )
    return limits


def run_search(args: argparse.Namespace) -> int:
    """List tooth sets for the target (λ, i_w)."""
    limits = search_limits(args)
    found = search(args.lam, args.iw, args.lambda_tol, args.iw_tol, limits, args.count or None)
    if args.json:
        print(
            json.dumps(
                [
                    {"teeth": c.teeth.as_tuple(), **{k: v for k, v in dataclasses.asdict(c).items() if k != "teeth"}}
                    for c in found
                ],
                indent=2,
            )
        )
        return 0
    if not found:
        print(f"no tooth set within λ ±{args.lambda_tol:.1%} and i_w ±{args.iw_tol:.1%} of ({args.lam}, {args.iw})")
        return 1
    print(f"Tooth sets for λ = {args.lam} (±{args.lambda_tol:.1%}), i_w = {args.iw} (±{args.iw_tol:.1%}), best first")
    names = " ".join(f"{n:>4}" for n in ("zS", "zRd", "zRo", "zPd", "zPo", "zp", "zf"))
    print(f"{names}  {'λ':>7} {'i_w':>8} {'err %':>6}  {'Δa_d':>5} {'Δa_o':>5} (mismatch, modules)")
    for c in found:
        t = c.teeth.as_tuple()
        print(
            " ".join(f"{z:>4}" for z in t)
            + f"  {c.lam:7.4f} {c.i_w:8.4f} {100 * c.error:6.3f}  {c.mismatch_d:5.1f} {c.mismatch_o:5.1f}"
        )
    return 0
