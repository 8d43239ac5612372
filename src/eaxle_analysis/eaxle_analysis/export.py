"""``metrics.json``: every run's metrics and the comparison with the paper, as plain JSON."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from typing import Any

from eaxle_analysis.paper import ComparisonRow, case_of
from eaxle_analysis.results import RunResult

FORMAT = "eaxle-analysis/1"


def plain(value: Any) -> Any:
    """``value`` with dataclasses as dicts, tuples as lists and non-finite floats as None (strict JSON)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    return value


def run_json(r: RunResult) -> dict[str, Any]:
    """One run: what it is, how it was read, its metrics, timeline, errors and warnings."""
    out: dict[str, Any] = {"label": r.label, "path": str(r.path)}
    if r.run is None or r.metrics is None:
        return {**out, "readable": False, "errors": list(r.errors), "warnings": []}
    info, bag, m = r.run.info, r.run.bag, r.metrics
    case = case_of(info.scenario)
    out.update(
        readable=True,
        scenario=info.scenario_name,
        mode=info.mode,
        clutch=info.clutch,
        version=info.version,
        kind=m.kind,
        role=m.role,
        paper_case=case.key if case else None,
        duration=bag.end_s,
        truncated=bag.truncated,
        messages_read=bag.messages_read,
        read_seconds=bag.read_seconds,
        topics={t.name: {"type": t.typename, "count": t.count} for t in bag.topics.values()},
        axle_from_bag=info.axle_from_bag,
        t0=info.axle.t0,
        metrics={
            "escape": plain(m.escape),
            "window": plain(m.window),
            "envelope": plain(m.envelope),
            "clutches": plain(m.clutches),
        },
        timeline=plain(m.timeline),
        errors=list(r.errors),
        warnings=list(m.warnings),
        partial=m.is_partial,
        partial_reasons=list(m.partial),
    )
    return out


def comparison_json(rows: Sequence[ComparisonRow]) -> list[dict[str, Any]]:
    """The paper table: each number with where it is printed, ours, the ratio and our source."""
    return [
        {
            "key": row.number.key,
            "case": row.number.case,
            "mode": row.number.mode,
            "quantity": row.number.quantity,
            "unit": row.number.unit,
            "where": row.number.where,
            "paper": plain(row.number.value),
            "paper_text": row.number.text,
            "ours": plain(row.ours),
            "ratio": plain(row.ratio),
            "source": row.source,
            "partial": row.partial,
        }
        for row in rows
    ]


def document(
    results: Sequence[RunResult],
    rows: Sequence[ComparisonRow],
    errors: Sequence[str],
    partial: Sequence[str] = (),
    extra: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The whole ``metrics.json`` document (``partial``: why some metrics cover part of their window only;
    ``extra``: further top-level keys, e.g. ``robustness``, as plain JSON)."""
    return {
        "format": FORMAT,
        "runs": [run_json(r) for r in results],
        "comparison": comparison_json(rows),
        "errors": list(errors),
        "partial": list(partial),
        **{k: plain(v) for k, v in (extra or {}).items()},
    }
