"""Generate :mod:`eaxle_runtime.messages`, the typed message classes, from the ``.msg``/``.srv`` files.

``python -m eaxle_runtime.msggen`` (or the ``eaxle_msggen`` entry point) rewrites
``eaxle_runtime/messages.py`` from ``src/eaxle_msgs`` and the foreign types the graph uses
(:data:`FOREIGN`, with their dependencies); ``--check`` exits 1 when the checked-in module differs
from what the files generate (a test runs the same comparison, so the module never drifts).

Each type becomes a slotted, keyword-only dataclass with ROS defaults (zeros, empty strings, a
zero stamp, empty sequences, zero-filled numeric arrays as numpy arrays; an array of bytes may hold
``bytes`` instead, which every serializer here takes and the CAN bridge's mirror gives), its
constants as class variables and ``__msgtype__`` naming its ROS type, as rosbags' typed stores do; a
service becomes a class with ``Request`` and ``Response`` and ``__srvtype__``, as rosidl's do. The
field comments of the ``.msg`` files become the fields' comments.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from rosbags.interfaces import Nodetype
from rosbags.typesys.store import Typestore

from eaxle_runtime.msgdefs import field_comments
from eaxle_runtime.msgs import PACKAGE, build_typestore, interface_dir

#: Types from other packages that the graph's nodes build or read themselves.
FOREIGN = (
    "builtin_interfaces/msg/Time",
    "std_msgs/msg/Header",
    "rosgraph_msgs/msg/Clock",
    "can_msgs/msg/Frame",
    "diagnostic_msgs/msg/KeyValue",
    "diagnostic_msgs/msg/DiagnosticStatus",
    "diagnostic_msgs/msg/DiagnosticArray",
)
OUTPUT = Path(__file__).with_name("messages.py")

_INT = {"byte", "char", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64"}
_DTYPE = {"bool": "bool_", "byte": "uint8", "char": "uint8"}
_BYTES = {"byte", "char", "uint8"}  # arrays of these may hold bytes


def class_name(typename: str) -> str:
    """The Python class of ``pkg/msg/Name`` (``Name``) or ``pkg/srv/Name_Request`` (``Name_Request``)."""
    return typename.rsplit("/", 1)[1]


def _hint(node: tuple[int, Any]) -> tuple[str, str]:
    """(type hint, default expression) of a rosbags field node."""
    kind, spec = node
    if kind == Nodetype.BASE:
        base = spec[0]
        if base in ("string", "wstring"):
            return "str", '""'
        if base == "bool":
            return "bool", "False"
        if base in _INT:
            return "int", "0"
        return "float", "0.0"
    if kind == Nodetype.NAME:
        name = class_name(str(spec))
        return name, f"field(default_factory={name})"
    inner, length = spec
    size = length if kind == Nodetype.ARRAY else 0
    if inner[0] == Nodetype.BASE and inner[1][0] not in ("string", "wstring"):
        dtype = _DTYPE.get(inner[1][0], inner[1][0])
        hint = f"NDArray[np.{dtype}] | bytes" if inner[1][0] in _BYTES else f"NDArray[np.{dtype}]"
        return hint, f"field(default_factory=lambda: np.zeros({size}, dtype=np.{dtype}))"
    hint, default = _hint(inner)
    if size == 0:
        return f"list[{hint}]", "field(default_factory=list)"
    make = default.removeprefix("field(default_factory=").removesuffix(")") if "default_factory" in default else None
    item = f"{make}()" if make else default
    return f"list[{hint}]", f"field(default_factory=lambda: [{item} for _ in range({size})])"


def _closure(store: Typestore, roots: Iterable[str]) -> list[str]:
    """``roots`` and every type they contain, each after the types it contains."""
    order: list[str] = []

    def visit(typename: str) -> None:
        if typename in order:
            return
        for _, (kind, spec) in store.fielddefs[typename][1]:
            node: Any = spec
            while kind in (Nodetype.ARRAY, Nodetype.SEQUENCE):
                kind, node = node[0]
            if kind == Nodetype.NAME:
                visit(str(node))
        order.append(typename)

    for root in roots:
        visit(root)
    return order


def _constant_hint(ros_type: str) -> str:
    return _hint((Nodetype.BASE, (ros_type, 0)))[0]


def _class(store: Typestore, typename: str, comments: Mapping[str, str], title: str) -> list[str]:
    consts, fields = store.fielddefs[typename]
    doc = f"{typename}: {title}" if title else f"{typename}."
    lines = ["@dataclass(slots=True, kw_only=True)", f"class {class_name(typename)}:", f'    """{doc}"""', ""]
    for name, node in fields:
        hint, default = _hint(node)
        note = comments.get(name)
        lines.append(f"    {name}: {hint} = {default}" + (f"  # {note}" if note else ""))
    for name, ros_type, value in consts:
        note = comments.get(name)
        lines.append(f"    {name}: ClassVar[{_constant_hint(ros_type)}] = {value!r}" + (f"  # {note}" if note else ""))
    lines.append(f'    __msgtype__: ClassVar[str] = "{typename}"')
    return [*lines, "", ""]


def _service(typename: str, title: str) -> list[str]:
    name = class_name(typename)
    doc = f"{typename}: {title}" if title else f"{typename}."
    return [
        f"class {name}:",
        f'    """{doc}"""',
        "",
        f"    Request: ClassVar[type[{name}_Request]] = {name}_Request",
        f"    Response: ClassVar[type[{name}_Response]] = {name}_Response",
        f'    __srvtype__: ClassVar[str] = "{typename}"',
        "",
        "",
    ]


def generate(store: Typestore, root: Path) -> str:
    """The source of :mod:`eaxle_runtime.messages` for the interface package at ``root``."""
    files = sorted((root / "msg").glob("*.msg")) + sorted((root / "srv").glob("*.srv"))
    own = [f"{PACKAGE}/msg/{p.stem}" for p in files if p.suffix == ".msg"]
    services = [f"{PACKAGE}/srv/{p.stem}" for p in files if p.suffix == ".srv"]
    parts = [f"{s}_{part}" for s in services for part in ("Request", "Response")]
    comments: dict[str, dict[str, str]] = {}
    titles: dict[str, str] = {}
    for path in files:
        for typename, (title, notes) in field_comments(path, PACKAGE).items():
            comments[typename], titles[typename] = notes, title
    order = _closure(store, [*FOREIGN, *own, *parts])
    seen: dict[str, str] = {}
    for typename in [*order, *services]:
        name = class_name(typename)
        if name in seen:
            raise ValueError(f"{typename} and {seen[name]} would both be the class {name}")
        seen[name] = typename
    body: list[str] = []
    for typename in order:
        body += _class(store, typename, comments.get(typename, {}), titles.get(typename, ""))
    for typename in services:
        body += _service(typename, titles.get(typename, ""))
    body += ["#: Every class by its ROS type name.", "CLASSES: dict[str, type[Any]] = {"]
    body += [f'    "{typename}": {class_name(typename)},' for typename in [*order, *services]]
    body += ["}"]
    uses_numpy = any("np." in line for line in body)
    head = [
        "# THIS FILE IS GENERATED from src/eaxle_msgs by `python -m eaxle_runtime.msggen`; DO NOT EDIT.",
        '"""Typed message classes of the eaxle graph, one per ROS type (generated; see msggen)."""',
        "",
        "# ruff: noqa: E501",
        "",
        "from __future__ import annotations",
        "",
        "from dataclasses import dataclass, field",
        "from typing import Any, ClassVar",
        "",
    ]
    if uses_numpy:
        head += ["import numpy as np", "from numpy.typing import NDArray", ""]
    names = ["CLASSES", *sorted(seen)]
    exports = ["__all__ = [", *(f'    "{n}",' for n in names), "]", "", ""]
    return "\n".join([*head, *exports, *body]).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    """Write (or with ``--check`` compare) the generated module."""
    parser = argparse.ArgumentParser(prog="eaxle_msggen", description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if the checked-in module is out of date")
    parser.add_argument("--out", type=Path, default=OUTPUT, help=f"the module to write (default {OUTPUT})")
    args = parser.parse_args(argv)
    text = generate(build_typestore(), interface_dir())
    if args.check:
        current = args.out.read_text(encoding="utf-8") if args.out.exists() else ""
        if current != text:
            print(f"{args.out} is out of date: run python -m eaxle_runtime.msggen", file=sys.stderr)
            return 1
        return 0
    args.out.write_text(text, encoding="utf-8")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
