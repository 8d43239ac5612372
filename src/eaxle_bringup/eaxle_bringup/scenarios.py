"""The shipped scenarios (``eaxle_bringup/scenarios/*.yaml``) and how a name on the command line is found.

A scenario file is a ROS 2 parameter file for the ``sim`` node (its ``scenario.*`` parameters, see
``eaxle_plant.scenario``), so the same file drives ``eaxle run`` and ``ros2 run eaxle_plant sim
--ros-args --params-file FILE``.
"""

from __future__ import annotations

from pathlib import Path

from eaxle_params import paramfile
from eaxle_params.schema import ParameterError
from eaxle_runtime.host import package_file

SIM = "sim"


def scenario_dir() -> Path:
    """Where the shipped scenario files are."""
    return package_file("eaxle_bringup", "scenarios")


def shipped() -> list[Path]:
    """Every shipped scenario file, by name."""
    return sorted(scenario_dir().glob("*.yaml"))


def resolve(name: str) -> Path:
    """A shipped scenario by name (``scenario1_split_mu``) or a path to a scenario file, checked (:func:`check`)."""
    path = Path(name)
    if not (path.suffix in (".yaml", ".yml") and path.exists()):
        path = scenario_dir() / f"{name}.yaml"
        if not path.exists():
            names = ", ".join(p.stem for p in shipped())
            raise ParameterError(f"unknown scenario {name!r}: not a file, and not one of {names}")
    check(path)
    return path


def check(path: Path) -> None:
    """Refuse a file that sets none of the ``sim`` node's ``scenario.*`` parameters (it would run sim's defaults)."""
    values = paramfile.for_node(SIM, [path]).values
    if not any(name.startswith("scenario.") for name in values):
        raise ParameterError(
            f"{path}: not a scenario: it sets no {SIM}.scenario.* parameter "
            f"('{SIM}: {paramfile.ROS_PARAMETERS}: scenario: …', as in {scenario_dir() / 'straight_gentle.yaml'})"
        )


def describe(path: Path) -> str:
    """The scenario's one-line description (its ``scenario.description``)."""
    values = paramfile.for_node(SIM, [path]).values
    return str(values.get("scenario.description", "(no description)"))
