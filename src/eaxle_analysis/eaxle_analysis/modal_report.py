"""The report's torsional section: the design's modes, Bode and Campbell plots, the stick-slip map with the runs.

:func:`torsional_section` linearizes the plant (the shipped ``sim.yaml`` with the runs' axle design)
in straight running at ``speed`` for every clutch configuration, as ``eaxle modal`` does, draws the
figures :mod:`eaxle_analysis.torsional` draws, and maps the Mode 2A stick-slip boundary of C1 and of
C2 with the 2A samples of every run given laid over it. It returns the report section and the same
tables as text for the terminal.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from eaxle_analysis.plots import Plot
from eaxle_analysis.report import Section, num
from eaxle_analysis.torsional import (
    DEFAULT_FORCE,
    ConfigResult,
    analyse,
    config_title,
    format_result,
    format_stickslip,
    plot_results,
    plot_stickslip,
    stickslip,
)
from eaxle_model.axle import AxleParams
from eaxle_plant import simparams
from eaxle_plant.linearize import CONFIGS, rolling_point

#: The map's grid in the report: coarser than ``eaxle modal --stickslip`` (80 × 50), the same region.
MAP_SLIPS, MAP_FORCES = 40, 30
MODE_HEAD = ["f_d (Hz)", "f_n (Hz)", "ζ", "σ (1/s)", "inertias (share of the kinetic energy)"]


@dataclasses.dataclass(frozen=True)
class TorsionalReport:
    """The section and its terminal text."""

    section: Section
    text: str


def _mode_rows(r: ConfigResult) -> list[list[str]]:
    return [
        [num(m.frequency) if m.oscillatory else "real", num(m.natural_frequency), num(m.damping_ratio, 3),
         num(m.decay_rate), m.label]
        for m in r.modes
    ]  # fmt: skip


def torsional_section(
    runs: Sequence[Path], axle: AxleParams, out: Path, speed: float = 10.0, source: str = ""
) -> TorsionalReport:
    """The section for ``axle`` (from ``source``) at straight running ``speed`` with the 2A points of ``runs``.

    ``runs`` are bags that were read whole (a bag that cannot be read raises
    :class:`~eaxle_analysis.bagread.BagError`).
    """
    _, sim = simparams.load()
    out.mkdir(parents=True, exist_ok=True)
    configs = [f"{c}:C1" if c in ("2A", "2B") else c for c in CONFIGS]
    results = [
        analyse(axle, sim, c, rolling_point(axle, sim, 0.0 if c == "3" else speed, c, normal_force=DEFAULT_FORCE))
        for c in configs
    ]
    figures = plot_results(axle, sim, results, out, DEFAULT_FORCE, shapes=False)  # the table names the shapes
    texts = [format_result(r) for r in results]
    for clutch in (1, 2):
        ss = stickslip(axle, sim, clutch, None, runs)
        ss = dataclasses.replace(
            ss,
            slips=np.geomspace(float(ss.slips[0]), float(ss.slips[-1]), MAP_SLIPS),
            forces=np.linspace(float(ss.forces[0]), float(ss.forces[-1]), MAP_FORCES),
        )
        map_dir = out / f"c{clutch}"
        map_dir.mkdir(exist_ok=True)
        figures.append(plot_stickslip(axle, sim, ss, map_dir))
        texts.append(format_stickslip(axle, sim, ss))
    plots = [Plot(p, _caption(p)) for p in figures]
    section = Section(
        title="Torsional modes and the Mode 2A stick-slip boundary",
        paragraphs=(
            f"The driveline linearized in straight running at {speed:g} m/s ({3.6 * speed:.0f} km/h) on the "
            f"plant's shipped parameters with this axle design ({source or 'the runs'}); 2A with C1 slipping "
            f"under F_N = {DEFAULT_FORCE:g} N. f_d is the damped frequency, σ the decay rate; the inertias are each "
            "mode's kinetic-energy shares (eaxle modal prints the same; method in src/eaxle_plant/README.md).",
            "The stick-slip maps show where a slipping clutch's Stribeck slope destabilizes Mode 2A over "
            "(slip speed, normal force), with every 2A sample of the runs above; a point inside the region "
            "would fall into stick-slip. The allocator's stick-slip guard keeps 2A outside it with a margin "
            "(src/eaxle_tv/README.md).",
        ),
        tables=[(config_title(r.config), MODE_HEAD, _mode_rows(r)) for r in results],
        preformatted="\n\n".join(texts[len(results) :]),
        plots=plots,
    )
    return TorsionalReport(section, "\n\n".join(texts))


def _caption(path: Path) -> str:
    name = path.stem
    if name == "campbell":
        return "Campbell diagram: the torsional modes over vehicle speed, straight running"
    if name == "stickslip":
        return f"Mode 2A stick-slip boundary of {path.parent.name.upper()} with the runs' 2A points"
    _, _, config = name.partition("_")
    return f"Bode plots (motor torques to half-shaft torques and clutch slip): {config_title(config.replace('_', ':'))}"
