"""Sweep specs: the YAML file, its checks and the points it stands for.

A spec names the scenario(s), the mode(s) and clutch, fixed parameters and the axes that vary
(README, "Spec format")::

    scenarios: [scenario1_split_mu]   # or [{name: scenario2_80kmh_5deg, modes: ["1", "2A"]}, ...]
    modes: ["1", "2B"]            # auto, 1, 2A, 2B, 3
    clutch: C1                    # for the coupled modes 2A and 2B
    duration: 0.5                 # s of simulated time (default: the scenario's)
    set: {allocator.report_solve_time: false}
    grid:                         # every combination
      sim.vehicle.mass: [250.0, 275.0, 300.0]
      sim.scenario.mu[0,2]: {linspace: [2.8, 3.6, 5]}
    sample: {method: lhs, count: 16, seed: 1, ranges: {allocator.yaw_control.kp: [600.0, 1400.0]}}
    report:                       # the maps `eaxle analyze --sweep DIR` draws, and the claims judged on them
      - {x: sim.scenario.mu[0,2], y: sim.vehicle.mass, metric: escape.escape_time, ratio: 1/2B,
         claims: [{threshold: ">= 1.8", says: "the paper's 2.3x within 20 %"}]}

Parameter names are the ``NODE.PARAM`` of ``eaxle run --set``; ``axle.PARAM`` sets the axle design
of every node (the ``/**`` entry of a ROS 2 parameter file), ``axle.teeth`` a whole tooth set;
``NODE.PARAM[i,j]`` sets elements of a list parameter. Every name is checked against the nodes'
parameters (a :data:`Catalog` of their nominal values) and every value against the parameter's type
before anything runs; a mistake is one :class:`SpecError` line naming the file, the key and what is
allowed. Ranges are checked by the nodes themselves when a point's graph is built.
"""

from __future__ import annotations

import dataclasses
import difflib
import itertools
import math
import operator
import re
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from scipy.stats import qmc

from eaxle_analysis.metrics import ClutchMetrics, EnvelopeMetrics, EscapeMetrics, WindowMetrics
from eaxle_model.axle import PREFIX, load_axle
from eaxle_model.gears import GearError, ToothSet
from eaxle_model.modes import Clutch, Mode
from eaxle_params.schema import ParameterError, flatten
from eaxle_sweep.keys import file_digest, point_key

#: node → parameter → nominal value, for every node of the closed loop and ``axle`` (the design)
Catalog = Mapping[str, Mapping[str, Any]]

#: the axle design's parameter prefix: ``axle.X`` sets X for every node
AXLE = PREFIX
MODES = ("auto", *(m.label for m in Mode if m is not Mode.SAFE))
COUPLED = (Mode.MODE_2A.label, Mode.MODE_2B.label)
CLUTCHES = (Clutch.C1.name, Clutch.C2.name)
TEETH = f"{AXLE}.teeth"
#: set by the spec's ``modes`` and ``clutch``, not by an axis
RESERVED = {"supervisor.forced_mode": "modes", "supervisor.forced_clutch": "clutch"}
SAMPLE_METHODS = ("lhs", "random")
#: sampled values keep this many significant digits (readable tables, stable keys)
SAMPLE_DIGITS = 6
_KEYS = ("name", "description", "scenarios", "modes", "clutch", "duration", "via_can", "set", "grid", "sample",
         "report")  # fmt: skip
#: the columns of a point's axle design a map can be drawn over besides the spec's axes (eqs. 6–10)
DESIGN_COLUMNS = ("design.lambda", "design.i_w")
#: the metric columns of a row (eaxle_sweep.rows) by group: GROUP.FIELD, clutch.C1.FIELD, clutch.C2.FIELD
METRIC_FIELDS = {
    "escape": EscapeMetrics,
    "window": WindowMetrics,
    "envelope": EnvelopeMetrics,
    **{f"clutch.{c}": ClutchMetrics for c in CLUTCHES},
}
_MAP_KEYS = ("title", "x", "y", "metric", "ratio", "claims")
_CLAIM = re.compile(r"^\s*(?P<op>>=|<=|>|<|≥|≤)\s*(?P<value>[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*$")
_OPS = {"≥": ">=", "≤": "<="}
_SIGNS = {v: k for k, v in _OPS.items()}
_COMPARE = {">=": operator.ge, ">": operator.gt, "<=": operator.le, "<": operator.lt}
_NAME = re.compile(r"^(?P<node>[A-Za-z_]\w*)\.(?P<param>[A-Za-z_][\w.]*?)(?:\[(?P<index>\d+(?:\s*,\s*\d+)*)\])?$")


class SpecError(ParameterError):
    """A sweep spec is wrong; the message names the file, the key and what is allowed."""


@dataclasses.dataclass(frozen=True)
class Axis:
    """One varied parameter: its grid values, or its sample range, and the parameters tied to it."""

    name: str  # the table column: NODE.PARAM, NODE.PARAM[i,j] or axle.teeth
    values: tuple[Any, ...] = ()  # a grid axis
    low: float | None = None  # a sample axis: [low, high]
    high: float | None = None
    tied: tuple[str, ...] = ()  # parameters that take the same value (``with:``)


@dataclasses.dataclass(frozen=True)
class Sample:
    """Seeded random or Latin-hypercube points over the ranges of ``axes``."""

    method: str
    count: int
    seed: int
    axes: tuple[Axis, ...]


@dataclasses.dataclass(frozen=True)
class Claim:
    """A claim judged on every point of a map: ``value OP threshold`` (``>= 1.8``), and what it says."""

    op: str  # >=, >, <=, <
    threshold: float
    says: str = ""

    @property
    def text(self) -> str:
        """``≥ 1.8``."""
        return f"{_SIGNS.get(self.op, self.op)} {self.threshold:g}"

    def holds(self, value: float) -> bool:
        """Whether ``value`` meets the claim (never for NaN)."""
        return bool(_COMPARE[self.op](value, self.threshold))


@dataclasses.dataclass(frozen=True)
class Map:
    """A map of the sweep's report (``report:``): a metric, or its mode ratio, over one or two axes."""

    title: str
    x: str
    y: str | None
    metric: str  # a row column: escape.escape_time, window.delta_tw_mean …
    ratio: tuple[str, str] | None  # metric(mode A) / metric(mode B) of points equal but for the mode
    claims: tuple[Claim, ...] = ()

    def as_json(self) -> dict[str, Any]:
        """The map as the spec writes it (``sweep.json``'s ``report``, read back by :func:`parse_report`)."""
        return {
            "title": self.title,
            "x": self.x,
            "y": self.y,
            "metric": self.metric,
            "ratio": "/".join(self.ratio) if self.ratio else None,
            "claims": [{"threshold": f"{c.op} {c.threshold!r}", "says": c.says} for c in self.claims],
        }


@dataclasses.dataclass(frozen=True)
class Spec:
    """A parsed sweep spec (names not yet checked against the nodes: see :func:`expand`)."""

    path: Path
    name: str
    description: str
    scenarios: tuple[tuple[str, tuple[str, ...]], ...]  # (scenario name or file, its modes)
    modes: tuple[str, ...]
    clutches: tuple[str, ...]
    duration: float | None
    via_can: bool
    fixed: tuple[tuple[str, Any], ...]
    grid: tuple[Axis, ...]
    sample: Sample | None
    report: tuple[Map, ...] = ()

    @property
    def axes(self) -> tuple[Axis, ...]:
        """Every varied parameter: the grid's, then the sample's."""
        return self.grid + (self.sample.axes if self.sample else ())


@dataclasses.dataclass(frozen=True)
class Point:
    """One closed-loop run of a sweep: what ``eaxle run`` would be given, and the axis values it stands for."""

    key: str  # see eaxle_sweep.keys.point_key
    version: str  # the code version the key was made for
    scenario: str  # the scenario's name (file stem)
    scenario_file: str
    mode: str
    clutch: str | None
    duration: float | None
    via_can: bool
    values: tuple[tuple[str, Any], ...]  # axis column → value
    parameters: tuple[tuple[str, Any], ...]  # NODE.PARAM → value: everything the point sets, sorted

    def overrides(self) -> dict[str, Any]:
        """The node parameters, as ``eaxle run --set`` takes them."""
        return {k: v for k, v in self.parameters if not k.startswith(AXLE + ".")}

    def axle(self) -> dict[str, Any]:
        """The axle design parameters for every node (``axle.`` removed), as a ``/**`` file entry holds them."""
        cut = len(AXLE) + 1
        return {k[cut:]: v for k, v in self.parameters if k.startswith(AXLE + ".")}

    @property
    def label(self) -> str:
        """The mode as ``eaxle run`` prints it: ``2B (C1)``."""
        return self.mode + (f" ({self.clutch})" if self.clutch else "")


# ---- reading ----------------------------------------------------------------------------------
def load(path: str | Path) -> Spec:
    """Read and check the structure of the spec at ``path``; raises :class:`SpecError`."""
    path = Path(path)
    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise SpecError(f"{path}: cannot read the sweep spec ({exc.strerror})") from exc
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f":{mark.line + 1}" if mark is not None else ""
        raise SpecError(f"{path}{line}: not valid YAML: {getattr(exc, 'problem', exc)}") from exc
    return parse(doc, path)


def parse(doc: Any, path: Path) -> Spec:
    """The spec of the YAML document ``doc`` read from ``path`` (for the messages)."""

    def fail(key: str, what: str) -> SpecError:
        return SpecError(f"{path}: {key}: {what}")

    if not isinstance(doc, Mapping):
        raise SpecError(f"{path}: a sweep spec is a map with the keys {', '.join(_KEYS)}")
    unknown = [str(k) for k in doc if k not in _KEYS]
    if unknown:
        raise fail(unknown[0], f"unknown key; allowed: {', '.join(_KEYS)}")
    modes = _modes(doc.get("modes", "auto"), "modes", fail)
    entries = doc.get("scenarios")
    entries = entries if isinstance(entries, list) else [] if entries is None else [entries]
    if not entries:
        raise fail("scenarios", "missing: give a shipped scenario name (eaxle run --list) or a scenario file")
    scenarios = tuple(_scenario(e, f"scenarios[{i}]", modes, fail) for i, e in enumerate(entries))
    clutches = _strings(doc.get("clutch"), "clutch", fail, "C1, C2 or a list of them")
    for c in clutches:
        if c not in CLUTCHES:
            raise fail("clutch", f"{c!r} is not a clutch; allowed: {', '.join(CLUTCHES)}")
    duration = doc.get("duration")
    if duration is not None and (not _number(duration) or not duration > 0):
        raise fail("duration", f"{duration!r}: a positive number of simulated seconds")
    via_can = doc.get("via_can", False)
    if not isinstance(via_can, bool):
        raise fail("via_can", f"{via_can!r}: true or false")
    for key in ("name", "description"):
        if not isinstance(doc.get(key, ""), str):
            raise fail(key, "a string")
    fixed = doc.get("set") or {}
    if not isinstance(fixed, Mapping):
        raise fail("set", "a map NODE.PARAM: value (the values of eaxle run --set)")
    grid = doc.get("grid") or {}
    if not isinstance(grid, Mapping):
        raise fail("grid", "a map NODE.PARAM: [values] or {values: [...]} or {linspace: [start, stop, count]}")
    sample = _sample(doc.get("sample"), fail)
    axes = [str(k) for k in grid] + ([a.name for a in sample.axes] if sample else [])
    all_modes = tuple(dict.fromkeys(m for _, ms in scenarios for m in ms))
    return Spec(
        path=path,
        name=str(doc.get("name") or path.stem),
        description=str(doc.get("description", "")),
        scenarios=scenarios,
        modes=modes,
        clutches=clutches,
        duration=None if duration is None else float(duration),
        via_can=via_can,
        fixed=tuple((str(k), v) for k, v in fixed.items()),
        grid=tuple(_grid_axis(str(k), v, fail) for k, v in grid.items()),
        sample=sample,
        report=parse_report(doc.get("report"), axes, all_modes, fail),
    )


Fail = Callable[[str, str], SpecError]


def _modes(value: Any, key: str, fail: Fail) -> tuple[str, ...]:
    modes = _strings(value, key, fail, f"a mode or a list of modes ({', '.join(MODES)})")
    for m in modes:
        if m not in MODES:
            raise fail(key, f"{m!r} is not a mode; allowed: {', '.join(MODES)}")
    if not modes:
        raise fail(key, f"give at least one mode ({', '.join(MODES)})")
    return modes


def _scenario(entry: Any, key: str, modes: tuple[str, ...], fail: Fail) -> tuple[str, tuple[str, ...]]:
    """A scenario entry: ``NAME`` (the spec's modes) or ``{name: NAME, modes: [...]}``."""
    if isinstance(entry, str) and entry:
        return entry, modes
    if isinstance(entry, Mapping) and isinstance(entry.get("name"), str) and set(entry) <= {"name", "modes"}:
        return entry["name"], _modes(entry["modes"], f"{key}: modes", fail) if "modes" in entry else modes
    raise fail(key, f"{entry!r}: a scenario name or file, or {{name: NAME, modes: [...]}}")


def _strings(value: Any, key: str, fail: Fail, what: str) -> tuple[str, ...]:
    items = value if isinstance(value, list) else [] if value is None else [value]
    out = []
    for item in items:
        if isinstance(item, bool) or not isinstance(item, (str, int)):
            raise fail(key, f"{item!r}: {what}")
        out.append(str(item))
    return tuple(out)


def _number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _tied(body: Mapping[str, Any], key: str, fail: Fail) -> tuple[str, ...]:
    tied = body.get("with", [])
    tied = [tied] if isinstance(tied, str) else tied
    if not isinstance(tied, list) or not all(isinstance(t, str) for t in tied):
        raise fail(key, "with: a parameter name or a list of them (set to the same value)")
    return tuple(tied)


def _grid_axis(name: str, body: Any, fail: Fail) -> Axis:
    key = f"grid: {name}"
    if isinstance(body, list):
        body = {"values": body}
    if not isinstance(body, Mapping):
        raise fail(key, f"{body!r}: give [values], {{values: [...]}} or {{linspace: [start, stop, count]}}")
    forms = [f for f in ("values", "linspace") if f in body]
    extra = [str(k) for k in body if k not in ("values", "linspace", "with")]
    if len(forms) != 1 or extra:
        raise fail(key, "give exactly one of values: [...] or linspace: [start, stop, count] (and optionally with:)")
    if forms[0] == "values":
        values = body["values"]
        if not isinstance(values, list) or not values:
            raise fail(key, "values: a non-empty list")
        return Axis(name, tuple(values), tied=_tied(body, key, fail))
    lin = body["linspace"]
    if not (isinstance(lin, list) and len(lin) == 3 and _number(lin[0]) and _number(lin[1])
            and isinstance(lin[2], int) and not isinstance(lin[2], bool) and lin[2] >= 1):  # fmt: skip
        raise fail(key, f"linspace: {lin!r}: give [start, stop, count] with numbers and a count ≥ 1")
    values = tuple(float(v) for v in np.linspace(float(lin[0]), float(lin[1]), lin[2]))
    return Axis(name, values, tied=_tied(body, key, fail))


def _sample(body: Any, fail: Fail) -> Sample | None:
    if body is None:
        return None
    if not isinstance(body, Mapping):
        raise fail("sample", "a map with method (lhs or random), count, seed and ranges")
    extra = [str(k) for k in body if k not in ("method", "count", "seed", "ranges")]
    if extra:
        raise fail(f"sample: {extra[0]}", "unknown key; allowed: method, count, seed, ranges")
    method = body.get("method", "lhs")
    if method not in SAMPLE_METHODS:
        raise fail("sample: method", f"{method!r}; allowed: {', '.join(SAMPLE_METHODS)}")
    count, seed = body.get("count"), body.get("seed", 0)
    for key, v, low in (("count", count, 1), ("seed", seed, 0)):
        if isinstance(v, bool) or not isinstance(v, int) or v < low:
            raise fail(f"sample: {key}", f"{v!r}: an integer ≥ {low}")
    assert isinstance(count, int) and isinstance(seed, int)
    ranges = body.get("ranges")
    if not isinstance(ranges, Mapping) or not ranges:
        raise fail("sample: ranges", "a non-empty map NODE.PARAM: [low, high]")
    axes = []
    for name, r in ranges.items():
        key = f"sample: ranges: {name}"
        spec = r if isinstance(r, Mapping) else {"range": r}
        bounds = spec.get("range")
        if not (isinstance(bounds, list) and len(bounds) == 2 and all(_number(b) for b in bounds)
                and bounds[0] < bounds[1]):  # fmt: skip
            raise fail(key, f"{bounds!r}: give [low, high] with low < high")
        axes.append(Axis(str(name), low=float(bounds[0]), high=float(bounds[1]), tied=_tied(spec, key, fail)))
    return Sample(method=str(method), count=count, seed=seed, axes=tuple(axes))


def parse_report(body: Any, axes: Sequence[str], modes: Sequence[str], fail: Fail) -> tuple[Map, ...]:
    """The ``report:`` block: a list of maps over the spec's ``axes`` (or a design column), ratios of its ``modes``."""
    if body is None:
        return ()
    if not isinstance(body, list) or not body:
        raise fail("report", "a list of maps {x: AXIS, y: AXIS, metric: COLUMN, ratio: A/B, claims: [...]}")
    return tuple(_map(m, f"report[{i}]", axes, modes, fail) for i, m in enumerate(body))


def _map(body: Any, key: str, axes: Sequence[str], modes: Sequence[str], fail: Fail) -> Map:
    if not isinstance(body, Mapping):
        raise fail(key, f"{body!r}: a map with the keys {', '.join(_MAP_KEYS)}")
    extra = [str(k) for k in body if k not in _MAP_KEYS]
    if extra:
        raise fail(f"{key}: {extra[0]}", f"unknown key; allowed: {', '.join(_MAP_KEYS)}")
    drawn = [*axes, *DESIGN_COLUMNS]
    x, y = body.get("x"), body.get("y")
    for k, v in (("x", x), ("y", y)):
        if (v is not None or k == "x") and v not in drawn:
            close = difflib.get_close_matches(str(v), drawn, n=1)
            hint = f" (did you mean {close[0]}?)" if close else ""
            raise fail(f"{key}: {k}", f"{v!r} is not an axis of the spec{hint}; allowed: {', '.join(drawn)}")
    if x == y:
        raise fail(f"{key}: y", f"{y!r}: the same axis as x")
    metric = _metric(body.get("metric"), f"{key}: metric", fail)
    ratio = body.get("ratio")
    pair: tuple[str, str] | None = None
    if ratio is not None:
        a, sep, b = str(ratio).partition("/")
        pair = (a.strip(), b.strip())
        bad = [m for m in pair if m not in modes]
        if not sep or bad or pair[0] == pair[1]:
            raise fail(f"{key}: ratio", f"{ratio!r}: give two of the spec's modes as A/B ({', '.join(modes)})")
    claims = body.get("claims") or []
    if not isinstance(claims, list):
        raise fail(f"{key}: claims", 'a list of thresholds ">= 1.8" or {threshold: ">= 1.8", says: TEXT}')
    title = body.get("title")
    if title is not None and not isinstance(title, str):
        raise fail(f"{key}: title", "a string")
    shown = f"{metric}, Mode {pair[0]} / Mode {pair[1]}" if pair else metric
    return Map(
        title=title or shown,
        x=str(x),
        y=None if y is None else str(y),
        metric=metric,
        ratio=pair,
        claims=tuple(_claim(c, f"{key}: claims[{i}]", fail) for i, c in enumerate(claims)),
    )


def _metric(name: Any, key: str, fail: Fail) -> str:
    """A metric column GROUP.FIELD of a row, checked against the fields of eaxle_analysis's metrics."""
    names = [f"{g}.{f.name}" for g, cls in METRIC_FIELDS.items() for f in dataclasses.fields(cls)]
    if name in names:
        return str(name)
    close = difflib.get_close_matches(str(name), names, n=1)
    hint = f" (did you mean {close[0]}?)" if close else ""
    raise fail(key, f"{name!r} is not a metric column{hint}; give GROUP.FIELD, groups {', '.join(METRIC_FIELDS)}")


def _claim(body: Any, key: str, fail: Fail) -> Claim:
    spec = body if isinstance(body, Mapping) else {"threshold": body}
    extra = [str(k) for k in spec if k not in ("threshold", "says")]
    m = _CLAIM.match(str(spec.get("threshold", ""))) if isinstance(spec.get("threshold"), str) else None
    if extra or m is None:
        raise fail(key, f'{body!r}: give a threshold ">= 1.8" (>=, >, <=, <) or {{threshold: ..., says: TEXT}}')
    says = spec.get("says", "")
    if not isinstance(says, str):
        raise fail(f"{key}: says", "a string")
    return Claim(_OPS.get(m["op"], m["op"]), float(m["value"]), says)


# ---- sampling ---------------------------------------------------------------------------------
def _round(x: float) -> float:
    if x == 0.0:
        return 0.0
    return round(x, SAMPLE_DIGITS - 1 - math.floor(math.log10(abs(x))))


def sample_values(sample: Sample) -> list[tuple[float, ...]]:
    """The sample's points: ``count`` tuples, one value per axis, reproducible from ``seed``."""
    d = len(sample.axes)
    if sample.method == "lhs":
        unit = qmc.LatinHypercube(d=d, seed=np.random.default_rng(sample.seed)).random(sample.count)
    else:
        unit = np.random.default_rng(sample.seed).random((sample.count, d))
    low = np.array([a.low for a in sample.axes], dtype=float)
    high = np.array([a.high for a in sample.axes], dtype=float)
    return [tuple(_round(float(x)) for x in row) for row in low + unit * (high - low)]


# ---- names and values against the nodes --------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class Target:
    """Where a spec name points: a parameter, or some of a list parameter's elements."""

    node: str
    param: str
    index: tuple[int, ...] = ()

    @property
    def name(self) -> str:
        """NODE.PARAM (the whole parameter)."""
        return f"{self.node}.{self.param}"


def resolve(name: str, catalog: Catalog, key: str, fail: Fail) -> Target:
    """The parameter ``name`` sets, checked against the catalogue."""
    m = _NAME.match(name)
    if m is None:
        raise fail(key, f"{name!r} is not NODE.PARAM or NODE.PARAM[i,j] (e.g. sim.vehicle.mass)")
    node, param = m["node"], m["param"]
    index = tuple(int(i) for i in m["index"].split(",")) if m["index"] else ()
    if f"{node}.{param}" in RESERVED:
        raise fail(key, f"{node}.{param} is set by the spec's '{RESERVED[f'{node}.{param}']}'")
    if node not in catalog:
        raise fail(key, f"unknown node {node!r}; allowed: {', '.join(catalog)}")
    params = catalog[node]
    if node == AXLE and param == "teeth" and not index:
        return Target(node, param)
    if param not in params:
        close = difflib.get_close_matches(param, list(params), n=1)
        hint = f" (did you mean {node}.{close[0]}?)" if close else ""
        raise fail(key, f"node {node!r} has no parameter {param!r}{hint}")
    base = params[param]
    if index:
        if not isinstance(base, list):
            raise fail(key, f"{node}.{param} is not a list; drop the [index]")
        bad = [i for i in index if i >= len(base)]
        if bad:
            raise fail(key, f"index {bad[0]} is outside {node}.{param}, a list of {len(base)}")
    return Target(node, param, index)


def _kind(x: Any) -> str:
    return "bool" if isinstance(x, bool) else type(x).__name__


def coerce(value: Any, nominal: Any, key: str, fail: Fail) -> Any:
    """``value`` as the type of the parameter's ``nominal`` value (an integer given for a double is a double)."""
    if isinstance(nominal, (bool, str)):
        if type(value) is not type(nominal):
            raise fail(key, f"{value!r}: the parameter is a {_kind(nominal)}")
        return value
    if isinstance(nominal, int):
        if _number(value) and float(value).is_integer():
            return int(value)
        raise fail(key, f"{value!r}: the parameter is an integer")
    if isinstance(nominal, float):
        if _number(value):
            return float(value)
        raise fail(key, f"{value!r}: the parameter is a number")
    if isinstance(nominal, list):
        if not isinstance(value, list):
            raise fail(key, f"{value!r}: the parameter is a list like {nominal!r}")
        element = nominal[0] if nominal else value[0] if value else 0.0
        return [coerce(v, element, key, fail) for v in value]
    return value


def teeth_parameters(value: Any, key: str, fail: Fail) -> dict[str, Any]:
    """A tooth set (``"zS,zRd,zRo,zPd,zPo,zp,zf"`` or a list of seven) as ``axle.teeth.*`` parameters."""
    try:
        if isinstance(value, str):
            teeth = ToothSet.parse(value)
        elif isinstance(value, list) and len(value) == 7 and all(_number(z) for z in value):
            teeth = ToothSet(*(int(z) for z in value))
        else:
            raise GearError(f"{value!r}: give seven tooth numbers zS,zRd,zRo,zPd,zPo,zp,zf")
        load_axle(overrides={f"teeth.{k}": v for k, v in flatten(teeth).items()})
    except (GearError, ParameterError) as exc:
        raise fail(key, str(exc)) from exc
    return {f"{TEETH}.{k}": v for k, v in flatten(teeth).items()}


def assign(
    out: dict[str, Any],
    name: str,
    value: Any,
    catalog: Catalog,
    base: Mapping[str, Any],
    key: str,
    fail: Fail,
    sampled: bool = False,
) -> Any:
    """Set spec name ``name`` to ``value`` in ``out`` (NODE.PARAM → value), checked and typed; return the value set.

    ``base`` holds the values set before (the spec's ``set:``), over the catalogue's nominal ones;
    a ``sampled`` value of an integer parameter is rounded. A tooth set is returned as its text.
    """
    t = resolve(name, catalog, key, fail)
    if t.name == TEETH:
        teeth = teeth_parameters(value, key, fail)
        out.update(teeth)
        return ",".join(str(z) for z in teeth.values())
    nominal = base.get(t.name, catalog[t.node][t.param])
    element = nominal[0] if t.index else nominal
    if sampled and isinstance(element, int) and not isinstance(element, bool):
        value = round(value)
    typed = coerce(value, element, key, fail)
    if not t.index:
        out[t.name] = typed
        return typed
    current = list(out.get(t.name, nominal))
    for i in t.index:
        current[i] = typed
    out[t.name] = current
    return typed


def nominal(name: str, catalog: Catalog) -> Any:
    """The value spec name ``name`` has at the scenario's operating point (for the plots' marker)."""
    t = resolve(name, catalog, name, lambda k, w: SpecError(f"{k}: {w}"))
    if t.name == TEETH:
        return ",".join(str(catalog[AXLE][f"teeth.{f.name}"]) for f in dataclasses.fields(ToothSet))
    value = catalog[t.node][t.param]
    return value[t.index[0]] if t.index else value


# ---- points -----------------------------------------------------------------------------------
def _fixed(spec: Spec, catalog: Catalog) -> dict[str, Any]:
    def fail(key: str, what: str) -> SpecError:
        return SpecError(f"{spec.path}: {key}: {what}")

    out: dict[str, Any] = {}
    for name, value in spec.fixed:
        assign(out, name, value, catalog, out, f"set: {name}", fail)
    return out


def _combinations(spec: Spec) -> Iterator[tuple[tuple[str, Any], ...]]:
    """(axis, value) pairs of every grid point, each combined with every sample point."""
    grid = [[(a, v) for v in a.values] for a in spec.grid]
    samples: list[tuple[tuple[Axis, Any], ...]] = [()]
    if spec.sample is not None:
        axes = spec.sample.axes
        samples = [tuple(zip(axes, row, strict=True)) for row in sample_values(spec.sample)]
    for combo in itertools.product(*grid):
        for extra in samples:
            yield tuple((a.name, v) for a, v in (*combo, *extra))


def _axis_key(spec: Spec, axis: Axis) -> str:
    return f"grid: {axis.name}" if axis in spec.grid else f"sample: ranges: {axis.name}"


def points(
    spec: Spec,
    scenario_file: Callable[[str], Path],
    catalog: Callable[[Path, bool], Catalog],
    version: str,
    base: bool = False,
) -> list[Point]:
    """Every point of ``spec``, checked: scenario × grid × sample × mode (× clutch for 2A and 2B).

    ``scenario_file`` resolves a scenario name or file; ``catalog`` gives the nodes' nominal
    parameter values for a scenario file; ``version`` is the code version the points' keys are
    made for. ``base``: one point per scenario, mode and clutch with the fixed parameters only (no
    axis set), to check the spec's constant part before anything runs. Raises :class:`SpecError` on
    the first mistake.
    """

    def fail(key: str, what: str) -> SpecError:
        return SpecError(f"{spec.path}: {key}: {what}")

    coupled_clutches: tuple[str | None, ...] = spec.clutches or (None,)
    out: list[Point] = []
    for i, (name, modes) in enumerate(spec.scenarios):
        relative = spec.path.parent / name
        try:
            path = scenario_file(str(relative) if name.endswith((".yaml", ".yml")) and relative.exists() else name)
        except ParameterError as exc:
            raise fail(f"scenarios[{i}]", str(exc)) from exc
        cat = catalog(path, spec.via_can)
        fixed = _fixed(spec, cat)
        axes = {a.name: a for a in spec.axes}
        digest = file_digest(path)
        for combo in [()] if base else _combinations(spec):
            params = dict(fixed)
            shown = []
            for axis_name, value in combo:
                axis = axes[axis_name]
                key, sampled = _axis_key(spec, axis), axis not in spec.grid
                shown.append((axis.name, assign(params, axis.name, value, cat, fixed, key, fail, sampled)))
                for target in axis.tied:
                    assign(params, target, value, cat, fixed, key, fail, sampled)
            parameters = tuple(sorted(params.items()))
            for mode in modes:
                for clutch in coupled_clutches if mode in COUPLED else (None,):
                    run = {"scenario": path.stem, "scenario_sha256": digest, "mode": mode, "clutch": clutch,
                           "duration": spec.duration, "via_can": spec.via_can, "parameters": parameters}  # fmt: skip
                    out.append(
                        Point(
                            key=point_key(run, version),
                            version=version,
                            scenario=path.stem,
                            scenario_file=str(path),
                            mode=mode,
                            clutch=clutch,
                            duration=spec.duration,
                            via_can=spec.via_can,
                            values=tuple(shown),
                            parameters=parameters,
                        )
                    )
    return out


def describe(points: Sequence[Point]) -> str:
    """The points as ``--dry-run`` prints them: one line each, then the count."""
    lines = []
    for i, p in enumerate(points):
        values = "  ".join(f"{k}={v}" for k, v in p.values)
        lines.append(f"{i + 1:5d}  {p.key}  {p.scenario}  mode {p.label}  {values}".rstrip())
    return "\n".join(lines)
