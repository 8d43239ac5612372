"""The send path of a frame as source lines: clamp, count, raw values, E2E counter, CRC and pack.

What a node sends every cycle, written once for any values: each data signal's value is a constant
or the source of an expression the generated code evaluates (a values tuple's element in the
codec's per-frame sender, an AxleCommand's field in the bridge's send timer, :mod:`eaxle_can.sendplan`).
Every value is clamped into its DBC range (NaN to the value nearest zero) and counted; the raw
values come from one ``struct`` round trip of doubles (:data:`~eaxle_can.layout.ROUNDER`: the same
integers as ``round`` without a float → int conversion per signal; one value alone: ``round``,
quicker then); a 16-bit signal that fills two bytes is one ``H`` field whose CRC contribution is one
look-up by its raw value (:func:`eaxle_can.e2e.crc_word_table`), every other byte one look-up by the
byte (:func:`eaxle_can.e2e.crc_tables`); bytes no signal touches are struct pad bytes. What depends
on constants only — their clamping and clamp count, raw values, bytes and CRC contributions, for a
frame of constants the whole payload of each counter value — is worked out when the lines are
written, by the same code run once.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from typing import Any

from eaxle_can.dbc import FrameSpec, SignalSpec
from eaxle_can.e2e import COUNTER_MASK, crc_tables, crc_word_table
from eaxle_can.expressions import Binding
from eaxle_can.layout import LOW_BITS, ROUNDED_MAX_LENGTH, ROUNDER, Field, byte_parts, is_bit, raw, scaled


def _clamp(s: SignalSpec, v: str, count: str) -> list[str]:
    """Python source clamping ``v`` into the signal's range (NaN: the value nearest zero), counted in ``count``."""
    return [
        f"if not {s.minimum!r} <= {v} <= {s.maximum!r}:",
        f"    {count} += 1",
        f"    {v} = {min(max(0.0, s.minimum), s.maximum)!r} if {v} != {v} else "
        f"({s.minimum!r} if {v} < {s.minimum!r} else {s.maximum!r})",
    ]


def _within(s: SignalSpec, v: str) -> str:
    """Python source of: ``v`` lies in the signal's range (False for NaN)."""
    return f"{s.minimum!r} <= {v} <= {s.maximum!r}"


def _run(lines: Sequence[str], **values: Any) -> dict[str, Any]:
    """The locals after ``lines`` ran on ``values``: generated code evaluated now, on constants."""
    namespace = dict(values)
    exec("\n".join(lines), namespace)
    return namespace


class _Values:
    """A frame's values in generated code: the constants clamped now, the others read and clamped there."""

    def __init__(self, spec: FrameSpec, values: Sequence[Binding], tag: str, payload: bool) -> None:
        signals = spec.data_signals
        if len(values) != len(signals):
            raise ValueError(f"{spec.name} has {len(signals)} data signals, got {len(values)} values")
        counts = f"S{tag}"
        self.local = [f"x{tag}_{i}" for i in range(len(signals))]  # where each varying value is read
        self.constant: dict[int, Any] = {}  # clamped
        self.varying: list[int] = []
        self.lines: list[str] = []
        clamped = 0
        sources = sum(isinstance(v, str) for v in values)
        for i, (s, value) in enumerate(zip(signals, values, strict=True)):
            if not isinstance(value, str):
                done = _run(_clamp(s, "v", "k"), v=value, k=0)
                self.constant[i], clamped = done["v"], clamped + done["k"]
                continue
            self.varying.append(i)
            if value == self.local[i]:
                continue
            if payload or sources > 1:
                self.lines.append(f"{self.local[i]} = {value}")
            else:  # the one value a count reads: read in place
                self.local[i] = f"({value})"
        x, varying = self.local, self.varying
        within = " and ".join(_within(signals[i], x[i]) for i in varying)
        if varying and payload:  # clamped where it runs: the payload is built from the clamped values
            self.lines += [f"if not ({within}):", f"    k{tag} = 0"]
            self.lines += [f"    {line}" for i in varying for line in _clamp(signals[i], x[i], f"k{tag}")]
            self.lines.append(f"    {counts}.clamped += k{tag}")
        elif len(varying) == 1:
            self.lines += [f"if not {within}:", f"    {counts}.clamped += 1"]
        elif varying:
            outside = " + ".join(f"(not {_within(signals[i], x[i])})" for i in varying)
            self.lines += [f"if not ({within}):", f"    {counts}.clamped += {outside}"]
        if clamped:
            self.lines.append(f"{counts}.clamped += {clamped}")
        self.lines.append(f"{counts}.sent += 1")


def _raw_values(
    signals: Sequence[SignalSpec], v: _Values, tag: str, env: dict[str, Any]
) -> tuple[list[str], list[str]]:
    """Lines computing the raw values that vary, and every signal's raw value as source (a constant's: its literal)."""
    lines: list[str] = []
    raws: list[str] = []
    rounded: list[tuple[int, str, str]] = []  # (signal, x + ROUNDER, low-bits code)
    for i, s in enumerate(signals):
        if i in v.constant:
            if is_bit(s) or s.length > ROUNDED_MAX_LENGTH:
                raws.append(repr(int(_run([f"r = {raw(s, 'v')}"], v=v.constant[i])["r"])))
            else:
                width = min(w for w in LOW_BITS if w >= s.length)
                double = _run([f"r = {scaled(s, 'v')} + {ROUNDER!r}"], v=v.constant[i])["r"]
                low = struct.unpack(f"<{LOW_BITS[width]}", struct.pack("<d", double))[0]
                raws.append(repr(low & ((1 << s.length) - 1)))
        elif is_bit(s):
            raws.append(raw(s, v.local[i]))  # compared in place
        elif s.length <= ROUNDED_MAX_LENGTH:
            width = min(w for w in LOW_BITS if w >= s.length)
            rounded.append((i, f"{scaled(s, v.local[i])} + {ROUNDER!r}", LOW_BITS[width]))
            raws.append(f"r{tag}_{i}" if width == s.length else f"(r{tag}_{i} & {(1 << s.length) - 1})")
        else:
            raws.append(f"r{tag}_{i}")
            lines.append(f"r{tag}_{i} = {raw(s, v.local[i])}")
    if len(rounded) == 1:  # one value: ``round`` is quicker than a struct round trip (the same integer)
        i = rounded[0][0]
        raws[i] = f"r{tag}_{i}"
        lines.append(f"r{tag}_{i} = {raw(signals[i], v.local[i])}")
    elif rounded:
        env[f"D{tag}"] = struct.Struct(f"<{len(rounded)}d").pack
        env[f"L{tag}"] = struct.Struct("<" + "".join(code for _, _, code in rounded)).unpack
        targets = "".join(f"r{tag}_{i}, " for i, _, _ in rounded)
        lines.append(f"{targets}= L{tag}(D{tag}({', '.join(source for _, source, _ in rounded)}))")
    return lines, raws


def _pack(
    spec: FrameSpec, fields: Sequence[Field], fixed: set[int], tag: str, env: dict[str, Any]
) -> tuple[list[str], str]:
    """Lines computing the bytes that vary, and the source packing the payload (the CRC first, with E2E).

    ``fields`` are the raw fields (the counter ``c<tag>`` last, with E2E), ``fixed`` the indices of
    those that hold constants.
    """
    signals, e2e, c = spec.data_signals, spec.e2e, f"c{tag}"
    tables = crc_tables(spec.dlc, e2e.data_id_list) if e2e is not None else ()
    header = 2 if e2e is not None else 0  # the E2E header's bytes: the CRC, the counter's
    # a signal of 8 or 16 bits that fills its bytes (none of them the header's) is one struct field
    whole = {
        s.start // 8: i
        for i, s in enumerate(signals)
        if s.start % 8 == 0 and s.length in (8, 16) and s.start >= 8 * header
    }
    lines: list[str] = []
    codes, args, crc = ["<B" if e2e is not None else "<"], [], []
    crc_fixed = 0  # the CRC contributions of the bytes that hold constants only
    small: list[str] = []  # this frame's own byte tables (not the shared word tables)
    j = 1 if e2e is not None else 0  # after the CRC
    while j < spec.dlc:
        if j in whole:
            field = whole[j]
            word = signals[field].length == 16
            codes.append("H" if word else "B")
            args.append(fields[field][0])
            if e2e is not None:
                table = crc_word_table(spec.dlc, j) if word else tables[j]
                if field in fixed:
                    crc_fixed ^= table[int(fields[field][0])]
                else:
                    env[f"W{tag}_{j}"] = table
                    crc.append(f"W{tag}_{j}[{fields[field][0]}]")
            j += 2 if word else 1
            continue
        parts = byte_parts(fields, j)
        known = 0
        for k, part in parts:
            if k in fixed:
                known |= _run([f"b = {part}"])["b"]
        moving = [part for k, part in parts if k not in fixed]
        if not moving and not known:
            codes.append("x")  # a pad byte is zero, and adds nothing to the CRC (T[j][0] = 0)
        elif not moving:
            codes.append("B")
            args.append(repr(known))
            crc_fixed ^= tables[j][known] if e2e is not None else 0
        elif e2e is not None and moving == [c]:  # the counter and constants: byte and CRC term by the counter
            codes.append("B")
            args.append(f"{c} | {known}" if known else c)
            env[f"Q{tag}_{j}"] = tuple(tables[j][known | n] for n in range(COUNTER_MASK + 1))
            crc.append(f"Q{tag}_{j}[{c}]")
            small.append(f"Q{tag}_{j}")
        else:
            codes.append("B")
            lines.append(f"b{tag}_{j} = {' | '.join(moving + ([repr(known)] if known else []))}")
            args.append(f"b{tag}_{j}")
            if e2e is not None:
                env[f"T{tag}_{j}"] = tables[j]
                crc.append(f"T{tag}_{j}[b{tag}_{j}]")
                small.append(f"T{tag}_{j}")
        j += 1
    if small and crc_fixed:  # the constants' CRC contribution folded into a byte table: one xor less
        env[small[0]] = tuple(t ^ crc_fixed for t in env[small[0]])
        crc_fixed = 0
    if e2e is not None:
        args.insert(0, " ^ ".join(crc + ([repr(crc_fixed)] if crc_fixed or not crc else [])))
    env[f"M{tag}"] = struct.Struct("".join(codes)).pack
    return lines, f"M{tag}({', '.join(args)})"


def send_lines(spec: FrameSpec, values: Sequence[Binding], tag: str, payload: bool) -> tuple[list[str], dict[str, Any]]:
    """One frame's send path as source lines for a generated function, and the globals they use.

    ``values`` are the data signals' values in DBC order: a constant, or the source of an expression
    evaluated where the lines run (a source that is the lines' own local ``x<tag>_<i>`` of signal i
    is taken as already set there). The lines clamp every value into its range and count it in
    ``S<tag>.clamped``, count the frame in ``S<tag>.sent``, step the E2E counter of ``P<tag>`` and,
    with ``payload``, leave the protected payload in the local ``d<tag>``; without, they only count
    and step the counter (what a payload nobody takes needs). The caller provides the globals
    ``P<tag>`` (the frame's :class:`~eaxle_can.e2e.Profile2Protector`, for a protected frame) and
    ``S<tag>`` (its :class:`~eaxle_can.codec.SendCounts`); the returned mapping holds the others,
    each named with ``tag``.
    """
    v = _Values(spec, values, tag, payload)
    counter, e2e, c = f"P{tag}", spec.e2e, f"c{tag}"
    following = f"({counter}.counter + 1) & {COUNTER_MASK}"
    if not payload:
        return v.lines + ([f"{counter}.counter = {following}"] if e2e is not None else []), {}
    step = [f"{c} = {following}", f"{counter}.counter = {c}"] if e2e is not None else []
    env: dict[str, Any] = {}
    raw_lines, raws = _raw_values(spec.data_signals, v, tag, env)
    fields = [(r, s.start, s.length) for r, s in zip(raws, spec.data_signals, strict=True)]
    if e2e is not None:
        fields.append((c, 8, 4))  # the counter in bits 8–11; byte 0 is the CRC
    byte_lines, pack = _pack(spec, fields, set(v.constant), tag, env)
    lines = v.lines + raw_lines + step + byte_lines
    if v.varying:
        return [*lines, f"d{tag} = {pack}"], env
    if e2e is not None:  # constants only: the payload of each counter value, packed now
        env[f"PAY{tag}"] = tuple(eval(pack, {**env, c: n}) for n in range(COUNTER_MASK + 1))
        return [*lines, f"d{tag} = PAY{tag}[{c}]"], env
    env[f"PAY{tag}"] = eval(pack, env)
    return [*lines, f"d{tag} = PAY{tag}"], env


def send_path(spec: FrameSpec) -> tuple[str, dict[str, Any]]:
    """Source of ``sender(values)`` and ``skip(values)`` (values in DBC order) and the globals they need.

    :func:`send_lines` with every value read from ``values``: ``sender`` returns the payload,
    ``skip`` only counts and steps the counter. Their globals besides those returned: ``P``, the
    frame's :class:`~eaxle_can.e2e.Profile2Protector`, and ``S``, its :class:`~eaxle_can.codec.SendCounts`.
    """
    names = [f"x_{i}" for i in range(len(spec.data_signals))]
    unpack = [f"{', '.join(names)}, = values"] if names else []
    send, env = send_lines(spec, names, "", True)
    skip, _ = send_lines(spec, names, "", False)

    def body(lines: Sequence[str]) -> str:
        return "".join(f"    {line}\n" for line in lines)

    return f"def sender(values):\n{body([*unpack, *send, 'return d'])}\ndef skip(values):\n{body(unpack + skip)}", env
