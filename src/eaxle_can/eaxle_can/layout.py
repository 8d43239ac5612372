"""A frame's bit layout as Python source: raw values of physical ones, and each byte from the raw values.

The pieces the generated codec (:mod:`eaxle_can.codec`) and send path (:mod:`eaxle_can.sendpath`)
are written from. cantools' rules: ``raw = round((phys − offset)/scale)`` in the field's two's
complement, little-endian (Intel) signals, bit ``8·j + b`` is bit ``b`` of byte ``j``.
"""

from __future__ import annotations

from collections.abc import Sequence

from eaxle_can.dbc import SignalSpec

#: 1.5·2^52. For a double |x| < 2^51, ``x + ROUNDER`` is exactly ROUNDER plus the integer nearest x,
#: ties to even (IEEE round-to-nearest on the spacing 1 of doubles in [2^52, 2^53); ROUNDER is even),
#: which is Python's ``round(x)``; the sum's low mantissa bits hold that integer in two's complement.
ROUNDER = 6755399441055744.0
#: struct codes reading the low 8, 16 or 32 bits of a little-endian double.
LOW_BITS = {8: "B7x", 16: "H6x", 32: "I4x"}
#: Signals up to this length may take their raw value from :data:`ROUNDER` (the rest: ``round``).
ROUNDED_MAX_LENGTH = 32

#: A raw field: the Python source of its raw value, its start bit, its length.
Field = tuple[str, int, int]


def is_bit(s: SignalSpec) -> bool:
    """A 1-bit [0, 1] signal of scale 1: its raw value is ``v > 0.5``, which is ``round(v)`` in its range."""
    return (s.length, s.signed, s.scale, s.offset, s.minimum, s.maximum) == (1, False, 1.0, 0.0, 0.0, 1.0)


def scaled(s: SignalSpec, v: str) -> str:
    """Python source of ``(v − offset)/scale``; offset 0 and scale 1 left out (``v - 0.0``, ``v / 1.0`` are ``v``)."""
    x = v if s.offset == 0.0 else f"({v} - {s.offset!r})"
    return x if s.scale == 1.0 else f"{x} / {s.scale!r}"


def raw(s: SignalSpec, v: str) -> str:
    """Python source of the raw value (0 ≤ raw < 2^length, two's complement) of physical value ``v``.

    cantools' rounding.
    """
    if is_bit(s):
        return f"({v} > 0.5)"
    return f"(round({scaled(s, v)}) & {(1 << s.length) - 1})"


def pieces(start: int, length: int, byte: int) -> tuple[int, int, int] | None:
    """Where bits ``start…start+length−1`` meet byte ``byte``: (shift in the field, shift in the byte, bits)."""
    lo, hi = max(start, 8 * byte), min(start + length, 8 * byte + 8)
    return None if lo >= hi else (lo - start, lo - 8 * byte, hi - lo)


def byte_parts(fields: Sequence[Field], byte: int) -> list[tuple[int, str]]:
    """Python source of each field's bits in byte ``byte``, with the field's index."""
    parts = []
    for k, (value, start, length) in enumerate(fields):
        piece = pieces(start, length, byte)
        if piece is None:
            continue
        shift, pos, bits = piece
        x = value if shift == 0 else f"({value} >> {shift})"
        if shift + bits < length:  # the field goes on above this byte: keep only this byte's bits
            x = f"({x} & {(1 << bits) - 1})"
        parts.append((k, x if pos == 0 else f"{x} << {pos}"))
    return parts


def byte(fields: Sequence[Field], j: int) -> str:
    """Python source of byte ``j`` from raw fields."""
    return " | ".join(x for _, x in byte_parts(fields, j)) or "0"
