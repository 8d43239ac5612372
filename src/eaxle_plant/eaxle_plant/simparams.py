"""Parameters of the ``sim`` node: rate, integration, driveline, clutch heat, vehicle, tire, driver, scenario.

Values live in ``config/sim.yaml`` under ``sim: ros__parameters:`` (ROS 2 parameter format); the
axle design comes from eaxle_model's ``axle.yaml`` (``/**``, prefix ``axle.``) and is not repeated.
A scenario file overrides ``scenario.*``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from eaxle_model import axle
from eaxle_model.axle import AxleParams
from eaxle_params import paramfile
from eaxle_params.schema import build, schema, spec
from eaxle_plant.driveline import DrivelineParams
from eaxle_plant.driver import DriverParams
from eaxle_plant.scenario import ScenarioParams
from eaxle_plant.thermal import ClutchThermalParams
from eaxle_plant.tire import TireParams
from eaxle_plant.vehicle import VehicleParams
from eaxle_runtime.host import package_file

#: The node's default name, also the key of its entries in parameter files.
NODE = "sim"


@schema
class SimParams:
    """Everything the plant node needs besides the axle design."""

    rate_hz: float = spec("Hz", "plant step and publish rate", 10.0, 20000.0, read_only=True)
    substeps: int = spec("1", "integration substeps per plant step", 1, 64, read_only=True)
    command_timeout: float = spec("s", "hold the inputs safe when no AxleCommand arrived for this long", 1.0e-4, 10.0)
    driveline: DrivelineParams
    clutch_thermal: ClutchThermalParams
    vehicle: VehicleParams
    tire: TireParams
    driver: DriverParams
    scenario: ScenarioParams


def default_file() -> Path:
    """The shipped ``config/sim.yaml``."""
    return package_file("eaxle_plant", "config/sim.yaml")


def load(files: Iterable[str | Path] = (), overrides: Mapping[str, Any] | None = None) -> tuple[AxleParams, SimParams]:
    """(axle, sim) parameters as the ``sim`` node sees them: defaults, then ``files``, then ``overrides``.

    ``overrides`` use the node's own names (``scenario.mu``, ``axle.motor.t_max``).
    """
    merged = paramfile.for_node(NODE, [axle.default_file(), default_file(), *files])
    merged.update(overrides or {}, "--set")
    design = merged.subset(axle.PREFIX)
    own = paramfile.ParamSet()
    for name, value in merged.values.items():
        if not name.startswith(axle.PREFIX + "."):
            own.update({name: value}, merged.sources[name])
    return (
        build(AxleParams, design.values, design.sources),
        build(SimParams, own.values, own.sources),
    )
