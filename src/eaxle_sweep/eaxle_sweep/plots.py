"""``eaxle sweep plot``: a sweep's metrics over its axes, as PNG figures and one HTML page.

One axis (``x``): a line per scenario and mode (markers only for sampled axes), the mean over the
other axes at each value. Two axes (``x``, ``y``): a heatmap per scenario and mode (a coloured
scatter for sampled axes). ``ratio="1/2B"`` draws metric(Mode 1) / metric(Mode 2B) of the points
that differ only in their mode (e.g. the escape-time ratio of paper §5.1). The scenario's own values,
the paper's operating point, are marked (dashed line, white cross). Only points with status ``ok``
are drawn; the page lists the others with their errors, and the partial points (drawn) with why.

Figures and the page are drawn with ``eaxle analyze``'s public helpers (``eaxle_analysis.plots.figure_grid``,
``save_plot``, ``file_slug``; ``eaxle_analysis.report.PAGE_STYLE``, ``html_table``, ``html_figure`` …).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
from matplotlib.axes import Axes

from eaxle_analysis.plots import Plot, figure_grid, file_slug, save_plot
from eaxle_analysis.report import CITATION, PAGE_STYLE, PARTIAL, html_figure, html_list, html_table, html_text, num
from eaxle_params.schema import ParameterError

#: an axis with more distinct values than this is drawn as a scatter (a sampled axis)
GRID_MAX = 25
#: the metrics drawn when none is asked for, by kind of run
DEFAULT_METRICS = {
    "escape": ("escape.escape_time", "escape.peak_high_mu_ratio"),
    "window": ("window.yaw_rate_error_mean_abs_deg_s", "window.delta_tw_mean_abs", "window.alpha_mean"),
}
#: columns that are not metrics
_NOT_METRICS = {"key", "scenario", "mode", "clutch", "status", "error", "partial", "partial_reasons", "version",
                "parameters", "stop_reason"}  # fmt: skip


class PlotError(ParameterError):
    """A plot cannot be drawn as asked; the message says what is available."""


@dataclasses.dataclass(frozen=True)
class Rows:
    """The finished points of a sweep as plain columns."""

    columns: dict[str, list[Any]]
    axes: tuple[str, ...]  # the spec's axes, in order
    nominal: Mapping[str, Any]  # the operating point's value of each axis

    @classmethod
    def of(cls, table: pa.Table, sweep: Mapping[str, Any]) -> Rows:
        cols = {name: table.column(name).to_pylist() for name in table.column_names}
        ok = [i for i, s in enumerate(cols.get("status", [])) if s == "ok"]
        cols = {name: [values[i] for i in ok] for name, values in cols.items()}
        return cls(cols, tuple(sweep.get("axes", ())), dict(sweep.get("nominal", {})))

    def point(self, i: int) -> tuple[str, ...]:
        """Row ``i``'s point as maps pair modes: its scenario and its value of every axis."""
        cols = self.columns
        return (str(cols["scenario"][i]), *(str(cols[x][i]) for x in self.axes))

    def __len__(self) -> int:
        return len(self.columns.get("key", []))

    def metric_names(self) -> list[str]:
        """Numeric columns other than the axes and the parameters."""
        out = []
        for name, values in self.columns.items():
            if name in _NOT_METRICS or name in self.axes or name.startswith("design."):
                continue
            if any(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
                out.append(name)
        return out

    def metric(self, name: str) -> str:
        """The column ``name`` stands for: itself, or the one metric ending in ``.name``."""
        names = self.metric_names()
        if name in names:
            return name
        matches = [n for n in names if n.endswith("." + name)]
        if len(matches) == 1:
            return matches[0]
        shown = ", ".join(matches or names)
        raise PlotError(f"--metric {name}: {'ambiguous' if matches else 'no such metric'}; one of {shown}")

    def axis(self, name: str, option: str) -> str:
        """The column ``name`` (an axis of the spec or a ``design.*`` column), checked."""
        if name in self.columns and (name in self.axes or name.startswith("design.")):
            return name
        allowed = [*self.axes, *(n for n in self.columns if n.startswith("design."))]
        raise PlotError(f"{option} {name}: not an axis of this sweep; one of {', '.join(allowed)}")

    def default_metrics(self) -> list[str]:
        kinds = {k for k in self.columns.get("kind", []) if k}
        return [m for k in sorted(kinds) for m in DEFAULT_METRICS.get(k, ()) if m in self.columns]


def _numeric(values: Sequence[Any]) -> tuple[np.ndarray, list[str] | None]:
    """Axis values as numbers, or as category positions with their labels."""
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return np.asarray(values, dtype=float), None
    labels = sorted({str(v) for v in values})
    return np.asarray([labels.index(str(v)) for v in values], dtype=float), labels


def _value(x: Any) -> float:
    return float(x) if isinstance(x, (int, float)) and not isinstance(x, bool) else math.nan


def _mean(values: Sequence[float]) -> float:
    """The mean of the finite ``values``; NaN (without numpy's warning) when there is none."""
    finite = [v for v in values if math.isfinite(v)]
    return sum(finite) / len(finite) if finite else math.nan


def _with_values(out: dict[str, list[tuple[int, float]]], none: str) -> dict[str, list[tuple[int, float]]]:
    """The series with a finite value (runs without the metric left out); PlotError ``none`` if none is left."""
    drawn = {k: v for k, v in out.items() if any(math.isfinite(x) for _, x in v)}
    if not drawn:
        raise PlotError(none)
    return drawn


def _ratio_rows(rows: Rows, metric: str, ratio: tuple[str, str]) -> dict[str, list[tuple[int, float]]]:
    """(row of the A point, metric(A)/metric(B)) per scenario, pairing points equal but for the mode."""
    cols = rows.columns
    a, b = ratio
    found = set(cols.get("mode", []))
    for m in (a, b):
        if m not in found:
            raise PlotError(f"--ratio {a}/{b}: no finished point in mode {m}; modes here: {', '.join(sorted(found))}")
    by: dict[tuple[Any, ...], dict[str, list[float]]] = {}
    first: dict[tuple[Any, ...], int] = {}
    for i in range(len(rows)):
        group = rows.point(i)
        by.setdefault(group, {}).setdefault(cols["mode"][i], []).append(_value(cols[metric][i]))
        if cols["mode"][i] == a:
            first.setdefault(group, i)
    out: dict[str, list[tuple[int, float]]] = {}
    for group, modes in by.items():
        if a in modes and b in modes:
            den = _mean(modes[b])
            value = _mean(modes[a]) / den if den else math.nan
            out.setdefault(f"{group[0]}, {a}/{b}", []).append((first[group], value))
    if not out:
        raise PlotError(f"--ratio {a}/{b}: no point has both modes with the same parameters")
    return _with_values(out, f"--metric {metric}: no pair of finished points has it (every run partial or failed?)")


def series(rows: Rows, metric: str, ratio: tuple[str, str] | None) -> dict[str, list[tuple[int, float]]]:
    """(row index, value) per series: a scenario and mode, or a scenario's mode ratio (the row of its mode A point)."""
    if ratio is not None:
        return _ratio_rows(rows, metric, ratio)
    cols = rows.columns
    out: dict[str, list[tuple[int, float]]] = {}
    for i in range(len(rows)):
        clutch = f" ({cols['clutch'][i]})" if cols["clutch"][i] else ""
        label = f"{cols['scenario'][i]}, mode {cols['mode'][i]}{clutch}"
        out.setdefault(label, []).append((i, _value(cols[metric][i])))
    return dict(sorted(_with_values(out, f"--metric {metric}: no finished point has it").items()))


def _mark_x(ax: Axes, rows: Rows, x: str, labels: list[str] | None) -> None:
    x0 = rows.nominal.get(x)
    pos = _position(x0, labels)
    if pos is not None:
        shown = f"{x0:.4g}" if isinstance(x0, float) else x0
        ax.axvline(pos, color="k", ls="--", lw=1, label=f"paper's operating point ({x} = {shown})")


def _ticks(ax: Axes, labels: list[str] | None, which: str) -> None:
    if labels is None:
        return
    if which == "x":
        ax.set_xticks(range(len(labels)), labels, rotation=30, ha="right", fontsize="small")
    else:
        ax.set_yticks(range(len(labels)), labels, fontsize="small")


def _title(metric: str, ratio: tuple[str, str] | None) -> str:
    return f"{metric}: Mode {ratio[0]} / Mode {ratio[1]}" if ratio else metric


def _others(rows: Rows, used: Sequence[str]) -> str:
    covered = {*used, *(["axle.teeth"] if any(u.startswith("design.") for u in used) else [])}  # λ of a tooth set
    rest = [a for a in rows.axes if a not in covered and len({str(v) for v in rows.columns[a]}) > 1]
    return f"\n(mean over {', '.join(rest)})" if rest else ""


def figure_lines(
    rows: Rows, x: str, metric: str, ratio: tuple[str, str] | None, path: Path, levels: Sequence[float] = ()
) -> Plot:
    """``metric`` (or its mode ratio) over axis ``x``: a line per series, the operating point marked, a
    dotted line at each of ``levels`` (a claim's threshold)."""
    groups = series(rows, metric, ratio)
    xs, labels = _numeric(rows.columns[x])
    title = _title(metric, ratio) + f"\nover {x}" + _others(rows, [x])
    fig, (ax,) = figure_grid(1, 1, title, height=4.2)
    for label, items in groups.items():
        px = np.array([xs[i] for i, _ in items])
        py = np.array([v for _, v in items])
        uniq = np.unique(px)
        if len(uniq) > GRID_MAX:
            ax.plot(px, py, "o", ms=3, label=label)
            continue
        means = [_mean(py[px == u].tolist()) for u in uniq]
        ax.plot(uniq, means, "o-", label=label)
    _mark_x(ax, rows, x, labels)
    for level in levels:
        ax.axhline(level, color="0.3", ls=":", lw=1.2, label=f"threshold {level:g}")
    _ticks(ax, labels, "x")
    ax.set(xlabel=x, ylabel=_title(metric, ratio))
    return save_plot(fig, path, title)


def figure_heatmap(
    rows: Rows, x: str, y: str, metric: str, ratio: tuple[str, str] | None, path: Path, levels: Sequence[float] = ()
) -> Plot:
    """``metric`` (or its mode ratio) over axes ``x`` × ``y``: a heatmap per series, the operating point
    marked, the contour of each of ``levels`` (a claim's threshold) through the cells' values."""
    groups = series(rows, metric, ratio)
    xs, xlabels = _numeric(rows.columns[x])
    ys, ylabels = _numeric(rows.columns[y])
    title = _title(metric, ratio) + f"\nover {x} × {y}" + _others(rows, [x, y])
    fig, axes = figure_grid(1, len(groups), title, height=4.6)
    x0, y0 = rows.nominal.get(x), rows.nominal.get(y)
    every = np.array([v for items in groups.values() for _, v in items])
    finite = every[np.isfinite(every)]
    vmin, vmax = float(finite.min()), float(finite.max())  # one colour scale for every panel
    for ax, (label, items) in zip(axes, groups.items(), strict=True):
        px = np.array([xs[i] for i, _ in items])
        py = np.array([ys[i] for i, _ in items])
        pv = np.array([v for _, v in items])
        ux, uy = np.unique(px), np.unique(py)
        art: Any
        if len(ux) > GRID_MAX or len(uy) > GRID_MAX:
            art = ax.scatter(px, py, c=pv, s=30, cmap="viridis", vmin=vmin, vmax=vmax)
        else:
            grid = np.full((len(uy), len(ux)), np.nan)
            for j, yy in enumerate(uy):
                for k, xx in enumerate(ux):
                    grid[j, k] = _mean(pv[(px == xx) & (py == yy)].tolist())
            art = ax.pcolormesh(_edges(ux), _edges(uy), grid, cmap="viridis", shading="flat", vmin=vmin, vmax=vmax)
            for j, yy in enumerate(uy):
                for k, xx in enumerate(ux):
                    if np.isfinite(grid[j, k]):
                        light = art.norm(grid[j, k]) > 0.6  # viridis turns yellow: dark text there
                        ax.text(xx, yy, f"{grid[j, k]:.3g}", ha="center", va="center", fontsize="x-small",
                                color="k" if light else "w")  # fmt: skip
            _contours(ax, ux, uy, grid, levels)
        fig.colorbar(art, ax=ax, label=_title(metric, ratio))
        mx = _position(x0, xlabels)
        my = _position(y0, ylabels)
        if mx is not None and my is not None:
            ax.plot([mx], [my], "x", color="w", ms=12, mew=3)
            ax.plot([mx], [my], "x", color="r", ms=10, mew=1.5, label="paper's operating point")
        _ticks(ax, xlabels, "x")
        _ticks(ax, ylabels, "y")
        ax.set(title=label, xlabel=x, ylabel=y)
    return save_plot(fig, path, title)


def _contours(ax: Axes, ux: np.ndarray, uy: np.ndarray, grid: np.ndarray, levels: Sequence[float]) -> None:
    """The lines where the cell values cross each of ``levels`` (those inside the values' range)."""
    finite = grid[np.isfinite(grid)]
    inside = sorted(v for v in levels if finite.size and finite.min() < v < finite.max())
    if not inside or len(ux) < 2 or len(uy) < 2:
        return
    lines = ax.contour(ux, uy, grid, levels=inside, colors="r", linewidths=1.5, linestyles="--")
    ax.clabel(lines, fmt=lambda v: f"{v:g}", fontsize="small")


def _edges(centres: np.ndarray) -> np.ndarray:
    """Cell edges around sorted centres (half-way between neighbours)."""
    if len(centres) == 1:
        return np.array([centres[0] - 0.5, centres[0] + 0.5])
    mid = (centres[1:] + centres[:-1]) / 2.0
    return np.concatenate([[2 * centres[0] - mid[0]], mid, [2 * centres[-1] - mid[-1]]])


def _position(value: Any, labels: list[str] | None) -> float | None:
    if value is None:
        return None
    if labels is not None:
        return float(labels.index(str(value))) if str(value) in labels else None
    v = _value(value)
    return v if math.isfinite(v) else None


def parse_ratio(text: str | None) -> tuple[str, str] | None:
    """``"1/2B"`` → ("1", "2B")."""
    if text is None:
        return None
    a, sep, b = text.partition("/")
    if not sep or not a.strip() or not b.strip():
        raise PlotError(f"--ratio {text!r}: give two modes as A/B, e.g. 1/2B")
    return a.strip(), b.strip()


def figure(
    rows: Rows,
    x: str,
    y: str | None,
    metric: str,
    ratio: tuple[str, str] | None,
    out: Path,
    levels: Sequence[float] = (),
) -> Plot:
    """``metric`` (or its mode ratio) over ``x`` (lines) or ``x`` × ``y`` (heatmaps), as ``out/<what>.png``."""
    what = f"{metric}{'_ratio_' + ratio[0] + '_' + ratio[1] if ratio else ''}_over_{x}{'_' + y if y else ''}"
    path = out / f"{file_slug(what)}.png"
    if y is not None:
        return figure_heatmap(rows, x, y, metric, ratio, path, levels)
    return figure_lines(rows, x, metric, ratio, path, levels)


def drawn_axes(rows: Rows, x: str | None, y: str | None) -> tuple[str, str | None]:
    """The columns along x and y: the spec's first (and second) axis when none is given, a tooth set over its λ."""
    if y is not None and x is None:
        raise PlotError("--y needs --x")
    if x is None:
        if not rows.axes:
            raise PlotError("the sweep has no axes; give --x design.lambda or another column")
        x = rows.axes[0]
        y = rows.axes[1] if len(rows.axes) > 1 else None
    x = rows.axis(x, "--x")
    if x == "axle.teeth" and "design.lambda" in rows.columns:
        x = "design.lambda"  # tooth sets are drawn over their λ
    return x, rows.axis(y, "--y") if y is not None else None


@dataclasses.dataclass(frozen=True)
class Page:
    """What :func:`plot_sweep` wrote."""

    plots: tuple[Plot, ...]
    html: Path


def plot_sweep(
    table: pa.Table,
    sweep: Mapping[str, Any],
    out: Path,
    x: str | None = None,
    y: str | None = None,
    metrics: Sequence[str] = (),
    ratio: str | None = None,
) -> Page:
    """Draw the sweep's figures into ``out`` and write ``out/report.html``."""
    rows = Rows.of(table, sweep)
    if not len(rows):
        raise PlotError("no finished point with status ok to plot")
    x, y = drawn_axes(rows, x, y)
    names = [rows.metric(m) for m in metrics] or rows.default_metrics() or rows.metric_names()[:1]
    pair = parse_ratio(ratio)
    out.mkdir(parents=True, exist_ok=True)
    plots = [figure(rows, x, y, m, pair, out) for m in names]
    html = out / "report.html"
    html.write_text(render_html(table, sweep, plots, [x, *([y] if y else []), *names]), encoding="utf-8")
    return Page(tuple(plots), html)


def render_html(table: pa.Table, sweep: Mapping[str, Any], plots: Sequence[Plot], shown: Sequence[str]) -> str:
    """The sweep page: what was swept, the figures, every point with the columns drawn, the failures and
    the partial points."""
    cols = {n: table.column(n).to_pylist() for n in table.column_names}
    n = table.num_rows
    status = cols.get("status", [None] * n)
    failed = [f"{cols['key'][i]} ({cols['scenario'][i]}, mode {cols['mode'][i]}): {cols['error'][i]}"
              for i in range(n) if status[i] != "ok"]  # fmt: skip
    partial = cols.get("partial", [None] * n)
    partly = [f"{cols['key'][i]} ({cols['scenario'][i]}, mode {cols['mode'][i]}): {cols['partial_reasons'][i]}"
              for i in range(n) if status[i] == "ok" and partial[i]]  # fmt: skip
    columns = dict.fromkeys([*sweep.get("axes", ()), *shown])  # the spec's axes, then what was drawn, once each
    head = ["key", "scenario", "mode", "clutch", *[c for c in columns if c in cols], "status"]

    def cell(name: str, i: int) -> str:
        v = cols[name][i]
        if name == "status" and partial[i]:
            return f"{v}{PARTIAL}"
        return num(v, 4) if isinstance(v, float) else "—" if v is None else str(v)

    body = [[cell(h, i) for h in head] for i in range(n)]
    stamp = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    nominal = ", ".join(f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}"
                        for k, v in sweep.get("nominal", {}).items())  # fmt: skip
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>eaxle sweep {html_text(sweep.get('name', ''))}</title><style>{PAGE_STYLE}</style></head><body>",
        f"<h1>eaxle sweep: {html_text(sweep.get('name', ''))}</h1>",
        f"<p>{html_text(sweep.get('description', ''))}</p>",
        f"<p>Generated {stamp} by <code>eaxle sweep plot</code> from {html_text(sweep.get('spec', ''))}: {n} point(s), "
        f"{n - len(failed)} ok ({len(partly)} partial), {len(failed)} failed; "
        f"code version {html_text(sweep.get('version', ''))}. "
        f"Paper: {html_text(CITATION)}</p>",
        "<p>The paper's operating point (the scenario's own values, marked in every figure): "
        f"{html_text(nominal)}.</p>",
        html_list("problems", "Failed points (not drawn)", failed),
        html_list("warnings", "Partial points (drawn: their metrics cover part of their evaluation window)", partly),
        *(html_figure(p) for p in plots),
        "<h2>Points</h2>",
        html_table(head, body, numeric=tuple(range(4, len(head) - 1))),
        "</body></html>",
    ]
    return "\n".join(p for p in parts if p)
