"""Fast little-endian CDR serialization of the graph's messages (what rosbag2 stores).

rosbags' generic ``serialize_cdr`` costs ≈5 µs for a 30-field message (and ≈250 µs for a
DiagnosticArray); the recorder serializes tens of thousands of messages a second. This module
compiles a plan once per type and works on any object that has the fields as attributes (rosbags'
classes, rosidl's, slotted dataclasses, ``SimpleNamespace``).

* A **flat** type (primitives, strings, nested messages and fixed arrays of primitives; every eaxle
  message, ``can_msgs/Frame``, ``rosgraph_msgs/Clock``) is serialized by one generated function:
  the leaf fields are read attribute by attribute (loads the interpreter specializes to the
  class's slots), the strings encoded, and a ``struct.Struct`` chosen by the strings' lengths
  (built once per length, with CDR's padding baked in) packs them in one call.
* Any other type (sequences, arrays of strings or messages, e.g. ``diagnostic_msgs/DiagnosticArray``)
  is written field run by field run into a bytearray, each run of primitives by one precompiled
  ``Struct`` picked by the current offset modulo 8.

CDR aligns every primitive to its size, counted from the end of the 4-byte encapsulation header;
strings are a uint32 length (with the NUL), the bytes and a NUL; sequences a uint32 count and the
elements. The output is byte-for-byte rosbags' (a property test holds them equal on every type of
the Jazzy store and ours). ``byte`` is ROS 2's octet: an int 0–255 or, as rosidl gives it, a 1-byte
``bytes``.

A serializer can also write a **head** before the payload, for a container's record framing:
``compile_serializer(store, name, Head(constant, fields))(msg, *values)`` returns
``constant(payload size) + struct.pack("<" + fields, *values) + payload`` in one ``pack`` call for
flat types (the recorder builds whole MCAP message records this way).
"""

from __future__ import annotations

import dataclasses
import operator
import struct
from collections.abc import Callable
from typing import Any

from rosbags.interfaces import Nodetype
from rosbags.typesys.store import Typestore

ENCAPSULATION_LE = b"\x00\x01\x00\x00"

_FORMAT = {
    "bool": ("?", 1), "byte": ("B", 1), "char": ("B", 1),
    "int8": ("b", 1), "uint8": ("B", 1), "int16": ("h", 2), "uint16": ("H", 2),
    "int32": ("i", 4), "uint32": ("I", 4), "int64": ("q", 8), "uint64": ("Q", 8),
    "float32": ("f", 4), "float64": ("d", 8),
}  # fmt: skip
_BYTES = ("uint8", "byte", "char")
_PAD = tuple(b"\x00" * n for n in range(8))


def _octet(value: Any) -> Any:
    """A ``byte`` field's value as an int: rosidl gives a 1-byte ``bytes``, rosbags an int."""
    return value[0] if isinstance(value, (bytes, bytearray)) else value


_U32 = struct.Struct("<I")

Serializer = Callable[..., bytes]


@dataclasses.dataclass(frozen=True)
class Head:
    """Bytes a serializer writes before the payload: ``constant(payload size)``, then ``fields`` packed.

    ``fields`` is a ``struct`` format without byte-order character (little-endian, unaligned), whose
    values the serializer takes after the message: ``serialize(msg, *values)``.
    """

    constant: Callable[[int], bytes]
    fields: str = ""


class Unsupported(Exception):
    """The type has a field this module does not serialize (bounded or wide strings)."""


@dataclasses.dataclass(frozen=True)
class Leaf:
    """One field on the wire: a dotted attribute path and how it is written (also the bag reader's layout)."""

    path: str
    kind: str  # prim, string, bytes (fixed uint8/byte/char array), array (fixed primitive array), other
    base: str = ""  # the primitive type of prim and array leaves
    count: int = 0  # fixed length of bytes and array leaves
    node: Any = None  # the rosbags field node of ``other`` leaves


def leaves(store: Typestore, typename: str) -> list[Leaf]:
    """``typename`` flattened into its leaves in wire order (nested messages inlined).

    :class:`Unsupported` for bounded or wide strings and primitives CDR here does not write.
    """
    out: list[Leaf] = []
    _flatten(store, typename, "", out)
    return out


def _flatten(store: Typestore, typename: str, prefix: str, out: list[Leaf]) -> None:
    for name, (kind, spec_) in store.fielddefs[typename][1]:
        spec: Any = spec_
        path = f"{prefix}{name}"
        if kind == Nodetype.BASE:
            base = spec[0]
            if base == "string" and not spec[1]:
                out.append(Leaf(path, "string"))
            elif base in _FORMAT:
                out.append(Leaf(path, "prim", base))
            else:
                raise Unsupported(path)
        elif kind == Nodetype.NAME:
            _flatten(store, spec, f"{path}.", out)
        elif kind == Nodetype.ARRAY and spec[0][0] == Nodetype.BASE and spec[0][1][0] in _BYTES:
            out.append(Leaf(path, "bytes", count=spec[1]))
        elif kind == Nodetype.ARRAY and spec[0][0] == Nodetype.BASE and spec[0][1][0] in _FORMAT:
            out.append(Leaf(path, "array", spec[0][1][0], spec[1]))
        else:
            out.append(Leaf(path, "other", node=(kind, spec)))


def _run_format(leaves: list[Leaf], start: int) -> str:
    """The struct format (no byte order) of fixed leaves packed from a CDR offset ≡ ``start`` (mod 8)."""
    fmt: list[str] = []
    pos = start
    for leaf in leaves:
        if leaf.kind == "bytes":
            fmt.append(f"{leaf.count}s")
            pos += leaf.count
            continue
        char, size = _FORMAT[leaf.base]
        pad = (-pos) % size
        if pad:
            fmt.append(f"{pad}x")
        count = leaf.count if leaf.kind == "array" else 1
        fmt.append(f"{count}{char}" if count > 1 else char)
        pos += pad + count * size
    return "".join(fmt)


def _string_format(pos: int, length: int) -> tuple[str, int]:
    """Padding, uint32 length and the NUL-terminated bytes of a string of ``length`` bytes at ``pos``."""
    pad = (-pos) % 4
    return ("x" * pad) + f"I{length + 1}s", pos + pad + 4 + length + 1


class _Access:
    """Python expressions reading leaves of ``msg``: nested messages are fetched once into locals."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self.names: dict[str, str] = {"": "msg"}

    def owner(self, prefix: str) -> str:
        """The local holding the nested message at dotted ``prefix`` ("" is the message itself)."""
        if prefix not in self.names:
            parent, _, attr = prefix.rpartition(".")
            above = self.owner(parent)
            name = f"p{len(self.names)}"
            self.lines.append(f"    {name} = {above}.{attr}")
            self.names[prefix] = name
        return self.names[prefix]

    def expr(self, path: str) -> str:
        prefix, _, attr = path.rpartition(".")
        return f"{self.owner(prefix)}.{attr}"


#: The pack arguments of an empty string: its length with the NUL, no bytes.
_EMPTY = '1, b""'


def _argument(leaf: Leaf, expr: str, i: int) -> str:
    """The pack argument(s) of one leaf read by ``expr`` (strings are encoded beforehand into ``s<i>``)."""
    if leaf.kind == "string":
        return f"len(s{i}) + 1, s{i}"
    if leaf.kind == "bytes":
        return f"bytes({expr})"
    if leaf.kind == "array":
        return f"*{expr}"
    if leaf.base == "byte":
        return f"octet({expr})"
    return expr


def _field_count(fmt: str) -> int:
    """How many values the struct format ``fmt`` packs."""
    size = struct.calcsize("<" + fmt)
    return len(struct.unpack("<" + fmt, bytes(size)))


def _flat(typename: str, leaves: list[Leaf], head: Head | None) -> Serializer:
    """The generated serializer of a type without sequences: one Struct per tuple of string lengths.

    Every leaf is read by its own attribute load in the generated code (nested messages fetched
    once into locals) and handed to one ``pack`` call as a positional argument: the interpreter
    specializes each load to the message class's slot, which is quicker than one
    ``operator.attrgetter`` over the fields and an argument tuple.
    """
    strings = [i for i, leaf in enumerate(leaves) if leaf.kind == "string"]
    head_fields = head.fields if head else ""

    def layout(lengths: tuple[int, ...]) -> tuple[Callable[..., bytes], bytes]:
        parts: list[str] = []
        pos = 0
        run: list[Leaf] = []
        given = dict(zip(strings, lengths, strict=True))
        for i, leaf in enumerate(leaves):
            if leaf.kind != "string":
                run.append(leaf)
                continue
            parts.append(_run_format(run, pos % 8))
            pos += struct.calcsize("<" + parts[-1])
            run = []
            fmt, pos = _string_format(pos, given[i])
            parts.append(fmt)
        parts.append(_run_format(run, pos % 8))
        pos += struct.calcsize("<" + parts[-1])
        constant = head.constant(4 + pos) if head else b""
        whole = struct.Struct(f"<{len(constant)}s{head_fields}4s" + "".join(parts))
        return whole.pack, constant

    env: dict[str, Any] = {"ENC": ENCAPSULATION_LE, "layout": layout, "cache": {}, "octet": _octet}
    names = [f"h{k}" for k in range(_field_count(head_fields))]
    access = _Access()
    args = [_argument(leaf, access.expr(leaf.path), i) for i, leaf in enumerate(leaves)]
    heads = "".join(n + ", " for n in names)
    lines = [f"def serialize(msg{''.join(', ' + n for n in names)}):", *access.lines]
    if strings:
        # every string empty (the usual header frame_id): the layout built once, no encoding
        lines += [f"    t{i} = {access.expr(leaves[i].path)}" for i in strings]
        env["pack0"], env["constant0"] = layout((0,) * len(strings))
        empty = [_EMPTY if i in strings else arg for i, arg in enumerate(args)]
        lines += [
            "    if " + " and ".join(f't{i} == ""' for i in strings) + ":",
            f"        return pack0(constant0, {heads}ENC, {', '.join(empty)})",
        ]
        # else the cache key: the strings' encoded lengths
        lines += [f"    s{i} = t{i}.encode()" for i in strings]
        one = len(strings) == 1
        key = f"len(s{strings[0]})" if one else "(" + "".join(f"len(s{i}), " for i in strings) + ")"
        lines += [
            f"    key = {key}",
            "    try:",
            "        pack, constant = cache[key]",
            "    except KeyError:",
            f"        pack, constant = cache[key] = layout({'(key,)' if one else 'key'})",
        ]
    else:
        env["pack"], env["constant"] = layout(())
    lines.append(f"    return pack(constant, {heads}ENC, {', '.join(args)})")
    exec(compile("\n".join(lines) + "\n", f"<cdr {typename}>", "exec"), env)
    return env["serialize"]  # type: ignore[no-any-return]


# ---- the general case: field runs written into a bytearray -----------------------------------
Emitter = Callable[[Any, bytearray], None]
_Memo = dict[str, list[Emitter]]


def _align(out: bytearray, size: int) -> None:
    pad = -(len(out) - 4) % size
    if pad:
        out += _PAD[pad]


def _put_string(out: bytearray, text: str) -> None:
    raw = text.encode()
    _align(out, 4)
    out += _U32.pack(len(raw) + 1)
    out += raw
    out += b"\x00"


def _string_emitter(path: str) -> Emitter:
    get = operator.attrgetter(path)

    def emit(msg: Any, out: bytearray) -> None:
        _put_string(out, get(msg))

    return emit


def _run_emitter(run: list[Leaf]) -> Emitter:
    """Primitives, byte arrays and fixed primitive arrays in a row: one Struct per start offset mod 8."""
    packs = tuple(struct.Struct("<" + _run_format(run, a)).pack for a in range(8))
    getter = operator.attrgetter(*(leaf.path for leaf in run))
    single = len(run) == 1

    def convert(values: tuple[Any, ...]) -> list[Any]:
        out: list[Any] = []
        for leaf, value in zip(run, values, strict=True):
            if leaf.kind == "bytes":
                out.append(bytes(value))
            elif leaf.kind == "array":
                out.extend(value)
            elif leaf.base == "byte":
                out.append(_octet(value))
            else:
                out.append(value)
        return out

    def emit(msg: Any, out: bytearray) -> None:
        values = (getter(msg),) if single else getter(msg)
        out += packs[(len(out) - 4) & 7](*convert(values))

    return emit


def _element_writer(store: Typestore, node: tuple[Any, Any], memo: _Memo) -> Callable[[Any, bytearray], None]:
    """Writes one element of an array or sequence described by the rosbags field ``node``."""
    kind, spec = node
    if kind == Nodetype.NAME:
        emitters = _emitters(store, spec, memo)

        def write_message(item: Any, out: bytearray) -> None:
            for e in emitters:
                e(item, out)

        return write_message
    if kind == Nodetype.BASE and spec[0] == "string" and not spec[1]:
        return lambda item, out: _put_string(out, item)
    raise Unsupported(str(node))


def _other_emitter(store: Typestore, leaf: Leaf, memo: _Memo) -> Emitter:
    """A sequence, or an array of strings or messages."""
    kind, spec = leaf.node
    getter = operator.attrgetter(leaf.path)
    inner = spec[0]
    if kind == Nodetype.SEQUENCE and inner[0] == Nodetype.BASE and inner[1][0] in _FORMAT:
        char, size = _FORMAT[inner[1][0]]
        raw = inner[1][0] in _BYTES

        def emit_primitives(msg: Any, out: bytearray) -> None:
            values = getter(msg)
            _align(out, 4)
            out += _U32.pack(len(values))
            if len(values):
                _align(out, size)
                out += bytes(values) if raw else struct.pack(f"<{len(values)}{char}", *values)

        return emit_primitives
    write = _element_writer(store, inner, memo)
    if kind == Nodetype.SEQUENCE:

        def emit_sequence(msg: Any, out: bytearray) -> None:
            items = getter(msg)
            _align(out, 4)
            out += _U32.pack(len(items))
            for item in items:
                write(item, out)

        return emit_sequence

    def emit_array(msg: Any, out: bytearray) -> None:
        for item in getter(msg):
            write(item, out)

    return emit_array


def _emitters(store: Typestore, typename: str, memo: _Memo) -> list[Emitter]:
    """The emitters writing ``typename``'s fields in order (``memo``: those of types already compiled)."""
    if typename in memo:
        return memo[typename]
    out: list[Emitter] = []
    run: list[Leaf] = []
    for leaf in [*leaves(store, typename), None]:
        if leaf is not None and leaf.kind in ("prim", "bytes", "array"):
            run.append(leaf)
            continue
        if run:
            out.append(_run_emitter(run))
            run = []
        if leaf is None:
            break
        if leaf.kind == "string":
            out.append(_string_emitter(leaf.path))
        else:
            out.append(_other_emitter(store, leaf, memo))
    memo[typename] = out
    return out


def _general(store: Typestore, typename: str, head: Head | None) -> Serializer:
    """The serializer of a type with sequences: emitters into a bytearray, then the head."""
    emitters = _emitters(store, typename, {})
    head_pack = struct.Struct("<" + (head.fields if head else "")).pack

    def serialize(msg: Any, *values: Any) -> bytes:
        out = bytearray(ENCAPSULATION_LE)
        for e in emitters:
            e(msg, out)
        if head is None:
            return bytes(out)
        return head.constant(len(out)) + head_pack(*values) + out

    return serialize


def compile_serializer(store: Typestore, typename: str, head: Head | None = None) -> Serializer:
    """A function ``msg (, *head values)`` → CDR bytes with the encapsulation header for ``typename``.

    With ``head``, the bytes start with the head (see :class:`Head`). Types this module does not
    cover (bounded or wide strings) fall back to rosbags' ``serialize_cdr``.
    """
    try:
        fields = leaves(store, typename)
        if fields and all(leaf.kind != "other" for leaf in fields):
            return _flat(typename, fields, head)
        return _general(store, typename, head)
    except Unsupported:
        pass
    head_pack = struct.Struct("<" + (head.fields if head else "")).pack

    def fallback(msg: Any, *values: Any) -> bytes:
        data = bytes(store.serialize_cdr(msg, typename))
        return head.constant(len(data)) + head_pack(*values) + data if head else data

    return fallback
