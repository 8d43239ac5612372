"""What a command's parameter files and ``--set`` may name: the nodes of the closed loop and what they declare.

ROS 2 refuses a parameter a node does not declare; the hosts refuse one given to a node by name
(``src/eaxle_runtime/README.md``). What neither host sees is checked here, so that nothing is
silently ignored:

* a file section or ``--set`` naming no node of the closed loop (``nonode:``, ``/eaxle/sim:``,
  ``--set nonode.x=1.0``) is an error;
* a section for a node of the loop that this command does not run (``ecu:`` without ``--via-can``,
  ``sim:`` for ``eaxle design``) is read and noted as unused, so that one file can serve several
  runs; ``--set`` for such a node is an error (the command line is for this run);
* a wildcard entry (``/**``) that no running node declares (``axle.motr.t_max``) is an error.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable, Mapping
from pathlib import Path

from eaxle_params import paramfile
from eaxle_params.schema import ParameterError

#: every node of the closed loop by name, with what it is
NODES = {
    "sim": "the plant",
    "supervisor": "the mode supervisor",
    "allocator": "the torque-vectoring allocator",
    "bridge": "the CAN bridge",
    "ecu": "the ECU emulator, which runs only with --via-can",
}


def _node_list() -> str:
    return ", ".join(NODES)


def check_files(files: Iterable[str | Path], running: Collection[str], unused: str = "") -> list[str]:
    """Refuse a section naming no node of the loop; a note for each section of a node that does not run.

    ``unused`` says why such a section is not read (default: what the node is, e.g. that the ECU
    emulator runs only with --via-can).
    """
    notes: list[str] = []
    for path in files:
        for pattern, _ in paramfile.read(path):
            if paramfile.is_wildcard(pattern):
                continue
            name = pattern.lstrip("/")
            if name in running:
                continue
            if name not in NODES:
                raise ParameterError(
                    f"{path}: section {pattern!r} names no node of the loop (the nodes are {_node_list()}, "
                    "without a namespace; '/**' for every node)"
                )
            notes.append(f"{path}: section {pattern!r} is not used: {unused or NODES[name]}")
    return notes


def check_overrides(keys: Iterable[str], running: Collection[str]) -> None:
    """Refuse ``--set node.name`` for a node that is not in this run."""
    for key in keys:
        node = key.partition(".")[0]
        if node in running:
            continue
        if node not in NODES:
            raise ParameterError(f"--set {key}: no node {node!r} (the nodes are {_node_list()})")
        raise ParameterError(f"--set {key}: {NODES[node]} is not in this run")


def check_wildcards(files: Iterable[str | Path], declared: Mapping[str, Collection[str]]) -> None:
    """Refuse a wildcard entry's parameter that no running node it matches declares (``declared``: node → names)."""
    for path in files:
        for pattern, values in paramfile.read(path):
            if not paramfile.is_wildcard(pattern):
                continue
            nodes = [n for n in declared if paramfile.matches(pattern, n)]
            for name in values:
                if not any(name in declared[n] for n in nodes):
                    raise ParameterError(
                        f"{path}: {pattern} parameter {name!r} is declared by no node of this run "
                        f"({', '.join(nodes) or 'none matches'})"
                    )
