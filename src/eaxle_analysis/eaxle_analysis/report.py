"""The human-readable outputs: ``report.html`` (self-contained, figures embedded) and the terminal summary.

One HTML file with the PNGs inlined as data URIs: it opens in any browser, survives being mailed or
attached to a ticket, and needs no Markdown renderer for its tables. The same PNGs are written
beside it for reuse in documents.
"""

from __future__ import annotations

import base64
import dataclasses
import html
import math
from collections.abc import Callable, Mapping, Sequence
from datetime import datetime, timezone

from eaxle_analysis.metrics import RunMetrics
from eaxle_analysis.paper import CASES, ComparisonRow, case_of
from eaxle_analysis.plots import Plot
from eaxle_analysis.results import RunResult

CITATION = (
    "Liu, J.; Tian, M.; Lyu, H.; Xu, D.; Zhen, Z.; Li, D.; Hong, J.; Gao, B. A Reconfigurable Dual-Motor "
    "Compound-Planetary Electric Drive Axle for an Expanded Torque-Vectoring Envelope. "
    "Actuators 2026, 15, 268."
)
DASH = "—"
PARTIAL = " (partial)"

Getter = Callable[[RunMetrics], str]


def num(x: float | None, digits: int = 2) -> str:
    """A number with ``digits`` decimals, or a dash for none / NaN."""
    if x is None or not math.isfinite(x):
        return DASH
    return f"{x:.{digits}f}"


def _case_title(r: RunResult) -> str:
    case = case_of(r.run.info.scenario) if r.run else None
    return case.title if case else DASH


def _clutch(m: RunMetrics, name: str) -> str:
    c = next((c for c in m.clutches if c.clutch == name), None)
    if c is None:
        return DASH
    over = f", {c.over_capacity} samples over" if c.over_capacity else ""
    return f"{c.peak_abs_torque:.1f} / {c.capacity:.0f}{over}"


def _energy(m: RunMetrics, name: str) -> str:
    c = next((c for c in m.clutches if c.clutch == name), None)
    return num(c.slip_energy, 1) if c else DASH


def _gain(m: RunMetrics) -> str:
    w = m.window
    if w is None or w.delta_tw_gain is None:
        return DASH
    return f"{w.delta_tw_gain:.2f} (vs {w.baseline})" + (PARTIAL if w.partial else "")


def _coverage(m: RunMetrics) -> str:
    """How much of its evaluation window a run's data cover."""
    if m.window is not None and m.window.partial:
        (a, b), (c, d) = m.window.window, m.window.covered
        return f"PARTIAL: t ∈ [{c:.3f}, {d:.3f}] of [{a:g}, {b:g}] s"
    if m.escape is not None and m.escape.partial:
        return "PARTIAL: ends before the escape"
    return "whole" if m.window is not None or m.escape is not None else DASH


def _status(r: RunResult) -> str:
    """ok, partial, errors or truncated (the worst first)."""
    if r.run is not None and r.run.bag.truncated:
        return "truncated"
    if r.errors:
        return "errors"
    return "partial" if r.partial else "ok"


COVERAGE_ROWS: tuple[tuple[str, Getter], ...] = (("evaluation window recorded", _coverage),)

ESCAPE_ROWS: tuple[tuple[str, Getter], ...] = (
    ("escape speed v_e (m/s)", lambda m: num(m.escape.escape_speed if m.escape else None, 2)),
    ("escape time t_e (s)", lambda m: num(m.escape.escape_time if m.escape else None, 3)),
    ("largest v_x (m/s)", lambda m: num(m.escape.max_speed if m.escape else None, 2)),
    ("high-μ wheel", lambda m: m.escape.high_mu_side if m.escape else DASH),
    ("T_0 = i_w·T_m,max (N·m)", lambda m: num(m.escape.t0 if m.escape else None, 2)),
    ("peak high-μ wheel torque T_w,hi,max (N·m)", lambda m: num(m.escape.peak_high_mu_torque if m.escape else None)),
    ("peak high-μ wheel torque / T_0", lambda m: num(m.escape.peak_high_mu_ratio if m.escape else None, 3)),
    ("… at t (s)", lambda m: num(m.escape.peak_high_mu_time if m.escape else None, 3)),
    ("peak high-μ, half-shaft eq. 43 (N·m)",
     lambda m: num(m.escape.peak_high_mu_torque_shaft if m.escape else None)),
    ("low-μ wheel torque, peak (N·m)", lambda m: num(m.escape.low_mu_torque_peak if m.escape else None)),
    ("low-μ wheel torque, mean (N·m)", lambda m: num(m.escape.low_mu_torque_mean if m.escape else None)),
)  # fmt: skip

WINDOW_ROWS: tuple[tuple[str, Getter], ...] = (
    ("window t (s)", lambda m: f"[{m.window.window[0]:g}, {m.window.window[1]:g}]" if m.window else DASH),
    ("window τ (s)", lambda m: f"[{m.window.tau_window[0]:g}, {m.window.tau_window[1]:g}]" if m.window else DASH),
    ("mean |yaw-rate error| (deg/s)", lambda m: num(m.window.yaw_rate_error_mean_abs_deg_s if m.window else None)),
    ("mean yaw-rate error (deg/s)", lambda m: num(m.window.yaw_rate_error_mean_deg_s if m.window else None)),
    ("mean ΔT_w (N·m)", lambda m: num(m.window.delta_tw_mean if m.window else None, 1)),
    ("mean |ΔT_w| (N·m)", lambda m: num(m.window.delta_tw_mean_abs if m.window else None, 1)),
    ("mean ΔT_w, half-shaft (N·m)", lambda m: num(m.window.delta_tw_shaft_mean if m.window else None, 1)),
    ("mean T_Σ (N·m)", lambda m: num(m.window.t_sum_mean if m.window else None, 1)),
    ("mean T_Σ, half-shaft (N·m)", lambda m: num(m.window.t_sum_shaft_mean if m.window else None, 1)),
    ("mean α = T_Σ/T_Σ,max", lambda m: num(m.window.alpha_mean if m.window else None, 3)),
    ("min α in the window", lambda m: num(m.window.alpha_min if m.window else None, 3)),
    ("ΔT_w gain", _gain),
    ("peak-to-peak yaw-rate error (deg/s)",
     lambda m: num(m.window.yaw_rate_error_peak_to_peak_deg_s if m.window else None, 3)),
    ("sustained yaw rate |r| (deg/s)", lambda m: num(m.window.yaw_rate_mean_deg_s if m.window else None)),
    ("sustained lateral acceleration |a_y| (m/s²)",
     lambda m: num(m.window.lateral_acceleration_mean if m.window else None)),
    ("ΔT_w capacity Mode 1 at the run's T_Σ*, eq. 23 (N·m)",
     lambda m: num(m.window.delta_tw_capacity_mode1 if m.window else None, 1)),
    ("ΔT_w capacity Mode 2A at the run's T_Σ*, eq. 30 (N·m)",
     lambda m: num(m.window.delta_tw_capacity_mode2a if m.window else None, 1)),
    ("share of the window at the mode's capacity", lambda m: num(m.window.saturated_share if m.window else None, 3)),
)  # fmt: skip

COMMON_ROWS: tuple[tuple[str, Getter], ...] = (
    ("max T_m − T_lim (N·m)", lambda m: num(m.envelope.max_excess if m.envelope else None, 4)),
    ("samples over the envelope", lambda m: str(m.envelope.violations) if m.envelope else DASH),
    ("max T_m / T_lim", lambda m: num(m.envelope.max_utilization if m.envelope else None, 3)),
    ("peak |T_c1| / capacity (N·m)", lambda m: _clutch(m, "C1")),
    ("peak |T_c2| / capacity (N·m)", lambda m: _clutch(m, "C2")),
    ("slip energy C1 (J)", lambda m: _energy(m, "C1")),
    ("slip energy C2 (J)", lambda m: _energy(m, "C2")),
    ("mode changes", lambda m: str(max(len(m.timeline) - 1, 0))),
)

DEFINITIONS = (
    ("T_Σ, ΔT_w", "T_Σ = T_wL + T_wR, ΔT_w = T_wL − T_wR (eq. 54) of the wheel torques of the static mapping "
     "(eq. 15) of the realized motor and clutch torques, as the paper's model relates them at each step (§4.4); "
     "'half-shaft' rows use T_s = k_s·φ + c_s·φ̇ (eq. 43). A left turn needs ΔT_w < 0 (eq. 55)."),
    ("T_0", "i_w·T_m,max (eq. 21) of the run's axle parameters."),
    ("peak high-μ wheel torque", "largest wheel torque of the rear wheel whose tire saw the larger mean μ, over "
     "the scenario's window (Scenario I: the whole run); also divided by T_0 (paper §5.1)."),
    ("escape time t_e", "first time v_x ≥ v_e (scenario.escape_speed), linearly interpolated between samples, "
     "counted from t = 0 (paper §5.1)."),
    ("mean yaw-rate error", "sample mean over t ∈ [eval_start, eval_end] of |r_ref − r| (TvStatus.yaw_rate_error), "
     "deg/s; also the signed mean (paper §5.2, Table 4; τ = t − time_offset)."),
    ("α", "T_Σ/T_Σ,max with T_Σ,max = i_w·(T_lim(ω_mL) + T_lim(ω_mR)), the envelope at the current speeds (eq. 56)."),
    ("ΔT_w gain", "|mean ΔT_w| of the run over |mean ΔT_w| of the baseline (the Mode 1 run of the same scenario "
     "or --baseline) in the same window (abstract, §5.2)."),
    ("envelope", "largest T_m − T_lim(ω_m) of either motor and the samples with T_m > T_lim + 1e-6 N·m."),
    ("clutch capacity", "peak |T_c| against T_c,max(lock) while locked, T_c,max(slip) otherwise (eq. 41); slip "
     "energy ∫P_slip dt (eq. 48) at the end of the run."),
)  # fmt: skip

#: the CSS of an HTML report page (tables, numeric cells, problem and note boxes, figures)
PAGE_STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1250px; color: #222; }
table { border-collapse: collapse; margin: 0.6em 0 1.4em; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f1f1f1; }
td.n { text-align: right; font-variant-numeric: tabular-nums; }
.problems { background: #fff3f3; border: 1px solid #e0a0a0; padding: 0.4em 1em; }
.warnings { background: #fffbea; border: 1px solid #e0d090; padding: 0.4em 1em; font-size: 0.9em; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
.missing { color: #a33; }
"""


def html_text(text: object) -> str:
    """``str(text)`` escaped for HTML."""
    return html.escape(str(text))


def html_table(head: Sequence[str], rows: Sequence[Sequence[str]], numeric: Sequence[int] = ()) -> str:
    """An HTML table of text cells under ``head``; the columns ``numeric`` are right-aligned figures."""
    out = ["<table>", "<tr>" + "".join(f"<th>{html_text(h)}</th>" for h in head) + "</tr>"]
    for row in rows:
        cells = "".join(
            f'<td class="n">{html_text(c)}</td>' if i in numeric else f"<td>{html_text(c)}</td>"
            for i, c in enumerate(row)
        )
        out.append(f"<tr>{cells}</tr>")
    out.append("</table>")
    return "\n".join(out)


def comparison_rows(rows: Sequence[ComparisonRow]) -> list[list[str]]:
    """The paper table as text cells: case, quantity, where, paper, ours, ratio, source."""
    titles = {c.key: c.title for c in CASES}
    out = []
    for row in rows:
        n = row.number
        digits = len(n.text.partition(".")[2]) + 1 if n.value is not None else 2
        shown = f"{n.text} {n.unit}" if n.value is not None and n.unit != "1" else n.text
        out.append(
            [
                titles.get(n.case or "", "structure (eaxle_model)"),
                n.quantity,
                n.where,
                shown,
                num(row.ours, digits),
                num(row.ratio, 3),
                row.source,
            ]
        )
    return out


def _runs_table(results: Sequence[RunResult]) -> str:
    rows = []
    for r in results:
        if r.run is None or r.metrics is None:
            rows.append([r.label, str(r.path), DASH, DASH, DASH, DASH, DASH, DASH, DASH, "unreadable"])
            continue
        info, bag = r.run.info, r.run.bag
        status = _status(r)
        rows.append(
            [
                r.label,
                str(r.path),
                info.scenario_name or DASH,
                _case_title(r),
                info.mode or DASH,
                info.clutch or DASH,
                r.role or DASH,
                f"{bag.end_s:.3f}",
                f"{bag.messages_read} in {bag.read_seconds:.2f} s",
                status,
            ]
        )
    head = ["run", "file", "scenario", "paper case", "mode asked", "clutch", "stands for", "t end (s)",
            "messages read", "status"]  # fmt: skip
    return html_table(head, rows, numeric=(7,))


def _metrics_table(group: Sequence[RunResult]) -> str:
    runs = [r for r in group if r.metrics is not None]
    kinds = {r.metrics.kind for r in runs if r.metrics is not None}
    spec: list[tuple[str, Getter]] = [*COVERAGE_ROWS]
    if "escape" in kinds:
        spec += ESCAPE_ROWS
    if "window" in kinds:
        spec += WINDOW_ROWS
    spec += COMMON_ROWS
    rows = [[name, *(get(r.metrics) for r in runs if r.metrics is not None)] for name, get in spec]
    head = [
        "metric",
        *(f"{r.label} ({'Mode ' + r.role if r.role else '?'}){' — PARTIAL' if r.partial else ''}" for r in runs),
    ]
    return html_table(head, rows, numeric=tuple(range(1, len(head))))


def _timeline(r: RunResult) -> str:
    if r.metrics is None or not r.metrics.timeline:
        return "<p>no mode timeline</p>"
    rows = [
        [f"{s.start:.3f}", f"{s.end:.3f}", s.mode, s.clutch, s.state, s.fault, "yes" if s.forced else "", s.reason]
        for s in r.metrics.timeline
    ]
    head = ["from t (s)", "to t (s)", "mode", "clutch", "state", "fault", "forced", "reason"]
    return html_table(head, rows, numeric=(0, 1))


def html_figure(plot: Plot) -> str:
    """``plot``'s PNG embedded as a data URI in a ``<figure>`` captioned with its title and file name."""
    data = base64.b64encode(plot.path.read_bytes()).decode("ascii")
    return (
        f'<figure><img alt="{html_text(plot.title)}" src="data:image/png;base64,{data}">'
        f"<figcaption>{html_text(plot.title)} — {html_text(plot.path.name)}</figcaption></figure>"
    )


def html_list(cls: str, title: str, items: Sequence[str]) -> str:
    """A box of CSS class ``cls`` (``problems``, ``warnings``): a heading and a list of ``items`` ("" without items)."""
    if not items:
        return ""
    lis = "".join(f"<li>{html_text(i)}</li>" for i in items)
    return f'<div class="{cls}"><h2>{html_text(title)}</h2><ul>{lis}</ul></div>'


@dataclasses.dataclass(frozen=True)
class Section:
    """A further section of the report: title, paragraphs, tables (caption, head, rows), text, figures."""

    title: str
    paragraphs: Sequence[str] = ()
    tables: Sequence[tuple[str, Sequence[str], Sequence[Sequence[str]]]] = ()
    preformatted: str = ""
    plots: Sequence[Plot] = ()


def _section(s: Section) -> list[str]:
    parts = [f"<h2>{html_text(s.title)}</h2>", *(f"<p>{html_text(p)}</p>" for p in s.paragraphs)]
    for caption, head, rows in s.tables:
        parts += [f"<h3>{html_text(caption)}</h3>", html_table(head, rows)]
    if s.preformatted:
        parts.append(f"<pre>{html_text(s.preformatted)}</pre>")
    return parts + [html_figure(p) for p in s.plots]


def render_html(
    results: Sequence[RunResult],
    rows: Sequence[ComparisonRow],
    plots: Mapping[str, Sequence[Plot]],
    groups: Mapping[str, Sequence[RunResult]],
    errors: Sequence[str],
    partial: Sequence[str] = (),
    sections: Sequence[Section] = (),
) -> str:
    """The whole report as one HTML document (``partial``: why some metrics cover part of their window;
    ``sections``: further sections after the scenarios')."""
    stamp = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    warnings = [w for r in results if r.metrics for w in r.metrics.warnings]
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>eaxle analysis of {len(results)} run(s)</title><style>{PAGE_STYLE}</style></head><body>",
        f"<h1>eaxle: analysis of {len(results)} recorded run(s)</h1>",
        f"<p>Generated {stamp} by <code>eaxle analyze</code>. Paper: {html_text(CITATION)}</p>",
        html_list("problems", "Problems (the analysis is partial; exit status non-zero)", errors),
        html_list(
            "problems",
            "Partial runs (metrics over part of their evaluation window; exit status non-zero unless --accept-partial)",
            partial,
        ),
        "<h2>Comparison with the paper</h2>",
        "<p>Every number of the abstract and §5, the structural indices of §3.4 and the ratios of Table 3. "
        "Ours come from the runs given (matched by their scenario parameters and the mode they ran in) and, "
        "for the structure, from eaxle_model. A dash means no run of that case and mode was given.</p>",
        html_table(
            ["case", "quantity", "where", "paper", "ours", "ours / paper", "source"],
            comparison_rows(rows),
            numeric=(3, 4, 5),
        ),
        "<h2>Runs</h2>",
        _runs_table(results),
    ]
    for scenario, group in groups.items():
        parts.append(f"<h2>{html_text(scenario)}</h2>")
        parts.append(f"<p>{html_text(_case_title(group[0]))}</p>")
        parts.append(_metrics_table(group))
        parts.extend(html_figure(p) for p in plots.get(scenario, ()))
        for r in group:
            parts.append(f"<h3>Mode timeline: {html_text(r.label)}</h3>")
            parts.append(_timeline(r))
    for section in sections:
        parts.extend(_section(section))
    parts.append("<h2>Definitions</h2><dl>")
    parts.extend(f"<dt><b>{html_text(k)}</b></dt><dd>{html_text(v)}</dd>" for k, v in DEFINITIONS)
    parts.append("</dl>")
    parts.append(html_list("warnings", "Notes", warnings))
    parts.append("</body></html>")
    return "\n".join(p for p in parts if p)


# ---- terminal --------------------------------------------------------------------------------
def _text_table(head: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    widths = [max(len(str(x)) for x in col) for col in zip(head, *rows, strict=False)]
    line = "  ".join(f"{{:<{w}}}" for w in widths)
    out = [line.format(*head), line.format(*("-" * w for w in widths))]
    out += [line.format(*row) for row in rows]
    return "\n".join(s.rstrip() for s in out)


def summary_text(results: Sequence[RunResult], rows: Sequence[ComparisonRow], runs_only: bool = False) -> str:
    """The summary printed at the end: one line per run, then the paper comparison.

    ``runs_only`` keeps only the paper numbers these runs give a value for (``eaxle run``'s summary).
    """
    if runs_only:
        rows = [row for row in rows if row.ours is not None and not row.source.startswith("eaxle_model")]
    run_rows = []
    for r in results:
        m = r.metrics
        if r.run is None or m is None:
            run_rows.append([r.label, DASH, DASH, DASH, DASH, DASH, DASH, DASH, "unreadable"])
            continue
        e, w, env = m.escape, m.window, m.envelope
        mark_e = PARTIAL if e is not None and e.partial else ""
        peak = f"{num(e.peak_high_mu_torque, 1)} ({num(e.peak_high_mu_ratio, 3)} T0){mark_e}" if e else DASH
        peak_c = max((c.peak_abs_torque for c in m.clutches), default=math.nan)
        run_rows.append(
            [
                r.label,
                r.run.info.scenario_name or DASH,
                r.role or DASH,
                peak,
                num(e.escape_time, 3) + mark_e if e else DASH,
                num(w.yaw_rate_error_mean_abs_deg_s) + (PARTIAL if w.partial else "") if w else DASH,
                _gain(m) if w else DASH,
                f"{num(env.max_excess, 3)} / {env.violations}" if env else DASH,
                f"{num(peak_c, 1)} {_status(r)}",
            ]
        )
    head = ["run", "scenario", "mode", "peak T_w,hi N·m", "t_e s", "|e_r| deg/s", "ΔT_w gain",
            "T_m−T_lim / n", "max|T_c| status"]  # fmt: skip
    paper = [
        [row.number.case or "design", c[1], c[3], c[4], c[5], c[6]]
        for row, c in zip(rows, comparison_rows(rows), strict=True)
    ]
    return "\n\n".join(
        [
            "Runs",
            _text_table(head, run_rows),
            "Comparison with the paper (Liu et al., Actuators 2026, 15, 268)",
            _text_table(["case", "quantity", "paper", "ours", "ratio", "source"], paper),
        ]
    )
