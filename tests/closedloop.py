"""Running the closed loop for the integration tests: one cached run per (scenario, mode, clutch)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from eaxle_analysis.analyze import evaluate_runs
from eaxle_analysis.metrics import RunMetrics
from eaxle_bringup import scenarios
from eaxle_bringup.closedloop import RunConfig, build


@dataclasses.dataclass
class Runs:
    """Runs of the closed loop under ``root``, each made once, with their metrics."""

    root: Path
    made: dict[tuple[str, str, str | None], Path] = dataclasses.field(default_factory=dict)

    def bag(self, scenario: str, mode: str, clutch: str | None = None, **overrides: Any) -> Path:
        key = (scenario, mode, clutch)
        if key not in self.made:
            path = self.root / f"{scenario}_{mode}_{clutch or 'none'}"
            record(path, scenario, mode, clutch, **overrides)
            self.made[key] = path
        return self.made[key]

    def metrics(self, scenario: str, mode: str, clutch: str | None = None) -> RunMetrics:
        return metrics_of(self.bag(scenario, mode, clutch))

    def pair(self, scenario: str, mode: str, clutch: str) -> tuple[RunMetrics, RunMetrics]:
        """Mode 1 and the coupled mode of one scenario, evaluated together (ΔT_w gain vs Mode 1)."""
        ev = evaluate_runs([self.bag(scenario, "1"), self.bag(scenario, mode, clutch)])
        assert ev.errors == [], ev.errors
        m1, m2 = (r.metrics for r in ev.results)
        assert m1 is not None and m2 is not None
        return m1, m2


def record(path: Path, scenario: str, mode: str, clutch: str | None = None, **overrides: Any) -> Path:
    """Run ``scenario`` embedded in ``mode`` and record it into ``path``."""
    cfg = RunConfig(scenario=scenarios.resolve(scenario), mode=mode, clutch=clutch, record=path,
                    overrides=overrides)  # fmt: skip
    graph, _ = build(cfg)
    with graph:
        graph.run()
    return path


def metrics_of(bag: Path) -> RunMetrics:
    (result,) = evaluate_runs([bag]).results
    assert result.metrics is not None and not result.errors, result.errors
    return result.metrics
