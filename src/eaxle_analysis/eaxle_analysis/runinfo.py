"""The run information ``eaxle run`` stores in a bag's ``custom_data``.

Keys (strings): ``eaxle.scenario`` (scenario name), ``eaxle.mode`` (requested mode: ``auto``, ``1``,
``2A``, ``2B``, ``3``), ``eaxle.clutch`` (``C1``, ``C2`` or empty), ``eaxle.version`` and
``eaxle.parameters``: the effective parameters of every node as a ROS 2 parameter file
(``sim: {ros__parameters: {scenario: {…}, axle: {…}, …}}``, possibly with a ``/**`` entry).

The scenario values are read by name (the plant's ``ScenarioParams``: ``scenario.escape_speed``,
``scenario.eval_start`` …) without importing the plant; the axle design is rebuilt and checked
with ``eaxle_model``'s :class:`~eaxle_model.axle.AxleParams` schema.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import yaml

from eaxle_model.axle import PREFIX as AXLE_PREFIX
from eaxle_model.axle import AxleParams, load_axle
from eaxle_params.schema import ParameterError

KEY_SCENARIO = "eaxle.scenario"
KEY_MODE = "eaxle.mode"
KEY_CLUTCH = "eaxle.clutch"
KEY_PARAMETERS = "eaxle.parameters"
KEY_VERSION = "eaxle.version"

SCENARIO_PREFIX = "scenario"
#: nodes whose parameters hold the scenario and the axle, most authoritative first (the plant)
_PLANT_NODES = ("sim", "/sim")
_ALL_NODES = ("/**", "/*")


@dataclasses.dataclass(frozen=True)
class ScenarioInfo:
    """The scenario values analysis needs, each None when the bag does not say."""

    name: str | None = None
    escape_speed: float | None = None  # v_e of t_e, m/s (0: no escape metric)
    eval_start: float | None = None  # evaluation window, run time t, s
    eval_end: float | None = None
    time_offset: float | None = None  # reports show τ = t − time_offset, s
    steer_start: float | None = None  # the step instant t_0, s
    steer_amplitude: float | None = None  # rad (profile side)
    steer_ratio: float | None = None  # profile angle / road-wheel angle
    initial_speed: float | None = None  # m/s
    target_speed: float | None = None  # m/s
    driver: str | None = None
    mu: tuple[float, ...] | None = None  # fl, fr, rl, rr
    from_bag: bool = False  # the bag's parameters hold scenario.* values

    @property
    def kind(self) -> str | None:
        """``escape`` (Scenario I: v_e > 0), ``window`` (Scenario II: an evaluation window) or None."""
        if self.escape_speed is not None and self.escape_speed > 0.0:
            return "escape"
        if self.eval_start is not None and self.eval_end is not None and self.eval_end > self.eval_start:
            return "window"
        return None

    @property
    def window(self) -> tuple[float, float] | None:
        """(eval_start, eval_end) in run time when the scenario sets a non-empty window."""
        if self.eval_start is None or self.eval_end is None or self.eval_end <= self.eval_start:
            return None
        return (self.eval_start, self.eval_end)

    @property
    def offset(self) -> float:
        """τ = t − offset (0 when the scenario does not say)."""
        return self.time_offset or 0.0

    @property
    def steer_angle(self) -> float | None:
        """Front road-wheel step angle δ_f = amplitude / steer_ratio, rad."""
        if self.steer_amplitude is None:
            return None
        return self.steer_amplitude / (self.steer_ratio or 1.0)

    @property
    def speed(self) -> float | None:
        """The speed the scenario runs at: the PI target, else the initial speed, m/s."""
        if self.driver == "speed_pi" and self.target_speed:
            return self.target_speed
        return self.initial_speed if self.initial_speed is not None else self.target_speed


@dataclasses.dataclass(frozen=True)
class RunInfo:
    """What a bag says about its run."""

    scenario_name: str | None  # eaxle.scenario, else scenario.name
    mode: str | None  # requested mode
    clutch: str | None
    version: str | None
    scenario: ScenarioInfo
    axle: AxleParams
    axle_from_bag: bool  # False: the shipped defaults stand in
    parameters: Mapping[str, Mapping[str, Any]]  # node pattern → flat dotted values
    problems: tuple[str, ...] = ()


def _flatten(tree: Mapping[str, Any], prefix: str, out: dict[str, Any]) -> None:
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            _flatten(value, f"{name}.", out)
        else:
            out[name] = value


def parse_parameters(text: str) -> dict[str, dict[str, Any]]:
    """A ROS 2 parameter file's text as node → flat dotted values; raises ValueError when malformed."""
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ValueError(f"{KEY_PARAMETERS} is not valid YAML: {exc}") from exc
    if doc is None:
        return {}
    if not isinstance(doc, Mapping):
        raise ValueError(f"{KEY_PARAMETERS} must map node names to ros__parameters")
    out: dict[str, dict[str, Any]] = {}
    for node, body in doc.items():
        params = body.get("ros__parameters") if isinstance(body, Mapping) else None
        if not isinstance(params, Mapping):
            raise ValueError(f"{KEY_PARAMETERS}: node entry {node!r} has no ros__parameters map")
        flat: dict[str, Any] = {}
        _flatten(params, "", flat)
        out[str(node)] = flat
    return out


def _node_with(parameters: Mapping[str, Mapping[str, Any]], prefix: str) -> Mapping[str, Any] | None:
    """The values of the node most likely to hold ``prefix.*``: the plant, then ``/**``, then any."""
    holding = {n: v for n, v in parameters.items() if any(k.startswith(prefix + ".") for k in v)}
    for name in (*_PLANT_NODES, *_ALL_NODES):
        if name in holding:
            return holding[name]
    return next(iter(holding.values()), None)


def _number(values: Mapping[str, Any], name: str) -> float | None:
    v = values.get(name)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
        return None
    return float(v)


@dataclasses.dataclass(frozen=True)
class ThermalLimits:
    """The supervisor's clutch temperature limit and the temperatures it leaves and resumes Mode 2A at, °C."""

    limit: float
    leave: float  # limit − thermal.leave_margin
    resume: float  # limit − thermal.resume_margin


def thermal_limits(parameters: Mapping[str, Mapping[str, Any]]) -> ThermalLimits | None:
    """The supervisor's ``thermal.*`` parameters of a run, or None when the bag does not carry them."""
    node = _node_with(parameters, "thermal")
    if node is None:
        return None
    names = ("temperature_limit", "leave_margin", "resume_margin")
    limit, leave, resume = (_number(node, f"thermal.{name}") for name in names)
    if limit is None or leave is None or resume is None:
        return None
    return ThermalLimits(limit, limit - leave, limit - resume)


def scenario_info(parameters: Mapping[str, Mapping[str, Any]], name: str | None = None) -> ScenarioInfo:
    """The scenario values of the plant's parameters (``scenario.*``), by name."""
    node = _node_with(parameters, SCENARIO_PREFIX)
    if node is None:
        return ScenarioInfo(name=name)
    v = {k[len(SCENARIO_PREFIX) + 1 :]: x for k, x in node.items() if k.startswith(SCENARIO_PREFIX + ".")}
    mu = v.get("mu")
    mu_t = tuple(float(x) for x in mu) if isinstance(mu, (list, tuple)) and len(mu) == 4 else None
    scen_name = v.get("name")
    driver = v.get("driver")
    return ScenarioInfo(
        name=str(scen_name) if scen_name is not None else name,
        escape_speed=_number(v, "escape_speed"),
        eval_start=_number(v, "eval_start"),
        eval_end=_number(v, "eval_end"),
        time_offset=_number(v, "time_offset"),
        steer_start=_number(v, "steer_start"),
        steer_amplitude=_number(v, "steer_amplitude"),
        steer_ratio=_number(v, "steer_ratio"),
        initial_speed=_number(v, "initial_speed"),
        target_speed=_number(v, "target_speed"),
        driver=str(driver) if driver is not None else None,
        mu=mu_t,
        from_bag=True,
    )


def _axle(parameters: Mapping[str, Mapping[str, Any]], where: str) -> tuple[AxleParams, bool, str | None]:
    node = _node_with(parameters, AXLE_PREFIX)
    if node is None:
        return load_axle(), False, f"{where}: no axle.* parameters in the bag; the shipped axle design stands in"
    cut = len(AXLE_PREFIX) + 1
    values = {k[cut:]: x for k, x in node.items() if k.startswith(AXLE_PREFIX + ".")}
    try:
        return load_axle(overrides=values), True, None
    except ParameterError as exc:
        return load_axle(), False, f"{where}: the bag's axle parameters are unusable ({exc}); shipped defaults used"


def run_info(custom: Mapping[str, str], where: str) -> RunInfo:
    """The :class:`RunInfo` of a bag's ``custom_data``; ``where`` (the file) prefixes every problem."""
    problems: list[str] = []
    parameters: dict[str, dict[str, Any]] = {}
    text = custom.get(KEY_PARAMETERS)
    if text is None:
        problems.append(f"{where}: custom_data has no {KEY_PARAMETERS} (scenario and axle parameters)")
    else:
        try:
            parameters = parse_parameters(text)
        except ValueError as exc:
            problems.append(f"{where}: {exc}")
    name = custom.get(KEY_SCENARIO) or None
    scen = scenario_info(parameters, name)
    axle, from_bag, axle_problem = _axle(parameters, where)
    if axle_problem:
        problems.append(axle_problem)
    return RunInfo(
        scenario_name=name or scen.name,
        mode=custom.get(KEY_MODE) or None,
        clutch=custom.get(KEY_CLUTCH) or None,
        version=custom.get(KEY_VERSION) or None,
        scenario=scen,
        axle=axle,
        axle_from_bag=from_bag,
        parameters=parameters,
        problems=tuple(problems),
    )
