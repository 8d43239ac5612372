"""ROS 2 parameter files: read, merge and override.

The format is the one ``ros2 run … --ros-args --params-file`` reads::

    /**:                      # every node
      ros__parameters:
        axle:
          motor:
            t_max: 21.0
    sim:                      # one node (with or without a leading slash or namespace)
      ros__parameters:
        rate_hz: 1000.0

Nested maps become dotted names (``axle.motor.t_max``). Entries that match a node apply in file
order, later files after earlier ones, ``--set`` overrides last, as in ROS 2.

A file is refused, naming it (and the line where there is one), when it is not UTF-8 text, not
YAML, holds no parameters at all (empty, or only comments), is not a map of node names to
``ros__parameters`` maps, or repeats a key in one map (YAML would keep the last one silently).
"""

from __future__ import annotations

import dataclasses
import fnmatch
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import yaml

from eaxle_params.schema import ParameterError

ROS_PARAMETERS = "ros__parameters"


@dataclasses.dataclass
class ParamSet:
    """Flat parameter values for one node with where each came from."""

    values: dict[str, Any] = dataclasses.field(default_factory=dict)
    sources: dict[str, str] = dataclasses.field(default_factory=dict)
    #: names given by entries that name the node itself (not by wildcards such as ``/**``)
    explicit: set[str] = dataclasses.field(default_factory=set)

    def update(self, values: Mapping[str, Any], source: str, explicit: bool = False) -> None:
        """Override with ``values`` taken from ``source``."""
        for name, value in values.items():
            self.values[name] = value
            self.sources[name] = source
        if explicit:
            self.explicit.update(values)

    def merge(self, other: ParamSet) -> None:
        """Override with every value of ``other``, keeping where each came from."""
        self.values.update(other.values)
        self.sources.update(other.sources)
        self.explicit |= other.explicit

    def subset(self, prefix: str) -> ParamSet:
        """The values under ``prefix.`` with the prefix removed."""
        out = ParamSet()
        cut = len(prefix) + 1
        for name, value in self.values.items():
            if name.startswith(prefix + "."):
                out.values[name[cut:]] = value
                out.sources[name[cut:]] = self.sources[name]
        return out


def _flatten(tree: Mapping[str, Any], prefix: str, out: dict[str, Any], where: str) -> None:
    for key, value in tree.items():
        if not isinstance(key, str):
            raise ParameterError(f"{where}: parameter name {key!r} is not a string")
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            _flatten(value, f"{name}.", out, where)
        else:
            out[name] = value


def is_wildcard(pattern: str) -> bool:
    """True for an entry that names no single node (``/**``, ``/*``, ``sim*``)."""
    return "*" in pattern


def matches(pattern: str, node: str) -> bool:
    """ROS 2 node-name matching: exact (leading slash optional), ``/**`` and ``*`` wildcards."""
    pat = pattern if pattern.startswith("/") else "/" + pattern
    full = node if node.startswith("/") else "/" + node
    if pat in ("/**", "/*"):
        return True
    if "*" in pat:
        return fnmatch.fnmatchcase(full, pat.replace("**", "*"))
    return pat == full


def _names_node(pattern: str, node: str) -> bool:
    """True when ``pattern`` is the node's own name, not a wildcard."""
    return not is_wildcard(pattern) and matches(pattern, node)


class _DuplicateKey(yaml.constructor.ConstructorError):
    """A key repeated in one YAML map."""


class _UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing a key repeated in one map (ROS 2's parser keeps either silently)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self.construct_object(key_node, deep=True)
            line = key_node.start_mark.line + 1
            if key in seen:
                raise _DuplicateKey(
                    None, None, f"duplicate key {key!r} (first on line {seen[key]})", key_node.start_mark
                )
            seen[key] = line
        return super().construct_mapping(node, deep=deep)


def _load(path: Path) -> Any:
    """The YAML document of ``path``, every way it can be unreadable turned into one ParameterError."""
    where = str(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise ParameterError(f"{where}: cannot read parameter file ({exc.strerror})") from exc
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise ParameterError(
            f"{where}:{line}: not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset {exc.start}); "
            "a parameter file is UTF-8 YAML"
        ) from None
    try:
        return yaml.load(text, Loader=_UniqueKeyLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        at = f":{mark.line + 1}" if mark is not None else ""
        what = "" if isinstance(exc, _DuplicateKey) else "not valid YAML: "
        raise ParameterError(f"{where}{at}: {what}{exc.problem}") from None
    except yaml.reader.ReaderError as exc:  # a character YAML does not allow (NUL, other controls)
        line = text[: exc.position].count("\n") + 1
        raise ParameterError(
            f"{where}:{line}: not valid YAML: character U+{exc.character:04X} is not allowed in YAML text"
        ) from None


def read(path: str | Path) -> list[tuple[str, dict[str, Any]]]:
    """The (node pattern, flat values) entries of a parameter file, in file order."""
    path = Path(path)
    where = str(path)
    doc = _load(path)
    if doc is None:
        raise ParameterError(f"{where}: no parameters in it (the file is empty or only comments)")
    if not isinstance(doc, Mapping):
        raise ParameterError(f"{where}: a parameter file maps node names to '{ROS_PARAMETERS}'")
    entries: list[tuple[str, dict[str, Any]]] = []
    for node, body in doc.items():
        if not isinstance(body, Mapping) or ROS_PARAMETERS not in body:
            raise ParameterError(f"{where}: node entry {node!r} has no '{ROS_PARAMETERS}' map")
        params = body[ROS_PARAMETERS]
        if not isinstance(params, Mapping):
            raise ParameterError(f"{where}: {node}.{ROS_PARAMETERS} must be a map")
        flat: dict[str, Any] = {}
        _flatten(params, "", flat, where)
        entries.append((str(node), flat))
    return entries


def for_node(node: str, files: Iterable[str | Path]) -> ParamSet:
    """Merge the values that ``files`` give ``node``, in order."""
    merged = ParamSet()
    for path in files:
        for pattern, flat in read(path):
            if matches(pattern, node):
                merged.update(flat, str(path), explicit=_names_node(pattern, node))
    return merged


def parse_override(text: str) -> tuple[str, str, Any]:
    """Parse ``node.param=value`` (``--set``); the value is read as YAML (``1.0``, ``true``, ``[1, 2]``)."""
    name, sep, raw = text.partition("=")
    node, dot, param = name.strip().partition(".")
    if not sep or not dot or not node or not param:
        raise ParameterError(f"--set {text!r}: expected node.param=value (e.g. sim.rate_hz=500.0)")
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError as exc:
        raise ParameterError(f"--set {text!r}: value is not valid YAML") from exc
    return node, param, value


def dump(node_values: Mapping[str, Mapping[str, Any]]) -> str:
    """Write flat per-node values as a ROS 2 parameter file (nested maps)."""
    doc: dict[str, Any] = {}
    for node, values in node_values.items():
        tree: dict[str, Any] = {}
        for name, value in values.items():
            *parents, leaf = name.split(".")
            cur = tree
            for p in parents:
                cur = cur.setdefault(p, {})
            cur[leaf] = value
        doc[node] = {ROS_PARAMETERS: tree}
    return yaml.safe_dump(doc, sort_keys=False)
