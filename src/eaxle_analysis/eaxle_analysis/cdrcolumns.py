"""Columns of chosen fields straight from CDR payloads, without building message objects.

A recorded run holds up to ~200 000 messages; rosbags' ``deserialize_cdr`` builds each one as an
object (≈9 µs for an AxleState). Analysis needs a few fields of every message as numpy arrays, so
this module lays out the fields of a type once, from the bag's own message definitions, and reads
every message of one layout with a single structured ``numpy.frombuffer`` over the concatenated
payloads.

CDR (little endian, the encapsulation ``00 01``) aligns each primitive to its size, counted from
the end of the 4-byte encapsulation header; a string is a uint32 length (with its NUL), the bytes
and the NUL. A message's layout therefore depends only on the lengths of its strings: messages are
grouped by (payload length, string lengths) and each group is read at once. Types with sequences or
arrays of anything but bytes, and big-endian payloads, go through rosbags instead.
"""

from __future__ import annotations

import operator
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray
from rosbags.interfaces import Nodetype
from rosbags.typesys.store import Typestore

from eaxle_runtime.cdr import Leaf, Unsupported, leaves

_ENCAPSULATION = 4
_CDR_LE = 0x01  # second byte of the encapsulation header: CDR, little endian

_DTYPE = {
    "bool": ("?", 1), "byte": ("u1", 1), "char": ("u1", 1),
    "int8": ("i1", 1), "uint8": ("u1", 1), "int16": ("<i2", 2), "uint16": ("<u2", 2),
    "int32": ("<i4", 4), "uint32": ("<u4", 4), "int64": ("<i8", 8), "uint64": ("<u8", 8),
    "float32": ("<f4", 4), "float64": ("<f8", 8),
}  # fmt: skip


class UnknownField(KeyError):
    """A requested field is not part of the message type."""


def _fixed_leaves(store: Typestore, typename: str) -> tuple[Leaf, ...]:
    """``typename``'s wire layout (:func:`eaxle_runtime.cdr.leaves`) if every leaf is a primitive, string or bytes."""
    out = tuple(leaves(store, typename))
    for leaf in out:
        if leaf.kind not in ("prim", "string", "bytes"):
            raise Unsupported(leaf.path)
    return out


def _run_size(run: Sequence[Leaf], start: int) -> int:
    """Bytes a run of fixed leaves takes, with its padding, from an offset ≡ ``start`` (mod 8)."""
    pos = start
    for leaf in run:
        pos = _advance(leaf, pos)[1]
    return pos - start


def _advance(leaf: Leaf, pos: int) -> tuple[int, int]:
    """(offset of ``leaf``, position after it) for a fixed-size leaf starting the search at ``pos``."""
    if leaf.kind == "bytes":
        return pos, pos + leaf.count
    size = _DTYPE[leaf.base][1]
    start = pos + (-pos) % size
    return start, start + size


def field_paths(store: Typestore, typename: str) -> frozenset[str]:
    """Every dotted field path of ``typename``, nested messages and their fields included."""
    out: set[str] = set()

    def walk(name: str, prefix: str) -> None:
        for field, (kind, spec) in store.fielddefs[name][1]:
            out.add(f"{prefix}{field}")
            if kind == Nodetype.NAME:
                walk(str(spec), f"{prefix}{field}.")

    walk(typename, "")
    return frozenset(out)


class ColumnDecoder:
    """Decode chosen fields of many CDR payloads of one type into numpy columns.

    ``fields`` are dotted paths into the message (``header.stamp.sec``, ``motor_torque_left``).
    Strings come back as arrays of ``str`` (dtype object), ``uint8[N]`` fields as (n, N) arrays.
    """

    def __init__(self, store: Typestore, typename: str, fields: Sequence[str]) -> None:
        self.store = store
        self.typename = typename
        self.fields = tuple(fields)
        try:
            self._leaves: tuple[Leaf, ...] | None = _fixed_leaves(store, typename)
        except Unsupported:
            self._leaves = None
        known = field_paths(store, typename)
        for f in self.fields:
            if f not in known:
                raise UnknownField(f"{typename} has no field {f!r}")

    @property
    def fast(self) -> bool:
        """True when the type's layout is covered by the structured-array path."""
        return self._leaves is not None

    # ---- layout ----------------------------------------------------------------------------
    def _scan_plan(self) -> tuple[tuple[int, ...] | None, ...]:
        """Per run of fixed leaves before a string, its size by start offset mod 8; None marks a string.

        Only what precedes the last string matters for finding the string lengths.
        """
        assert self._leaves is not None
        plan: list[tuple[int, ...] | None] = []
        run: list[Leaf] = []
        last = max((i for i, leaf in enumerate(self._leaves) if leaf.kind == "string"), default=-1)
        for leaf in self._leaves[: last + 1]:
            if leaf.kind != "string":
                run.append(leaf)
                continue
            if run:
                plan.append(tuple(_run_size(run, a) for a in range(8)))
                run = []
            plan.append(None)
        return tuple(plan)

    def _string_lengths(self, raw: bytes, plan: tuple[tuple[int, ...] | None, ...]) -> tuple[int, ...]:
        """The length fields (with the NUL) of every string of one payload, in wire order."""
        pos = 0
        lens: list[int] = []
        for step in plan:
            if step is None:
                pos += (-pos) % 4
                off = _ENCAPSULATION + pos
                n = int.from_bytes(raw[off : off + 4], "little")
                lens.append(n)
                pos += 4 + n
            else:
                pos += step[pos & 7]
        return tuple(lens)

    def _layout(self, lens: tuple[int, ...], size: int) -> np.dtype[Any]:
        """The structured dtype of a payload whose strings have lengths ``lens``."""
        assert self._leaves is not None
        wanted = set(self.fields)
        names: list[str] = []
        formats: list[Any] = []
        offsets: list[int] = []
        pos = 0
        k = 0
        for leaf in self._leaves:
            if leaf.kind == "string":
                pos += (-pos) % 4
                n = lens[k]
                k += 1
                start = pos + 4
                pos += 4 + n
                fmt: Any = f"S{max(n - 1, 1)}"
            else:
                start, pos = _advance(leaf, pos)
                fmt = ("u1", (leaf.count,)) if leaf.kind == "bytes" else _DTYPE[leaf.base][0]
            if leaf.path in wanted:
                names.append(leaf.path)
                formats.append(fmt)
                offsets.append(_ENCAPSULATION + start)
        if _ENCAPSULATION + pos > size:
            raise ValueError(f"{self.typename}: payload of {size} bytes is shorter than its layout")
        return np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": size})

    # ---- decoding --------------------------------------------------------------------------
    def decode(self, raws: Sequence[bytes]) -> dict[str, NDArray[Any]]:
        """One array per requested field, in message order."""
        if not self.fields:
            return {}
        if self._leaves is None or any(len(r) < _ENCAPSULATION or r[1] != _CDR_LE for r in raws):
            return self._decode_objects(raws)
        plan = self._scan_plan()
        lengths = self._string_lengths
        groups: dict[tuple[int, tuple[int, ...]], list[int]] = {}
        for i, raw in enumerate(raws):
            groups.setdefault((len(raw), lengths(raw, plan)), []).append(i)
        parts: list[tuple[NDArray[np.intp], NDArray[Any]]] = []
        for (size, lens), idx in groups.items():
            dtype = self._layout(lens, size)
            block = np.frombuffer(b"".join(raws[i] for i in idx), dtype=dtype)
            parts.append((np.asarray(idx, dtype=np.intp), block))
        return {f: self._assemble(f, parts, len(raws)) for f in self.fields}

    def _assemble(self, field: str, parts: list[tuple[NDArray[np.intp], NDArray[Any]]], n: int) -> NDArray[Any]:
        first = parts[0][1][field] if parts else np.zeros(0)
        if first.dtype.kind == "S":
            out: NDArray[Any] = np.empty(n, dtype=object)
            for idx, block in parts:
                out[idx] = [b.decode("utf-8", errors="replace") for b in block[field].tolist()]
            return out
        out = np.empty((n, *first.shape[1:]), dtype=first.dtype)
        for idx, block in parts:
            out[idx] = block[field]
        return out

    def _decode_objects(self, raws: Sequence[bytes]) -> dict[str, NDArray[Any]]:
        """The general path: rosbags builds each message, the fields are read off it."""
        getters = [operator.attrgetter(f) for f in self.fields]
        values: list[list[Any]] = [[] for _ in self.fields]
        for raw in raws:
            msg = self.store.deserialize_cdr(raw, self.typename)
            for column, get in zip(values, getters, strict=True):
                column.append(get(msg))
        out: dict[str, NDArray[Any]] = {}
        for f, column in zip(self.fields, values, strict=True):
            if column and isinstance(column[0], str):
                arr: NDArray[Any] = np.empty(len(column), dtype=object)
                arr[:] = column
                out[f] = arr
            else:
                out[f] = np.asarray(column)
        return out
