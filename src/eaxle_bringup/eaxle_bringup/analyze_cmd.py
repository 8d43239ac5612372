"""``eaxle analyze``: metrics, figures and the paper-comparison report of recorded runs."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any, TextIO

from eaxle_analysis.analyze import Analysis, analyze
from eaxle_bringup.errors import UserError, writing
from eaxle_sweep.robustness import FIGURES, robustness


def add_parser(sub: Any) -> None:
    """Register ``analyze``."""
    p = sub.add_parser(
        "analyze",
        help="metrics, figures and the paper comparison of recorded runs",
        description=(
            "Read recorded runs (rosbag2 bag folders or bare .mcap files, as `eaxle run --record` writes "
            "them) and compute the paper's metrics: Scenario I peak high-μ wheel torque (N·m and /T_0), "
            "low-μ wheel torque and escape time; Scenario II window means of |yaw-rate error|, ΔT_w, T_Σ "
            "and α with the ΔT_w gain over the Mode 1 run; for every run the motor envelope, clutch "
            "torque against capacity, slip energy and the mode timeline; for the runs' axle design the "
            "torsional modes per clutch configuration, Bode and Campbell plots and the Mode 2A stick-slip "
            "maps with the runs' 2A points (OUT/figures/modal/, as eaxle modal). Writes OUT/metrics.json, "
            "OUT/report.html (self-contained, figures embedded) and OUT/figures/*.png, and prints a "
            "summary beside the paper's numbers. With --sweep DIR (eaxle sweep's results folders) the report "
            "gets a Robustness section per sweep: the maps its spec's report: block declares (a metric or a "
            "mode ratio such as the escape-time ratio Mode 1 / 2B over μ_high × mass) as PNGs under "
            "OUT/figures/robustness/, and per claim (a threshold such as ≥ 1.8) one verdict line with the "
            'share of points where it holds, also printed and in metrics.json under "robustness". '
            "Exits 1 when an input is bad (results stay partial) or when a run covers its evaluation window "
            "only in part (a cut or short run: its metrics are marked partial) unless --accept-partial; 2 for "
            "a bad option or a sweep folder that cannot give its maps."
        ),
    )
    p.add_argument(
        "runs",
        nargs="*",
        type=Path,
        metavar="RUN",
        help="bag folder or .mcap file (two or more overlay); none needed with --sweep",
    )
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="where to write the report")
    p.add_argument(
        "--baseline",
        type=Path,
        metavar="RUN",
        help="the Mode 1 run ΔT_w gains refer to (default: the Mode 1 run of each scenario among RUN)",
    )
    p.add_argument(
        "--accept-partial",
        action="store_true",
        help="exit 0 although some runs cover their evaluation window only in part (their metrics stay marked)",
    )
    p.add_argument(
        "--no-modal",
        action="store_true",
        help="leave out the torsional modes and stick-slip maps (≈ 20 s of computation)",
    )
    p.add_argument(
        "--sweep",
        action="append",
        default=[],
        type=Path,
        metavar="DIR",
        help="a results folder of eaxle sweep SPEC --out DIR: its spec's maps and claims in a Robustness "
        "section (repeatable; src/eaxle_sweep/README.md, 'Maps in the analysis report')",
    )
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(handler=run)


class _Progress:
    """Messages read per run: updated in place on a terminal, one line per finished run otherwise."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream
        self.tty = stream.isatty()

    def __call__(self, label: str, done: int, total: int) -> None:
        if total > 0 and done >= total:
            self._write(f"  read {label}: {done} messages", "\n")
        elif self.tty:
            share = f"{100 * done / total:3.0f} % " if total else ""
            self._write(f"  reading {label}: {share}({done} messages)", "")

    def _write(self, text: str, end: str) -> None:
        self.stream.write(f"\r{text}\033[K{end}" if self.tty else text + end)
        self.stream.flush()


def run(args: argparse.Namespace) -> int:
    """Analyse the runs; 0 when every input was sound and every window whole (or partial ones accepted), else 1."""
    if args.out.exists() and not args.out.is_dir():
        raise UserError(f"--out {args.out} exists and is not a directory; give a new or existing folder")
    if not args.runs and not args.sweep:
        raise UserError("give a RUN (a bag folder or .mcap file) or --sweep DIR")
    progress = None if args.quiet else _Progress(sys.stderr)
    with writing(args.out):
        sweeps = robustness(args.sweep, args.out)  # a sweep folder that cannot give its maps stops here
        extra = {"robustness": [s.as_json(args.out) for s in sweeps]} if sweeps else None
        result = analyze(args.runs, args.out, baseline=args.baseline, progress=progress, torsional=not args.no_modal,
                         sections=[s.section() for s in sweeps], extra=extra)  # fmt: skip
    print(result.summary)
    for s in sweeps:
        print(f"\nRobustness of {s.name} ({s.folder}; maps in {args.out / FIGURES}):")
        print("\n".join(f"  {line}" for line in s.lines()))
    if result.torsional:
        print(f"\nTorsional modes and the stick-slip boundary (figures in {args.out / 'figures' / 'modal'}):\n")
        print(result.torsional)
    print(f"\nReport:  {result.report_path}\nMetrics: {result.metrics_path}")
    for line in problems(result, args.accept_partial):
        print(f"eaxle analyze: {line}", file=sys.stderr)
    return 1 if result.errors or (result.partial and not args.accept_partial) else 0


def problems(result: Analysis, accept_partial: bool) -> list[str]:
    """One line per run that has problems (its errors, then its partial windows), then the others."""
    accepted = "accepted (--accept-partial)" if accept_partial else "exit status 1 unless --accept-partial"
    lines = [
        "; ".join([*r.errors, *(f"partial: {p}; {accepted}" for p in r.partial)])
        for r in result.results
        if r.errors or r.partial
    ]
    own = {e for r in result.results for e in r.errors}
    return lines + [e for e in result.errors if e not in own]
