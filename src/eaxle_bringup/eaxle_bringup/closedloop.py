"""The closed loop as an embedded graph: plant, supervisor, allocator and CAN bridge.

Nodes are added in the order their timers should fire at one instant: the plant steps first and
publishes the state the controllers then react to within the same instant (the embedded graph's
contract, ``src/eaxle_runtime/README.md``). With
``via_can`` the loop closes through the codec and a bus: allocator → bridge → bus → ECU emulator →
plant, the plant listening to what the ECUs realize instead of the allocator's command.

The options of ``eaxle run`` stand for parameters: ``--mode`` for ``supervisor.forced_mode``,
``--clutch`` for ``supervisor.forced_clutch``, ``--duration`` for ``sim.scenario.duration`` and
``--via-can`` for a bus under ``bridge.interface`` and ``ecu.interface``. An option left unset
leaves its parameter alone (the node's default, a ``--params`` file, ``--set``); an option and the
same parameter given with different values in ``--set`` or a ``--params`` file are an error
(the scenario file's ``scenario.duration`` is what ``--duration`` replaces). The parameter files
and ``--set`` are checked against the nodes of the run (:mod:`eaxle_bringup.paramcheck`), and the
bag's run information records what ran: the supervisor's resolved mode and clutch.
"""

from __future__ import annotations

import contextlib
import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from eaxle_bringup import paramcheck
from eaxle_can.bridge_node import BridgeNode
from eaxle_can.bus import NO_BUS, BusError
from eaxle_can.dbc import DbcError
from eaxle_can.ecu_node import EcuNode
from eaxle_model.modes import Clutch, Mode
from eaxle_params import paramfile
from eaxle_params.schema import ParameterError
from eaxle_plant.sim_node import SimNode
from eaxle_runtime.graph import Graph
from eaxle_runtime.host import NodeClass, resolve_parameters
from eaxle_runtime.interface import AXLE_CMD, ECU_AXLE_CMD
from eaxle_runtime.recorder import Recorder
from eaxle_supervisor.supervisor_node import SupervisorNode
from eaxle_tv.allocator_node import AllocatorNode

#: The paper's modes by their labels on the command line (``auto``: the supervisor decides).
MODES = ("auto", *(m.label for m in Mode if m is not Mode.SAFE))
#: the modes a forced clutch applies to
COUPLED = (Mode.MODE_2A.label, Mode.MODE_2B.label)
VERSION = "0.1.0"
#: the bus --via-can closes the loop on unless the parameters name one
VIA_CAN_BUS = {"interface": "virtual", "channel": "eaxle"}


@dataclasses.dataclass(frozen=True)
class RunConfig:
    """Everything ``eaxle run`` was asked for (None: the option was not given)."""

    scenario: Path
    mode: str | None = None
    clutch: str | None = None
    param_files: tuple[Path, ...] = ()
    overrides: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    duration: float | None = None
    record: Path | None = None
    overwrite: bool = False
    via_can: bool = False

    def given(self, key: str) -> tuple[Any, str] | None:
        """The value ``--set`` or a ``--params`` file gives parameter ``node.name`` and where, or None."""
        if key in self.overrides:
            return self.overrides[key], "--set"
        node, _, name = key.partition(".")
        values = paramfile.for_node(node, self.param_files)
        return (values.values[name], values.sources[name]) if name in values.values else None

    def _option(self, out: dict[str, Any], option: str, key: str, value: Any) -> None:
        """``option`` stands for parameter ``key`` = ``value``: set it, unless a file or --set disagrees."""
        given = self.given(key)
        if given is not None and given[0] != value:
            raise ParameterError(
                f"{option} and {given[1]}: {key} = {given[0]!r} disagree; give the one or the other"
            )
        out[key] = value

    def all_overrides(self) -> dict[str, Any]:
        """The ``--set`` values plus what --mode, --clutch, --duration and --via-can stand for."""
        out = dict(self.overrides)
        if self.mode is not None:
            if self.mode not in MODES:
                raise ParameterError(f"--mode {self.mode!r}: one of {', '.join(MODES)}")
            self._option(out, f"--mode {self.mode}", "supervisor.forced_mode", self.mode)
        if self.clutch is not None:
            clutch = Clutch.from_label(self.clutch).name
            self._option(out, f"--clutch {self.clutch}", "supervisor.forced_clutch", clutch)
        if self.duration is not None:
            self._option(out, f"--duration {self.duration:g}", "sim.scenario.duration", float(self.duration))
        if self.via_can:
            for node in ("bridge", "ecu"):
                given = self.given(f"{node}.interface")
                if given is not None and given[0] == NO_BUS:
                    raise ParameterError(
                        f"--via-can and {given[1]}: {node}.interface = {NO_BUS!r} disagree: the loop closes "
                        "through a bus (give a python-can interface, or leave it to --via-can)"
                    )
                for name, value in VIA_CAN_BUS.items():
                    if self.given(f"{node}.{name}") is None:
                        out[f"{node}.{name}"] = value
        return out

    def nodes(self) -> list[tuple[type[NodeClass], dict[str, str]]]:
        """The node classes of the loop in the order they are added, each with its topic remapping."""
        plant_remap = {AXLE_CMD.name: ECU_AXLE_CMD.name} if self.via_can else {}
        out: list[tuple[type[NodeClass], dict[str, str]]] = [
            (SimNode, plant_remap), (SupervisorNode, {}), (AllocatorNode, {}), (BridgeNode, {}),
        ]  # fmt: skip
        if self.via_can:
            out.append((EcuNode, {}))
        return out

    def check_forcing(self, overrides: Mapping[str, Any]) -> None:
        """Refuse --clutch for a run whose mode (as the supervisor will resolve it) is not 2A or 2B."""
        if self.clutch is None:
            return
        own = {k.partition(".")[2]: v for k, v in overrides.items() if k.startswith("supervisor.")}
        mode = resolve_parameters(SupervisorNode, SupervisorNode.NAME, self.files(), own).values.get("forced_mode")
        if mode not in COUPLED:
            raise ParameterError(
                f"--clutch {self.clutch} is the clutch of a forced 2A or 2B (--mode 2A|2B); this run's mode is "
                f"{mode} (supervisor.forced_mode)"
            )

    def files(self) -> list[Path]:
        """The run's parameter files: the scenario, then --params in order."""
        return [self.scenario, *self.param_files]

    def notes(self) -> list[str]:
        """What the run's files hold that this run does not use (a section of a node that does not run)."""
        running = [cls.NAME for cls, _ in self.nodes()]
        return paramcheck.check_files(self.files(), running)


def build(cfg: RunConfig) -> tuple[Graph, Recorder | None]:
    """The graph of the closed loop, with its recorder attached first (so every message is in the bag).

    Raises :class:`ParameterError` for parameters no node of the run takes (see the module's text).
    """
    overrides = cfg.all_overrides()
    running = [cls.NAME for cls, _ in cfg.nodes()]
    paramcheck.check_overrides(overrides, running)
    cfg.notes()  # refuses a section that names no node
    cfg.check_forcing(overrides)
    g = Graph(param_files=cfg.files(), overrides=overrides)
    rec = None
    # a bag folder that is new or empty now: a run that fails to start leaves it as it was
    made = cfg.record is not None and not cfg.record.exists()
    fresh = made or (cfg.record is not None and cfg.record.is_dir() and not any(cfg.record.iterdir()))
    try:
        if cfg.record is not None:
            rec = Recorder(cfg.record, g.types, overwrite=cfg.overwrite)
            rec.attach(g)
        for cls, remap in cfg.nodes():
            try:
                g.add(cls, remap=remap)
            except BusError as exc:
                raise ParameterError(f"{cls.NAME}.{exc}") from exc
            except DbcError as exc:
                raise ParameterError(f"{cls.NAME}.dbc: {exc}") from exc
        paramcheck.check_wildcards(cfg.files(), {name: host.declared() for name, host in g.hosts.items()})
        if rec is not None:
            for key, value in run_information(g, cfg).items():
                rec.set_custom_data(key, value)
    except BaseException:
        g.close()
        if rec is not None and fresh:
            _empty(rec.path, remove=made)
        raise
    return g, rec


def _empty(folder: Path, remove: bool) -> None:
    """Delete the files a recorder wrote into ``folder`` and, if ``remove``, the folder."""
    for item in folder.iterdir():
        item.unlink()
    if remove:
        with contextlib.suppress(OSError):
            folder.rmdir()


def forcing(g: Graph) -> tuple[str, str]:
    """The mode and clutch the supervisor runs with (its resolved parameters; clutch "" unless 2A/2B)."""
    values = g.hosts[SupervisorNode.NAME].parameter_values
    mode = str(values["forced_mode"])
    return mode, str(values["forced_clutch"]) if mode in COUPLED else ""


def run_information(g: Graph, cfg: RunConfig) -> dict[str, str]:
    """What the bag's metadata.yaml carries for ``eaxle analyze`` (custom_data): what ran."""
    values = {name: host.parameter_values for name, host in g.hosts.items()}
    scenario = str(values["sim"].get("scenario.name", cfg.scenario.stem))
    mode, clutch = forcing(g)
    return {
        "eaxle.scenario": scenario,
        "eaxle.mode": mode,
        "eaxle.clutch": clutch,
        "eaxle.via_can": str(cfg.via_can).lower(),
        "eaxle.parameters": paramfile.dump(values),
        "eaxle.version": VERSION,
    }
