"""``eaxle sweep``: many closed-loop runs of a spec on Dask, into a Parquet table; ``eaxle sweep plot``.

Each point runs through :func:`eaxle_bringup.run_cmd.closed_loop`, the code of ``eaxle run``, with
the metrics ``eaxle run`` writes to ``metrics.json``. The spec, the keys, the execution on Dask, the
results folder and the plots are ``eaxle_sweep``'s (its README).
"""

from __future__ import annotations

import argparse
import functools
import json
import sys
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from eaxle_bringup import run_cmd, scenarios
from eaxle_bringup.closedloop import VERSION, RunConfig, build
from eaxle_bringup.errors import EXIT_INTERRUPTED, SIGNAL_EXIT, UserError
from eaxle_params import paramfile
from eaxle_params.schema import ParameterError
from eaxle_runtime.host import package_file
from eaxle_runtime.msgs import interface_dir
from eaxle_sweep import execute, keys, spec
from eaxle_sweep.plots import plot_sweep
from eaxle_sweep.rows import Outcome, design_of
from eaxle_sweep.store import Store, StoreError, read

#: the Python packages whose code runs a point (their sources make the code version)
RUN_PACKAGES = ("eaxle_params", "eaxle_model", "eaxle_runtime", "eaxle_plant", "eaxle_supervisor", "eaxle_tv",
                "eaxle_can", "eaxle_analysis", "eaxle_bringup")  # fmt: skip
PLANT = "sim"
#: the columns the sweep's closing lines read
SUMMARY = ("key", "status", "partial", "partial_reasons")
AXLE_FILE = "axle.yaml"


@functools.cache
def code_version() -> str:
    """This process's code version: the release and a hash of the sources of every package that runs a point."""
    roots = [package_file(p, ".") for p in RUN_PACKAGES] + [interface_dir()]
    return keys.source_digest(roots, VERSION)


def run_config(point: spec.Point, workdir: Path, record: bool = True) -> RunConfig:
    """The ``eaxle run`` configuration of ``point``: its axle design in ``workdir/axle.yaml`` under ``/**``
    (every node reads it), its bag in ``workdir/bag``."""
    files: tuple[Path, ...] = ()
    axle = point.axle()
    if axle:
        path = workdir / AXLE_FILE
        path.write_text(paramfile.dump({"/**": {f"{spec.AXLE}.{k}": v for k, v in axle.items()}}), encoding="utf-8")
        files = (path,)
    return RunConfig(
        scenario=Path(point.scenario_file),
        mode=point.mode,
        clutch=point.clutch,
        param_files=files,
        overrides=point.overrides(),
        duration=point.duration,
        record=workdir / "bag" if record else None,
        overwrite=True,
        via_can=point.via_can,
    )


def command(point: spec.Point) -> str:
    """The ``eaxle run`` command line that makes the same run (written beside a kept bag)."""
    words = ["eaxle", "run", point.scenario_file, "--mode", point.mode]
    words += ["--clutch", point.clutch] if point.clutch else []
    words += ["--duration", f"{point.duration:g}"] if point.duration is not None else []
    words += ["--via-can"] if point.via_can else []
    words += ["--params", AXLE_FILE] if point.axle() else []
    for k, v in point.overrides().items():
        words += ["--set", f"{k}={yaml.safe_dump(v, default_flow_style=True).strip().removesuffix('...').strip()}"]
    return " ".join(f"'{w}'" if any(c in w for c in " [],") else w for w in words)


class ClosedLoopRunner:
    """Runs sweep points through ``eaxle run``'s closed loop (:func:`run_cmd.closed_loop`)."""

    def version(self) -> str:
        return code_version()

    def run(self, point: spec.Point, workdir: Path) -> Outcome:
        cfg = run_config(point, workdir)
        (workdir / "command.txt").write_text(command(point) + "\n", encoding="utf-8")
        out = run_cmd.closed_loop(cfg)
        assert cfg.record is not None
        path = out.evaluation.write_metrics(cfg.record / "metrics.json")
        return Outcome(json.loads(path.read_text(encoding="utf-8")), out.result.t_end, out.result.stop_reason)

    @staticmethod
    def scenario_file(name: str) -> Path:
        return scenarios.resolve(name)

    @staticmethod
    def catalog(scenario: Path, via_can: bool) -> dict[str, dict[str, Any]]:
        """Every node's parameter values for ``scenario`` and ``axle``: the plant's axle design."""
        graph, _ = build(RunConfig(scenario=scenario, via_can=via_can))
        with graph:
            out = {name: dict(host.parameter_values) for name, host in graph.hosts.items()}
        cut = len(spec.AXLE) + 1
        out[spec.AXLE] = {k[cut:]: v for k, v in out[PLANT].items() if k.startswith(spec.AXLE + ".")}
        return out

    @staticmethod
    def check(point: spec.Point) -> None:
        """Build the point's graph without running it: the nodes check every value (ParameterError)."""
        with tempfile.TemporaryDirectory(prefix="eaxle-sweep-check-") as tmp:
            graph, _ = build(run_config(point, Path(tmp), record=False))
            graph.close()


def add_parser(sub: Any) -> None:
    """Register ``sweep`` and ``sweep plot``."""
    p = sub.add_parser(
        "sweep",
        help="many closed-loop runs of a spec on Dask (a LocalCluster or a cluster), into a Parquet table",
        usage=(
            "eaxle sweep SPEC.yaml --out DIR [--scheduler ADDRESS] [--workers N] [--keep-bags] [--dry-run] "
            "[--retry-failed] [--retries N]\n       eaxle sweep plot DIR [--x PARAM] [--y PARAM] [--metric NAME] "
            "[--ratio A/B] [--out PLOTS]"
        ),
        description=(
            "Run every point of a sweep spec (scenarios × modes × grid × samples; src/eaxle_sweep/README.md) "
            "as a full closed-loop run, the code of `eaxle run`, on Dask distributed: a LocalCluster of one "
            "single-threaded worker process per core on 127.0.0.1, or an existing cluster with --scheduler. "
            "One Parquet row per point (parameters, every metric of its metrics.json, status, error, wall "
            "time, code version) in DIR/results.parquet, written as each point finishes: Ctrl-C or SIGTERM "
            "lose only the points in flight, and rerunning the spec into DIR skips the finished ones. "
            "`eaxle sweep plot DIR` draws the metrics over one axis (lines) or two (heatmaps). "
            "Exit status: 0 all points ok, 1 some failed, 2 a bad spec or option, 130 Ctrl-C, 143 SIGTERM."
        ),
    )
    p.add_argument("target", metavar="SPEC.yaml | plot", help="the sweep spec, or `plot` followed by DIR")
    p.add_argument("results", nargs="?", type=Path, metavar="DIR", help="(plot) the results folder to draw")
    grp = p.add_argument_group("eaxle sweep SPEC.yaml")
    grp.add_argument("--out", type=Path, metavar="DIR", help="results folder (plot: where the figures go, DIR/plots)")
    grp.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask scheduler, e.g. tcp://127.0.0.1:8786")
    grp.add_argument("--workers", type=int, metavar="N", help="LocalCluster worker processes (default: one per core)")
    grp.add_argument("--keep-bags", action="store_true", help="keep each point's bag under DIR/bags/KEY/")
    grp.add_argument("--dry-run", action="store_true", help="check the spec, print its points and their count")
    grp.add_argument("--retry-failed", action="store_true", help="rerun the points that failed before")
    grp.add_argument(
        "--retries",
        type=int,
        default=execute.ALLOWED_FAILURES,
        metavar="N",
        help=f"LocalCluster: reschedule a point whose worker died up to N times (default {execute.ALLOWED_FAILURES})",
    )
    plot = p.add_argument_group("eaxle sweep plot DIR")
    plot.add_argument("--x", metavar="PARAM", help="axis along x (default: the spec's first axis)")
    plot.add_argument("--y", metavar="PARAM", help="axis along y: a heatmap (default: the spec's second axis)")
    plot.add_argument(
        "--metric",
        action="append",
        default=[],
        metavar="NAME",
        help="a metric column or its last part, e.g. escape_time (repeatable; default: the scenario kind's)",
    )
    plot.add_argument("--ratio", metavar="A/B", help="draw metric(mode A) / metric(mode B), e.g. 1/2B")
    p.set_defaults(handler=run_handler)


def run_handler(args: argparse.Namespace) -> int:
    """``eaxle sweep plot DIR`` or ``eaxle sweep SPEC.yaml``."""
    if args.target == "plot":
        return plot_command(args)
    if args.results is not None:
        raise UserError(f"unexpected argument {args.results} (the results folder is --out DIR)")
    plot_only = [o for o, v in (("--x", args.x), ("--y", args.y), ("--ratio", args.ratio)) if v] + (
        ["--metric"] if args.metric else []
    )
    if plot_only:
        raise UserError(f"{plot_only[0]} belongs to `eaxle sweep plot DIR`")
    return sweep_command(args)


def _nominal(s: spec.Spec, catalog: Mapping[str, Mapping[str, Any]]) -> dict[str, Any]:
    out = {a.name: spec.nominal(a.name, catalog) for a in s.axes}
    out.update(design_of(catalog[spec.AXLE]))
    return out


def sweep_command(args: argparse.Namespace) -> int:
    """Check the spec, then run its points (or print them with --dry-run)."""
    if args.out is None and not args.dry_run:
        raise UserError("give --out DIR: the results folder")
    if args.workers is not None and args.workers < 1:
        raise UserError(f"--workers {args.workers}: at least 1")
    if args.workers is not None and args.scheduler is not None:
        raise UserError("--workers sizes the LocalCluster; an existing cluster (--scheduler) keeps its own workers")
    if args.retries < 0:
        raise UserError(f"--retries {args.retries}: 0 or more")
    if args.out is not None and args.out.exists() and not args.out.is_dir():
        raise UserError(f"--out {args.out} exists and is not a directory")
    s = spec.load(args.target)
    runner = ClosedLoopRunner()
    catalogs: dict[tuple[Path, bool], dict[str, dict[str, Any]]] = {}

    def catalog(path: Path, via_can: bool) -> dict[str, dict[str, Any]]:
        if (path, via_can) not in catalogs:
            catalogs[(path, via_can)] = runner.catalog(path, via_can)
        return catalogs[(path, via_can)]

    points = spec.points(s, runner.scenario_file, catalog, runner.version())
    for p in spec.points(s, runner.scenario_file, catalog, runner.version(), base=True):
        try:
            runner.check(p)  # the constant part; a bad axis value fails its own points
        except ParameterError as exc:
            raise spec.SpecError(f"{s.path}: scenario {p.scenario}, mode {p.label}: {exc}") from exc
    store = Store(args.out) if args.out is not None else None
    finished = store.statuses() if store is not None else {}
    done = sum(1 for p in points if p.key in finished)
    if args.dry_run:
        print(spec.describe(points))
        print(f"{len(points)} point(s)" + (f", {done} already finished in {args.out}" if store else ""))
        return 0
    assert store is not None
    store.write_sweep(
        {
            "name": s.name,
            "description": s.description,
            "spec": str(s.path),
            "axes": [a.name for a in s.axes],
            "nominal": _nominal(s, next(iter(catalogs.values()))),
            "scenarios": sorted({p.scenario for p in points}),
            "modes": list(s.modes),
            "points": len(points),
            "version": runner.version(),
            "report": [m.as_json() for m in s.report],  # the maps eaxle analyze --sweep DIR draws
        }
    )
    print(f"eaxle sweep {s.name}: {len(points)} point(s), {done} already finished in {args.out}", file=sys.stderr)
    bags = args.out / "bags" if args.keep_bags else None
    summary = execute.Summary(total=len(points), skipped=len(points))
    if done < len(points) or args.retry_failed:
        with execute.client(args.scheduler, args.workers, args.retries) as c:
            summary = execute.run_points(points, runner, store, c, bags, args.retry_failed)
    table = store.compact()
    rows = {r["key"]: r for r in table.select([c for c in SUMMARY if c in table.column_names]).to_pylist()}
    failed = [p for p in points if rows.get(p.key, {}).get("status") == "failed"]
    partial = [p for p in points if rows.get(p.key, {}).get("status") == "ok" and rows[p.key].get("partial")]
    print(
        f"{summary.ok} ran ok, {summary.failed} failed, {summary.skipped} finished before"
        + (f", {summary.lost} not run" if summary.lost else "")
        + (f"; {len(partial)} of the spec's points partial" if partial else ""),
        file=sys.stderr,
    )
    for line in summary.failures[:10]:
        print(f"  failed: {line}", file=sys.stderr)
    for p in partial[:10]:
        print(f"  partial: {p.key} {p.scenario} mode {p.label}: {rows[p.key]['partial_reasons']}", file=sys.stderr)
    print(f"results: {args.out / 'results.parquet'} ({table.num_rows} rows); plot: eaxle sweep plot {args.out}")
    if summary.signal is not None:
        print(f"interrupted by {summary.signal}: rerun the same command to finish the sweep", file=sys.stderr)
        return SIGNAL_EXIT.get(summary.signal, EXIT_INTERRUPTED)
    return 1 if failed else 0


def plot_command(args: argparse.Namespace) -> int:
    """Draw the figures of a results folder."""
    if args.results is None:
        raise UserError("eaxle sweep plot DIR: give the results folder")
    try:
        sweep = Store(args.results).read_sweep()
        table = read(args.results)
    except StoreError as exc:
        raise UserError(str(exc)) from exc
    out = args.out if args.out is not None else args.results / "plots"
    page = plot_sweep(table, sweep, out, args.x, args.y, args.metric, args.ratio)
    for p in page.plots:
        print(f"figure: {p.path}")
    print(f"report: {page.html}")
    return 0
