"""``eaxle analyze``'s work: read runs, compute the metrics, draw the figures, write the report.

:func:`analyze` is the one call a tool needs (``make demo``, ``eaxle analyze``)::

    result = analyze([Path("out/s1_mode1"), Path("out/s1_mode2b")], Path("out/analysis"))
    print(result.summary)           # the table the CLI prints
    result.ok                       # False when any input was bad (the CLI exits non-zero)
    result.partial                  # why some metrics cover their window only in part (a cut run)

It writes ``OUT/metrics.json``, ``OUT/report.html`` and the figures under ``OUT/figures/``.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from eaxle_analysis.bagread import BagError
from eaxle_analysis.export import document
from eaxle_analysis.metrics import evaluate
from eaxle_analysis.modal_report import torsional_section
from eaxle_analysis.paper import ComparisonRow, compare
from eaxle_analysis.plots import Plot, group_figures
from eaxle_analysis.report import Section, render_html, summary_text
from eaxle_analysis.results import RunResult, groups, with_baselines
from eaxle_analysis.run import load_run
from eaxle_model.axle import AxleParams, load_axle

#: progress(run label, messages read, messages expected or 0 when unknown)
RunProgress = Callable[[str, int, int], None]


@dataclasses.dataclass(frozen=True)
class Analysis:
    """What :func:`analyze` produced and where it wrote it."""

    results: tuple[RunResult, ...]
    comparison: tuple[ComparisonRow, ...]
    plots: dict[str, tuple[Plot, ...]]
    errors: tuple[str, ...]
    metrics_path: Path
    report_path: Path
    summary: str
    partial: tuple[str, ...] = ()  # why some runs' metrics cover their evaluation window only in part
    torsional: str = ""  # the torsional section's tables as text (empty when not made)
    torsional_plots: tuple[Plot, ...] = ()  # its figures, under OUT/figures/modal/

    @property
    def ok(self) -> bool:
        """True when every run was read whole and every metric that applies was computed."""
        return not self.errors


def _labels(paths: Sequence[Path]) -> list[str]:
    """Run labels from the folder (or file stem) names, made unique with the parent's name or a number."""
    base = [p.stem if p.suffix == ".mcap" else p.name for p in paths]
    out: list[str] = []
    for i, (p, name) in enumerate(zip(paths, base, strict=True)):
        label = name
        if base.count(name) > 1:
            label = f"{p.parent.name}/{name}" if p.parent.name else f"{name}#{i + 1}"
        while label in out:
            label = f"{label}#{i + 1}"
        out.append(label)
    return out


def load_results(paths: Sequence[Path], progress: RunProgress | None = None) -> list[RunResult]:
    """Read and evaluate every run; an unreadable bag becomes a result with its read error."""
    out: list[RunResult] = []
    for path, label in zip(paths, _labels(paths), strict=True):

        def report(done: int, total: int, label: str = label) -> None:
            if progress is not None:
                progress(label, done, total)

        try:
            run = load_run(path, label, report)
        except BagError as exc:
            out.append(RunResult(path, label, None, None, read_error=str(exc)))
            continue
        out.append(RunResult(path, label, run, evaluate(run)))
    return out


def _design(results: Sequence[RunResult]) -> tuple[AxleParams, str]:
    """The axle design for the structural numbers: the runs' own, else the shipped one."""
    for r in results:
        if r.run is not None and r.run.info.axle_from_bag:
            return r.run.info.axle, f"eaxle_model, axle of {r.label}"
    return load_axle(), "eaxle_model, shipped axle design"


@dataclasses.dataclass(frozen=True)
class Evaluation:
    """The runs' metrics and the paper comparison, before any figure is drawn."""

    results: list[RunResult]
    comparison: list[ComparisonRow]
    errors: list[str]
    axle: AxleParams
    axle_source: str

    @property
    def partial(self) -> list[str]:
        """Why some runs' metrics cover their evaluation window only in part (empty when none does)."""
        return [reason for r in self.results for reason in r.partial]

    def write_metrics(self, path: Path, extra: Mapping[str, Any] | None = None) -> Path:
        """Write ``metrics.json`` (every run's metrics, the paper comparison, the errors; ``extra``: further
        top-level keys)."""
        doc = document(self.results, self.comparison, self.errors, self.partial, extra)
        path.write_text(json.dumps(doc, indent=2, allow_nan=False) + "\n")
        return path


def evaluate_runs(
    paths: Sequence[str | Path], baseline: str | Path | None = None, progress: RunProgress | None = None
) -> Evaluation:
    """Read the runs at ``paths``, compute their metrics, match them to the paper's numbers.

    ``baseline`` is the Mode 1 run the ΔT_w gains refer to; by default each Scenario II run's gain
    refers to the Mode 1 run of the same scenario among ``paths``.
    """
    run_paths = [Path(p) for p in paths]
    base_path = Path(baseline) if baseline is not None else None
    if base_path is not None and base_path.resolve() not in {p.resolve() for p in run_paths}:
        run_paths.append(base_path)
    results = load_results(run_paths, progress)
    base = next((r for r in results if base_path is not None and r.path.resolve() == base_path.resolve()), None)
    errors: list[str] = []
    if base is not None and not base.errors and (base.metrics is None or base.metrics.window is None):
        errors.append(f"{base.path}: --baseline run has no Scenario II window metrics; no ΔT_w gains")
        base = None
    results = with_baselines(results, base)
    errors = [e for r in results for e in r.errors] + errors
    axle, axle_source = _design(results)
    return Evaluation(results, compare(results, axle, axle_source), errors, axle, axle_source)


def analyze(
    paths: Sequence[str | Path],
    out: str | Path,
    baseline: str | Path | None = None,
    progress: RunProgress | None = None,
    torsional: bool = True,
    sections: Sequence[Section] = (),
    extra: Mapping[str, Any] | None = None,
) -> Analysis:
    """Analyse the runs at ``paths`` (bag folders or .mcap files) and write metrics, figures and report to ``out``.

    ``baseline``: as for :func:`evaluate_runs`. ``torsional``: add the design's torsional modes and the
    stick-slip maps with the runs' 2A points (:mod:`eaxle_analysis.modal_report`, figures under
    ``OUT/figures/modal/``). ``sections``: further report sections made by the caller (after the
    torsional one; e.g. a sweep's robustness maps, figures under ``OUT/figures/``), ``extra``: further
    top-level keys of ``metrics.json`` (their numbers).
    """
    ev = evaluate_runs(paths, baseline, progress)
    results, rows, errors = ev.results, ev.comparison, ev.errors
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    by_scenario = groups(results)
    plots = {key: tuple(group_figures(key, group, out_dir / "figures")) for key, group in by_scenario.items()}
    metrics_path = ev.write_metrics(out_dir / "metrics.json", extra)
    made: list[Section] = []
    text = ""
    if torsional:
        read = [r.path for r in results if r.run is not None]
        modal = torsional_section(read, ev.axle, out_dir / "figures" / "modal", source=ev.axle_source)
        made.append(modal.section)
        text = modal.text
    report_path = out_dir / "report.html"
    report_path.write_text(
        render_html(results, rows, plots, by_scenario, errors, ev.partial, [*made, *sections]), encoding="utf-8"
    )
    return Analysis(
        results=tuple(results),
        comparison=tuple(rows),
        plots=plots,
        errors=tuple(errors),
        metrics_path=metrics_path,
        report_path=report_path,
        summary=summary_text(results, rows),
        partial=tuple(ev.partial),
        torsional=text,
        torsional_plots=tuple(p for section in made for p in section.plots),
    )
