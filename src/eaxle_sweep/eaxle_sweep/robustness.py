"""A sweep's robustness maps for ``eaxle analyze --sweep DIR``: the maps its spec's ``report:`` declares,
each claim judged on every point.

The spec's maps (:class:`eaxle_sweep.spec.Map`) are written into ``DIR/sweep.json`` by ``eaxle sweep``
and read back here with the spec's own checks, so the results folder is all that is needed. Each map
is drawn by ``eaxle sweep plot``'s figures (:func:`eaxle_sweep.plots.figure`: lines over one axis,
heatmaps over two, a claim's threshold as a dotted line or a dashed contour) and each claim counted
over the map's points: with a ``ratio`` a point is a pair of finished runs equal but for their mode
(metric(A) / metric(B)), without one a finished run. The result is a report section
(:class:`eaxle_analysis.report.Section`), one verdict line per claim and the numbers as plain JSON.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from eaxle_analysis.plots import Plot, file_slug
from eaxle_analysis.report import Section
from eaxle_params.schema import ParameterError
from eaxle_sweep import spec
from eaxle_sweep.plots import PlotError, Rows, drawn_axes, figure, series
from eaxle_sweep.store import TABLE, Store, StoreError, read

#: where under the report's folder the maps go (one folder per sweep)
FIGURES = Path("figures") / "robustness"


class RobustnessError(ParameterError):
    """A sweep folder cannot give its maps; the message names the folder and what is missing."""


@dataclasses.dataclass(frozen=True)
class Count:
    """On how many points something holds."""

    holds: int  # points where it holds
    points: int  # points with a value

    @property
    def share(self) -> float:
        """The share of the points with a value where it holds (NaN without any)."""
        return self.holds / self.points if self.points else math.nan

    @property
    def where(self) -> str:
        """``everywhere (9 of 9 points)``, ``on 5 of 9 points (56 %)``, ``nowhere (0 of 9 points)``."""
        if not self.points:
            return "on no point (none has a value)"
        count = f"{self.holds} of {self.points} point{'s' if self.points > 1 else ''}"
        if self.holds == self.points:
            return f"everywhere ({count})"
        return f"on {count} ({100 * self.share:.0f} %)" if self.holds else f"nowhere ({count})"


@dataclasses.dataclass(frozen=True)
class Verdict(Count):
    """One claim counted over one series of a map."""

    claim: spec.Claim

    def as_json(self) -> dict[str, Any]:
        c = self.claim
        return {"claim": c.text, "op": c.op, "threshold": c.threshold, "says": c.says, "holds": self.holds,
                "points": self.points, "share": _finite(self.share)}  # fmt: skip


@dataclasses.dataclass(frozen=True)
class Series:
    """The values of one series of a map (a scenario's mode ratio, or a scenario and mode)."""

    label: str
    values: tuple[float, ...]  # one per point, NaN where it has none
    points: tuple[tuple[str, ...], ...]  # each point's scenario and value of every axis (the same in every map)
    operating_point: float | None  # the value at the scenario's own values of every axis, if a point is there
    verdicts: tuple[Verdict, ...]

    @property
    def finite(self) -> list[float]:
        return [v for v in self.values if math.isfinite(v)]

    def line(self, title: str, verdict: Verdict, named: bool) -> str:
        """The verdict of one claim on this series as one line."""
        c, finite = verdict.claim, self.finite
        out = f"{title}{f' [{self.label}]' if named else ''}: {c.text}"
        out += f" ({c.says})" if c.says else ""
        out += f" holds {verdict.where}"
        if finite:
            out += f"; values {min(finite):.3g}–{max(finite):.3g}"
        if self.operating_point is not None and math.isfinite(self.operating_point):
            out += f", {self.operating_point:.3g} at the paper's operating point"
        missing = len(self.values) - len(finite)
        return out + (f"; {missing} point(s) without a value" if missing else "")

    def as_json(self) -> dict[str, Any]:
        finite = self.finite
        return {"label": self.label, "points": len(self.values), "with_value": len(finite),
                "min": min(finite, default=None), "max": max(finite, default=None),
                "operating_point": _finite(self.operating_point),
                "verdicts": [v.as_json() for v in self.verdicts]}  # fmt: skip


@dataclasses.dataclass(frozen=True)
class MapResult:
    """A drawn map and its claims' verdicts."""

    map: spec.Map
    plot: Plot
    series: tuple[Series, ...]

    def lines(self) -> list[str]:
        named = len(self.series) > 1
        return [s.line(self.map.title, v, named) for s in self.series for v in s.verdicts]

    def as_json(self, out: Path) -> dict[str, Any]:
        return {**self.map.as_json(), "figure": os.path.relpath(self.plot.path, out),
                "series": [s.as_json() for s in self.series]}  # fmt: skip


@dataclasses.dataclass(frozen=True)
class SweepMaps:
    """Everything one sweep folder gives the report."""

    folder: Path
    sweep: Mapping[str, Any]  # its sweep.json
    counts: Mapping[str, int]  # rows, ok, failed, partial
    maps: tuple[MapResult, ...]

    @property
    def name(self) -> str:
        return str(self.sweep.get("name") or self.folder.name)

    def together(self) -> tuple[str, Count] | None:
        """The claims of two or more maps at once (their text, and on how many of the points every one of
        them has a value at they all hold); None for the claims of one map, or maps that share no point
        (other scenarios)."""
        if sum(1 for m in self.maps if m.map.claims) < 2:
            return None
        claims = [(s, v.claim) for m in self.maps for s in m.series for v in s.verdicts]
        valued = [{p for p, x in zip(s.points, s.values, strict=True) if math.isfinite(x)} for s, _ in claims]
        common = set.intersection(*valued)
        if not common:
            return None
        held = [{p for p, x in zip(s.points, s.values, strict=True) if c.holds(x)} for s, c in claims]
        return " and ".join(c.text for _, c in claims), Count(len(common.intersection(*held)), len(common))

    def lines(self) -> list[str]:
        """One verdict line per claim and series, map after map, then the claims of every map at once."""
        out = [line for m in self.maps for line in m.lines()]
        both = self.together()
        if both is not None:
            out.append(f"Every claim at once ({both[0]}) holds {both[1].where}")
        return out

    def section(self) -> Section:
        """The report's section: where the numbers come from, the verdicts, the maps."""
        n = self.counts
        nominal = ", ".join(f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}"
                            for k, v in self.sweep.get("nominal", {}).items())  # fmt: skip
        source = (
            f"From {self.folder} (eaxle sweep {self.sweep.get('spec', '')}): {n['rows']} of the spec's "
            f"{self.sweep.get('points', '?')} point(s) finished, {n['ok']} ok ({n['partial']} partial), "
            f"{n['failed']} failed (not counted); code version {self.sweep.get('version', '?')}."
        )
        how = (
            "A claim is counted on every point of its map: for a mode ratio a point is a pair of runs equal "
            "but for their mode, at each value of the spec's other axes (a heatmap's cell shows the mean of "
            "the pairs in it); otherwise a run. The dashed contour (heatmaps) or dotted line (lines) marks "
            "each claim's threshold."
        )
        point = f"The paper's operating point (the scenario's own values, marked): {nominal}."
        paragraphs = [str(self.sweep.get("description", "")), source, how, point, *self.lines()]
        return Section(f"Robustness: {self.name}", paragraphs=[p for p in paragraphs if p],
                       plots=[m.plot for m in self.maps])  # fmt: skip

    def as_json(self, out: Path) -> dict[str, Any]:
        """The numbers for ``metrics.json`` (figure paths relative to the report folder ``out``)."""
        keys = ("spec", "version", "points")
        both = self.together()
        together = {"claims": both[0], "holds": both[1].holds, "points": both[1].points,
                    "share": _finite(both[1].share)} if both else None  # fmt: skip
        return {"folder": str(self.folder), "name": self.name, **{k: self.sweep.get(k) for k in keys}, **self.counts,
                "maps": [m.as_json(out) for m in self.maps], "together": together}  # fmt: skip


def _finite(x: float | None) -> float | None:
    return x if x is not None and math.isfinite(x) else None


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=1e-12)
    return str(a) == str(b)


def _at_nominal(rows: Rows, i: int) -> bool:
    """Whether row ``i`` lies at the scenario's own value of every axis."""
    return all(a in rows.nominal and _same(rows.columns[a][i], rows.nominal[a]) for a in rows.axes)


def _maps(folder: Path, sweep: Mapping[str, Any]) -> tuple[spec.Map, ...]:
    """The maps ``sweep.json`` carries, checked as the spec's ``report:`` block is."""
    where = folder / "sweep.json"

    def fail(key: str, what: str) -> spec.SpecError:
        return spec.SpecError(f"--sweep {folder}: {where.name}: {key}: {what}")

    maps = spec.parse_report(sweep.get("report"), [str(a) for a in sweep.get("axes", [])], spec.MODES, fail)
    if not maps:
        raise RobustnessError(
            f"--sweep {folder}: its spec {sweep.get('spec', '')} declares no maps; add a report: block "
            f"(src/eaxle_sweep/README.md) and rerun eaxle sweep SPEC --out {folder}, which rewrites {where.name}"
        )
    return maps


def _check_columns(rows: Rows, m: spec.Map, key: str, table: Path) -> None:
    for column in (m.x, m.y, m.metric):
        if column is not None and column not in rows.columns:
            close = difflib.get_close_matches(column, list(rows.columns), n=1)
            hint = f" (did you mean {close[0]}?)" if close else ""
            raise RobustnessError(f"{key}: {table} has no column {column!r} in its ok points{hint}")
    found = set(rows.columns.get("mode", []))
    for mode in m.ratio or ():
        if mode not in found:
            ratio, here = "/".join(m.ratio or ()), ", ".join(sorted(found))
            raise RobustnessError(f"{key}: ratio {ratio}: no ok point in mode {mode}; modes here: {here}")


def _draw(rows: Rows, m: spec.Map, key: str, out: Path) -> MapResult:
    x, y = drawn_axes(rows, m.x, m.y)
    groups = series(rows, m.metric, m.ratio)
    plot = figure(rows, x, y, m.metric, m.ratio, out, levels=[c.threshold for c in m.claims])
    plot = dataclasses.replace(plot, title=f"{m.title} ({plot.title.replace(chr(10), ' ')})")  # the report's caption
    drawn = []
    for label, items in groups.items():
        values = tuple(v for _, v in items)
        at = [v for i, v in items if _at_nominal(rows, i)]
        with_value = int(np.isfinite(values).sum())
        verdicts = tuple(Verdict(sum(1 for v in values if c.holds(v)), with_value, c) for c in m.claims)
        points = tuple(rows.point(i) for i, _ in items)
        drawn.append(Series(label, values, points, at[0] if at else None, verdicts))
    return MapResult(m, plot, tuple(drawn))


def sweep_maps(folder: Path, out: Path, taken: set[str] | None = None) -> SweepMaps:
    """The maps of the sweep results in ``folder``, drawn into ``out/figures/robustness/<the sweep's name>/``
    (numbered when the name is in ``taken``, which gets it); raises :class:`RobustnessError` with one line."""
    try:
        sweep = Store(folder).read_sweep()
        table = read(folder)
    except StoreError as exc:
        raise RobustnessError(f"--sweep {folder}: {exc}") from exc
    maps = _maps(folder, sweep)
    rows = Rows.of(table, sweep)
    status = table.column("status").to_pylist() if "status" in table.column_names else []
    partial = table.column("partial").to_pylist() if "partial" in table.column_names else [None] * len(status)
    counts = {"rows": table.num_rows, "ok": len(rows), "failed": sum(1 for s in status if s != "ok"),
              "partial": sum(1 for s, p in zip(status, partial, strict=True) if s == "ok" and p)}  # fmt: skip
    if not len(rows):
        raise RobustnessError(
            f"--sweep {folder}: no finished point with status ok in {folder / TABLE} "
            f"({counts['rows']} row(s), {counts['failed']} failed); run or finish the sweep first"
        )
    taken = set() if taken is None else taken
    slug = base = file_slug(str(sweep.get("name") or folder.name))
    number = 2
    while slug in taken:
        slug, number = f"{base}_{number}", number + 1
    taken.add(slug)
    figures = out / FIGURES / slug
    figures.mkdir(parents=True, exist_ok=True)
    results = []
    for i, m in enumerate(maps):
        key = f"--sweep {folder}: report[{i}] ({m.title})"
        _check_columns(rows, m, key, folder / TABLE)
        try:
            results.append(_draw(rows, m, key, figures))
        except PlotError as exc:
            raise RobustnessError(f"{key}: {exc}") from exc
    return SweepMaps(folder, sweep, counts, tuple(results))


def robustness(folders: Sequence[Path], out: Path) -> list[SweepMaps]:
    """The maps of every sweep folder, each sweep's figures in a folder of its own."""
    taken: set[str] = set()
    return [sweep_maps(folder, out, taken) for folder in folders]
