"""The paper's run figures drawn from recorded runs, runs of one scenario overlaid.

Scenario I: Fig. 10 (speed with v_e; high-μ wheel torque / T_0 with A = 1 and A = 1 + λ; rear
longitudinal tire forces; wheel torques with T_0 and (1 + λ)·T_0) and Fig. 11 (motor torques and
limits). Scenario II: Fig. 12 (steering and speed), Fig. 13 (yaw rate against the reference),
Fig. 16 (ΔT_w and T_Σ), Fig. 21 (motor torques and the envelope); Scenario II figures run on
τ = t − time_offset with the evaluation window shaded and the step instant dashed, as the paper
draws them. Every scenario also gets the clutch torques against their capacity, the clutch packs'
temperatures against the supervisor's limit, and the run's (T_Σ, ΔT_w) trajectory over the Mode 1
and Mode 2A feasible sets of Fig. 7.

matplotlib's object API only (no pyplot): headless everywhere.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.typing import NDArray

from eaxle_analysis.design_figures import draw_boundaries
from eaxle_analysis.results import RunResult
from eaxle_analysis.run import Run
from eaxle_analysis.runinfo import thermal_limits
from eaxle_analysis.signals import ClutchTemperatureSignals, MissingData
from eaxle_analysis.timeseries import window_mask
from eaxle_model.boundaries import mode2a_knee

DPI = 110
_ROLE_COLORS = {"1": "tab:blue", "2A": "tab:red", "2B": "m", "3": "tab:purple"}
_SPARE_COLORS = ("tab:green", "tab:orange", "tab:brown", "tab:olive", "tab:cyan", "tab:gray", "tab:pink")


@dataclasses.dataclass(frozen=True)
class Trace:
    """One run as it is drawn: its data, colour and legend label."""

    run: Run
    color: str
    label: str
    kind: str | None

    def time(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        """The figure's time axis: τ = t − time_offset for Scenario II, t otherwise."""
        return t - self.run.info.scenario.offset if self.kind == "window" else t


@dataclasses.dataclass(frozen=True)
class Plot:
    """A written figure and what it shows."""

    path: Path
    title: str


def traces(group: Sequence[RunResult]) -> list[Trace]:
    """Colours by the paper mode each run stands for (Mode 1 blue, coupled red/magenta), labels with the mode."""
    used: set[str] = set()
    out: list[Trace] = []
    for r in group:
        if r.run is None or r.metrics is None:
            continue
        color = _ROLE_COLORS.get(r.role or "")
        if color is None or color in used:
            free = [c for c in _SPARE_COLORS if c not in used]
            color = free[0] if free else _SPARE_COLORS[len(out) % len(_SPARE_COLORS)]
        used.add(color)
        clutch = f", {r.run.info.clutch}" if r.run.info.clutch else ""
        mode = f"Mode {r.role}{clutch}" if r.role else "mode ?"
        if r.run.info.mode == "auto":
            mode = f"auto → {mode}"
        out.append(Trace(r.run, color, f"{mode} ({r.label})", r.metrics.kind))
    return out


def figure_grid(rows: int, cols: int, title: str, height: float = 3.4) -> tuple[Figure, list[Axes]]:
    """A titled figure of ``rows`` × ``cols`` panels, 6 in wide and ``height`` in tall each; its axes row by row."""
    fig = Figure(figsize=(6.0 * cols, height * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False)
    fig.suptitle(title)
    return fig, list(axes.flat)


def save_plot(fig: Figure, path: Path, title: str) -> Plot:
    """Grid and legend on every panel, then ``fig`` written as a PNG to ``path``; the :class:`Plot` for a report."""
    for ax in fig.axes:
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize="small")
    fig.savefig(path, dpi=DPI)
    return Plot(path, title)


def _marks(ax: Axes, tr: Trace) -> None:
    """Scenario II: the evaluation window shaded and the step instant dashed (τ axis)."""
    scen = tr.run.info.scenario
    if tr.kind != "window":
        return
    if scen.window is not None:
        a, b = tr.time(np.asarray(scen.window))
        ax.axvspan(a, b, color="0.88", zorder=0)
    if scen.steer_start is not None:
        ax.axvline(scen.steer_start - scen.offset, color="k", ls="--", lw=0.8)


def _time_label(kind: str | None, trs: Sequence[Trace]) -> str:
    if kind == "window" and trs:
        off = trs[0].run.info.scenario.offset
        return f"τ = t − {off:g} s (s)" if off else "t (s)"
    return "t (s)"


# ---- Scenario I -------------------------------------------------------------------------------
def figure_escape(trs: Sequence[Trace], path: Path) -> Plot | None:
    """Paper Fig. 10: (a) v_x with v_e, (b) T_w,hi/T_0 with A = 1, 1 + λ, (c) rear F_x, (d) wheel torques."""
    usable = [tr for tr in trs if tr.run.axle is not None and tr.run.vehicle is not None]
    if not usable:
        return None
    fig, (a, b, c, d) = figure_grid(2, 2, "Scenario I: split-μ escape (paper Fig. 10)")
    first = usable[0].run
    t_0 = first.info.axle.t0
    lam = first.info.axle.ratios.lam
    v_e = first.info.scenario.escape_speed
    for tr in usable:
        ax_s, veh = tr.run.axle, tr.run.vehicle
        assert ax_s is not None and veh is not None
        left_high = float(np.mean(veh.mu_rl)) >= float(np.mean(veh.mu_rr))
        hi, lo = (ax_s.wheel_torque_left, ax_s.wheel_torque_right)
        hi_shaft = ax_s.shaft_torque_left
        fx_hi, fx_lo = veh.fx_rl, veh.fx_rr
        if not left_high:
            hi, lo, hi_shaft, fx_hi, fx_lo = lo, hi, ax_s.shaft_torque_right, fx_lo, fx_hi
        a.plot(veh.t, veh.vx, color=tr.color, label=tr.label)
        b.plot(ax_s.t, hi / t_0, color=tr.color, label=tr.label)
        c.plot(veh.t, fx_hi, color=tr.color, label=f"high μ, {tr.label}")
        c.plot(veh.t, fx_lo, color=tr.color, ls=":", label=f"low μ, {tr.label}")
        d.plot(ax_s.t, hi, color=tr.color, label=f"high μ, {tr.label}")
        d.plot(ax_s.t, hi_shaft, color=tr.color, lw=0.7, ls="-.", alpha=0.7, label="high μ, half-shaft (eq. 43)")
        d.plot(ax_s.t, lo, color=tr.color, ls=":", label="low μ")
    if v_e:
        a.axhline(v_e, color="k", ls="--", lw=1, label=f"v_th = v_e = {v_e:g} m/s")
    b.axhline(1.0, color="0.5", ls="--", lw=1, label="A = 1")
    b.axhline(1.0 + lam, color="m", ls="--", lw=1, label=f"A = 1 + λ = {1 + lam:.2f}")
    d.axhline(t_0, color="0.5", ls="--", lw=1, label=f"T_0 = {t_0:.1f} N·m")
    d.axhline((1.0 + lam) * t_0, color="m", ls="--", lw=1, label=f"(1 + λ)·T_0 = {(1 + lam) * t_0:.1f} N·m")
    a.set(title="(a) longitudinal speed", xlabel="t (s)", ylabel="v_x (m/s)")
    b.set(title="(b) normalized high-μ wheel torque", xlabel="t (s)", ylabel="T_w,hi / T_0")
    c.set(title="(c) rear longitudinal tire forces", xlabel="t (s)", ylabel="F_x (N)")
    d.set(title="(d) rear wheel torques", xlabel="t (s)", ylabel="T_w (N·m)")
    return save_plot(fig, path, "Scenario I responses (Fig. 10)")


# ---- both scenarios ---------------------------------------------------------------------------
def figure_motors(trs: Sequence[Trace], path: Path, title: str) -> Plot | None:
    """Paper Figs. 11/21: each motor's realized torque against its envelope T_lim(ω_m)."""
    usable = [tr for tr in trs if tr.run.axle is not None]
    if not usable:
        return None
    fig, (left, right) = figure_grid(1, 2, title)
    for tr in usable:
        ax_s = tr.run.axle
        assert ax_s is not None
        t = tr.time(ax_s.t)
        for ax, torque, limit in (
            (left, ax_s.motor_torque_left, ax_s.motor_torque_limit_left),
            (right, ax_s.motor_torque_right, ax_s.motor_torque_limit_right),
        ):
            ax.plot(t, torque, color=tr.color, label=tr.label)
            ax.plot(t, limit, color=tr.color, ls="--", lw=1, label="T_lim(ω_m)")
            _marks(ax, tr)
    kind = usable[0].kind
    left.set(title="left motor", xlabel=_time_label(kind, usable), ylabel="T_mL (N·m)")
    right.set(title="right motor", xlabel=_time_label(kind, usable), ylabel="T_mR (N·m)")
    return save_plot(fig, path, title)


def figure_clutches(trs: Sequence[Trace], path: Path) -> Plot | None:
    """|T_c| of C1 and C2 against the slip and lock capacities (eq. 41)."""
    usable = [tr for tr in trs if tr.run.axle is not None]
    if not usable:
        return None
    fig, (c1, c2) = figure_grid(1, 2, "Clutch torques against their capacity")
    for tr in usable:
        ax_s = tr.run.axle
        assert ax_s is not None
        t = tr.time(ax_s.t)
        c1.plot(t, np.abs(ax_s.clutch_torque_c1), color=tr.color, label=tr.label)
        c2.plot(t, np.abs(ax_s.clutch_torque_c2), color=tr.color, label=tr.label)
        _marks(c1, tr)
        _marks(c2, tr)
    cap = usable[0].run.info.axle.clutch
    for ax, name in ((c1, "C1 (d_L ↔ o_R)"), (c2, "C2 (d_R ↔ o_L)")):
        ax.axhline(cap.capacity_slip, color="k", ls="--", lw=1, label=f"T_c,max(slip) = {cap.capacity_slip:g} N·m")
        if cap.capacity_lock != cap.capacity_slip:
            ax.axhline(cap.capacity_lock, color="0.4", ls=":", lw=1, label=f"T_c,max(lock) = {cap.capacity_lock:g}")
        ax.set(title=name, xlabel=_time_label(usable[0].kind, usable), ylabel="|T_c| (N·m)")
    return save_plot(fig, path, "Clutch torques against capacity (eq. 41)")


def figure_clutch_temperatures(trs: Sequence[Trace], path: Path) -> Plot | None:
    """The packs' temperatures of C1 and C2 over time against the supervisor's limit, leave and resume temperatures
    (the first run's ``thermal.*`` parameters); runs recorded without the temperatures are left out."""
    usable = []
    for tr in trs:
        try:
            usable.append((tr, ClutchTemperatureSignals.from_tables(tr.run.bag.tables)))
        except MissingData:
            continue
    if not usable:
        return None
    fig, (c1, c2) = figure_grid(1, 2, "Clutch pack temperatures")
    for tr, temp in usable:
        t = tr.time(temp.t)
        c1.plot(t, temp.clutch_temperature_c1, color=tr.color, label=tr.label)
        c2.plot(t, temp.clutch_temperature_c2, color=tr.color, label=tr.label)
        _marks(c1, tr)
        _marks(c2, tr)
    limits = thermal_limits(usable[0][0].run.info.parameters)
    for ax, name in ((c1, "C1 (d_L ↔ o_R)"), (c2, "C2 (d_R ↔ o_L)")):
        if limits is not None:
            ax.axhline(limits.limit, color="k", lw=1.2, label=f"limit {limits.limit:g} °C")
            ax.axhline(limits.leave, color="k", ls="--", lw=1, label=f"2A left from {limits.leave:g} °C")
            ax.axhline(limits.resume, color="0.4", ls=":", lw=1, label=f"2A resumes below {limits.resume:g} °C")
        ax.set(title=name, xlabel=_time_label(usable[0][0].kind, [u[0] for u in usable]), ylabel="temperature (°C)")
    title = "Clutch pack temperatures" + ("" if limits else " (the runs carry no supervisor limit)")
    return save_plot(fig, path, title)


def figure_boundary(trs: Sequence[Trace], path: Path) -> Plot | None:
    """The runs' (T_Σ, ΔT_w) over the Mode 1 and Mode 2A feasible sets (paper Fig. 7, eqs. 23, 30)."""
    usable = [tr for tr in trs if tr.run.axle is not None]
    if not usable:
        return None
    fig = Figure(figsize=(8.0, 5.6), layout="constrained")
    ax = fig.subplots()
    axle = usable[0].run.info.axle
    draw_boundaries(ax, axle.t0, axle.ratios, axle.clutch.capacity_slip)
    reach = 1.05 * mode2a_knee(axle.t0, axle.ratios)  # the whole Mode 2A set stays in view
    lo, hi = -reach, reach
    for tr in usable:
        ax_s = tr.run.axle
        assert ax_s is not None
        t_sum, dtw = ax_s.sum_difference()
        ax.plot(t_sum, dtw, color=tr.color, lw=0.6, alpha=0.5)
        scen = tr.run.info.scenario
        if tr.kind == "window" and scen.window is not None:
            sel = window_mask(ax_s.t, *scen.window)
            ax.plot(t_sum[sel], dtw[sel], ".", color=tr.color, ms=5, zorder=3, label=f"{tr.label}, window")
        else:
            ax.plot(t_sum[-1:], dtw[-1:], "o", color=tr.color, zorder=3, label=f"{tr.label}, end")
        lo, hi = min(lo, float(np.min(dtw))), max(hi, float(np.max(dtw)))
    ax.set_ylim(1.1 * lo, 1.1 * hi)
    ax.set_title("Run trajectories over the feasible (T_Σ, ΔT_w) sets (paper Fig. 7; ΔT_w < 0 turns left)")
    return save_plot(fig, path, "(T_Σ, ΔT_w) trajectory over the Mode 1 / 2A boundaries (Fig. 7)")


# ---- Scenario II ------------------------------------------------------------------------------
def figure_inputs(trs: Sequence[Trace], path: Path) -> Plot | None:
    """Paper Fig. 12: (a) front steering angle, (b) longitudinal speed."""
    usable = [tr for tr in trs if tr.run.vehicle is not None]
    if not usable:
        return None
    fig, (a, b) = figure_grid(1, 2, "Scenario II: steering input and speed (paper Fig. 12)")
    for tr in usable:
        veh = tr.run.vehicle
        assert veh is not None
        drv = tr.run.driver
        steer_t, steer = (drv.t, drv.steer_angle) if drv is not None else (veh.t, veh.steer_angle)
        a.plot(tr.time(steer_t), np.degrees(steer), color=tr.color, label=tr.label)
        b.plot(tr.time(veh.t), veh.vx * 3.6, color=tr.color, label=tr.label)
        _marks(a, tr)
        _marks(b, tr)
    x = _time_label("window", usable)
    a.set(title="(a) front steering angle δ_f", xlabel=x, ylabel="δ_f (deg)")
    b.set(title="(b) longitudinal speed", xlabel=x, ylabel="v_x (km/h)")
    return save_plot(fig, path, "Scenario II steering and speed (Fig. 12)")


def figure_yaw_rate(trs: Sequence[Trace], path: Path) -> Plot | None:
    """Paper Fig. 13: measured yaw rate against the reference, and the tracking error."""
    usable = [tr for tr in trs if tr.run.vehicle is not None and tr.run.tv is not None]
    if not usable:
        return None
    fig, (a, b) = figure_grid(1, 2, "Scenario II: yaw-rate tracking (paper Fig. 13)")
    for tr in usable:
        veh, tv = tr.run.vehicle, tr.run.tv
        assert veh is not None and tv is not None
        a.plot(tr.time(veh.t), np.degrees(veh.yaw_rate), color=tr.color, label=f"r, {tr.label}")
        a.plot(tr.time(tv.t), np.degrees(tv.yaw_rate_ref), color=tr.color, ls="--", lw=1, label="r_ref")
        b.plot(tr.time(tv.t), np.degrees(tv.yaw_rate_error), color=tr.color, label=tr.label)
        _marks(a, tr)
        _marks(b, tr)
    x = _time_label("window", usable)
    a.set(title="(a) yaw rate and reference", xlabel=x, ylabel="r (deg/s)")
    b.set(title="(b) error r_ref − r", xlabel=x, ylabel="e_r (deg/s)")
    return save_plot(fig, path, "Scenario II yaw-rate tracking (Fig. 13)")


def figure_wheel_torques(trs: Sequence[Trace], path: Path) -> Plot | None:
    """Paper Figs. 16–20: ΔT_w = T_wL − T_wR and T_Σ = T_wL + T_wR (eq. 54)."""
    usable = [tr for tr in trs if tr.run.axle is not None]
    if not usable:
        return None
    fig, (a, b) = figure_grid(1, 2, "Scenario II: differential and total wheel torque (paper Figs. 16–20)")
    for tr in usable:
        ax_s = tr.run.axle
        assert ax_s is not None
        t = tr.time(ax_s.t)
        t_sum, dtw = ax_s.sum_difference()
        t_sum_s, dtw_s = ax_s.sum_difference_shaft()
        a.plot(t, dtw, color=tr.color, label=tr.label)
        a.plot(t, dtw_s, color=tr.color, lw=0.7, ls="-.", alpha=0.7, label="half-shaft (eq. 43)")
        b.plot(t, t_sum, color=tr.color, label=tr.label)
        b.plot(t, t_sum_s, color=tr.color, lw=0.7, ls="-.", alpha=0.7, label="half-shaft (eq. 43)")
        _marks(a, tr)
        _marks(b, tr)
    x = _time_label("window", usable)
    a.set(title="(a) ΔT_w = T_wL − T_wR", xlabel=x, ylabel="ΔT_w (N·m)")
    b.set(title="(b) T_Σ = T_wL + T_wR", xlabel=x, ylabel="T_Σ (N·m)")
    return save_plot(fig, path, "Scenario II ΔT_w and T_Σ (Figs. 16–20)")


Drawer = Callable[[Sequence[Trace], Path], Plot | None]


def _drawers(kind: str | None) -> list[tuple[str, Drawer]]:
    if kind == "escape":
        return [
            ("fig10_escape", figure_escape),
            ("fig11_motors", lambda trs, p: figure_motors(trs, p, "Scenario I: motor torques and limits (Fig. 11)")),
            ("clutches", figure_clutches),
            ("clutch_temperatures", figure_clutch_temperatures),
            ("fig07_trajectory", figure_boundary),
        ]
    if kind == "window":
        return [
            ("fig12_inputs", figure_inputs),
            ("fig13_yaw_rate", figure_yaw_rate),
            ("fig16_wheel_torques", figure_wheel_torques),
            ("fig21_motors", lambda trs, p: figure_motors(trs, p, "Scenario II: motor torques and envelope (Fig. 21)")),
            ("clutches", figure_clutches),
            ("clutch_temperatures", figure_clutch_temperatures),
            ("fig07_trajectory", figure_boundary),
        ]
    return [
        ("motors", lambda trs, p: figure_motors(trs, p, "Motor torques and limits")),
        ("clutches", figure_clutches),
        ("clutch_temperatures", figure_clutch_temperatures),
        ("fig07_trajectory", figure_boundary),
    ]


def file_slug(text: str) -> str:
    """``text`` as a file-name part: letters, digits, ``-`` and ``_`` kept, anything else ``_``."""
    return "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in text).strip("_") or "runs"


def group_figures(scenario: str, group: Sequence[RunResult], out_dir: Path) -> list[Plot]:
    """Every figure of one scenario's runs, overlaid, as PNG files ``out_dir/<scenario>_<figure>.png``."""
    trs = traces(group)
    if not trs:
        return []
    kinds = [tr.kind for tr in trs]
    kind = max(set(kinds), key=kinds.count)
    out_dir.mkdir(parents=True, exist_ok=True)
    plots = []
    for name, draw in _drawers(kind):
        plot = draw([tr for tr in trs if tr.kind == kind], out_dir / f"{file_slug(scenario)}_{name}.png")
        if plot is not None:
            plots.append(plot)
    return plots
