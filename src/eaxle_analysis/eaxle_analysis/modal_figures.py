"""Figures of the torsional analysis: Bode plots, Campbell diagram, mode shapes, stick-slip map, checks.

Plain arrays in, PNG files out (matplotlib's object API, headless): the analysis itself is
``eaxle_plant.modal`` and ``eaxle_plant.stickslip``; :mod:`eaxle_analysis.torsional` calls these for
``eaxle modal --plot DIR`` and the report.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.colors import TwoSlopeNorm
from matplotlib.figure import Figure
from numpy.typing import NDArray

Array = NDArray[np.float64]
Complex = NDArray[np.complex128]


def _save(fig: Figure, path: Path, title: str | None = None) -> Path:
    if title:
        fig.suptitle(title)
    fig.savefig(path, dpi=110)
    return path


def figure_bode(
    freqs_hz: Array, responses: Mapping[tuple[str, str], Complex], units: Mapping[str, str], title: str, path: Path
) -> Path:
    """Magnitude and phase of G(i2πf), one column per output, one line per input.

    ``responses`` maps (output, input) to the complex response; ``units`` the output's unit per N·m.
    """
    outputs = list(dict.fromkeys(o for o, _ in responses))
    fig = Figure(figsize=(4.2 * len(outputs), 6.0), layout="constrained")
    axes = fig.subplots(2, len(outputs), sharex=True, squeeze=False)
    for j, out in enumerate(outputs):
        mag, pha = axes[0][j], axes[1][j]
        for (o, inp), g in responses.items():
            if o != out:
                continue
            mag.loglog(freqs_hz, np.abs(g), label=f"from {inp}")
            pha.semilogx(freqs_hz, np.degrees(np.unwrap(np.angle(g))), label=f"from {inp}")
        mag.set(title=out, ylabel=f"|G| ({units.get(out, '')})")
        pha.set(xlabel="frequency (Hz)", ylabel="phase (deg)")
        for ax in (mag, pha):
            ax.grid(alpha=0.3, which="both")
        mag.legend(fontsize="small")
    return _save(fig, path, title)


@dataclasses.dataclass(frozen=True)
class CampbellSeries:
    """The oscillatory modes of one configuration over vehicle speed, flattened (one entry per mode)."""

    label: str
    speed: Array  # m/s
    frequency: Array  # damped frequency, Hz
    damping: Array  # damping ratio ζ


def figure_campbell(series: Sequence[CampbellSeries], path: Path, f_max: float = 60.0) -> Path:
    """Damped frequencies against vehicle speed, one panel per configuration, colour = damping ratio."""
    fig = Figure(figsize=(4.0 * len(series), 4.2), layout="constrained")
    axes = fig.subplots(1, len(series), sharey=True, squeeze=False)[0]
    scatter = None
    for ax, s in zip(axes, series, strict=True):
        keep = s.frequency <= f_max
        scatter = ax.scatter(
            3.6 * s.speed[keep], s.frequency[keep], c=s.damping[keep], cmap="viridis", vmin=0.0, vmax=1.0, s=12
        )
        ax.set(title=s.label, xlabel="vehicle speed (km/h)", ylim=(0.0, f_max))
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("damped frequency (Hz)")
    if scatter is not None:
        fig.colorbar(scatter, ax=list(axes), label="damping ratio ζ")
    return _save(fig, path, "Campbell diagram: the torsional modes over speed, straight running")


@dataclasses.dataclass(frozen=True)
class ModeBars:
    """One mode's kinetic-energy shares per inertia, for a bar chart."""

    title: str  # e.g. "46.9 Hz, ζ 0.47"
    energy: Mapping[str, float]


def figure_mode_shapes(modes: Sequence[ModeBars], title: str, path: Path) -> Path:
    """Which inertias move in each mode, by their share of its kinetic energy."""
    cols = min(4, max(1, len(modes)))
    rows = -(-len(modes) // cols) or 1
    fig = Figure(figsize=(3.4 * cols, 2.6 * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False)
    for k, ax in enumerate(axes.flat):
        if k >= len(modes):
            ax.set_axis_off()
            continue
        names = list(modes[k].energy)
        ax.barh(names, [modes[k].energy[n] for n in names], color="C0")
        ax.set(title=modes[k].title, xlim=(0.0, 1.0))
        ax.invert_yaxis()
        ax.tick_params(labelsize="small")
        ax.grid(alpha=0.3, axis="x")
    return _save(fig, path, title)


@dataclasses.dataclass(frozen=True)
class RunPoints:
    """Operating points of one recorded run in (|Δω|, F_N)."""

    label: str
    slip: Array  # rad/s (magnitude)
    normal_force: Array  # N


def figure_stickslip(
    slips: Array,
    normal_forces: Array,
    growth: Array,
    boundary: Array,
    capacity: Array,
    path: Path,
    runs: Sequence[RunPoints] = (),
    edges: Sequence[tuple[float, float]] = (),
    title: str = "Mode 2A stick-slip boundary",
) -> Path:
    """The unstable region over (|Δω|, F_N): eigenvalue growth (colour), closed-form boundary, runs.

    ``growth`` (n_force, n_slip) is the largest torsional Re λ (1/s); ``boundary`` F_N,crit and
    ``capacity`` the torque-capacity edge per slip; ``edges`` time-domain edges as (|Δω|, F_N).
    """
    fig = Figure(figsize=(8.0, 5.2), layout="constrained")
    ax = fig.subplots()
    span = float(np.nanmax(np.abs(growth[np.isfinite(growth)]))) if np.isfinite(growth).any() else 1.0
    clipped = np.clip(growth, -span, span)
    mesh = ax.pcolormesh(
        slips, normal_forces, clipped, cmap="RdBu_r", norm=TwoSlopeNorm(0.0, -span, span), shading="auto"
    )
    fig.colorbar(mesh, ax=ax, label="largest torsional Re λ (1/s); > 0 unstable")
    top = float(normal_forces.max())
    ax.plot(slips, np.where(boundary <= top, boundary, np.nan), "k-", lw=2, label="F_N,crit = c_crit/(K_c μ_eq')")
    ax.plot(slips, np.where(capacity <= top, capacity, np.nan), "k--", lw=1.2, label="torque at T_c,max(slip)")
    for k, run in enumerate(runs):
        ax.plot(run.slip, run.normal_force, ".", ms=3, color=f"C{k + 2}", label=f"{run.label} (2A)")
    if edges:
        e = np.array(edges)
        ax.plot(e[:, 0], e[:, 1], "D", color="gold", mec="k", ms=7, label="plant: bisected edge")
    ax.set(xlabel="clutch slip speed |Δω_c| (rad/s)", ylabel="normal force F_N (N)", title=title)
    if slips.max() > 50.0 * slips.min():
        ax.set_xscale("log")  # the region near stick and runs slipping at 100+ rad/s on one axis
    ax.set_xlim(float(slips.min()), float(slips.max()))
    ax.set_ylim(float(normal_forces.min()), top)
    ax.legend(loc="upper right", fontsize="small")
    return _save(fig, path)


@dataclasses.dataclass(frozen=True)
class CheckTrace:
    """A time-domain check: the plant's signal beside the linear model's, with a caption."""

    title: str
    time: Array
    plant: Array
    linear: Array
    caption: str
    ylabel: str = "half-shaft torque T_sL (N·m)"


def figure_checks(checks: Sequence[CheckTrace], path: Path) -> Path:
    """Plant against linear model, one panel per check."""
    fig = Figure(figsize=(6.0 * len(checks), 4.0), layout="constrained")
    axes = fig.subplots(1, len(checks), squeeze=False)[0]
    for ax, c in zip(axes, checks, strict=True):
        ax.plot(c.time, c.plant, "C0", lw=1.6, label="plant (time domain)")
        ax.plot(c.time, c.linear, "C3--", lw=1.2, label="linear model")
        ax.set(title=c.title, xlabel="time (s)", ylabel=c.ylabel)
        ax.text(0.98, 0.04, c.caption, transform=ax.transAxes, ha="right", va="bottom", fontsize="small",
                bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "0.7"})  # fmt: skip
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small")
    return _save(fig, path)
