"""A codec compiled from the DBC: each frame's encoder and decoder generated as straight-line Python.

cantools' strict ``Message.encode`` costs several µs per frame. :class:`FrameCodec` does the same
work with the bit layout resolved once, at construction, from the frame's :class:`FrameSpec`
(itself read from cantools' Database → Message → Signal objects): it generates, per frame, Python
source in which each byte of the frame is one expression of the signals' raw values (shifts and
masks resolved, constants inlined) and the bytes are packed by one precompiled ``struct.Struct``.
The rules are cantools': ``raw = round((phys − offset)/scale)``, ``phys = raw·scale + offset``,
and a value is in range when it lies within ``[min − |scale|·1e-6, max + |scale|·1e-6]``. The
tests prove it byte-exact against cantools over every signal's range, and against the C codec
cantools generates.

The send path (:meth:`FrameCodec.sender`) clamps, encodes, E2E-protects and counts in one generated
function, built for what a node sends every cycle: the counter comes from an
:class:`~eaxle_can.e2e.Profile2Protector`; the values are rounded to raw integers by one ``struct``
round trip of doubles (:data:`ROUNDER`: the same integers as ``round``, without a float → int
conversion per signal); a 16-bit signal that fills two bytes is packed as one ``H`` field and adds
its CRC contribution in one look-up by its raw value (:func:`eaxle_can.e2e.crc_word_table`), every
other byte in one look-up by the byte (:func:`eaxle_can.e2e.crc_tables`); bytes no signal touches
are struct pad bytes. The tests hold it byte for byte to cantools' encoder and Profile 2 CRC.
Its source comes from :func:`send_lines`, which also writes it for values that are constants or
expressions of a generated function's arguments (the bridge's send timer, :mod:`eaxle_can.sendplan`):
what depends on constants only is worked out when the code is generated, and a single value to
round is rounded by ``round``.

Values are the frame's *data signals* (all but the E2E CRC and counter) in DBC start-bit order.
"""

from __future__ import annotations

import functools
import math
import struct
from collections.abc import Callable, Mapping, Sequence
from types import CodeType
from typing import Any

from eaxle_can.dbc import BusSpec, DbcError, FrameSpec, SignalSpec
from eaxle_can.e2e import COUNTER_MASK, Profile2Protector, crc_tables, crc_word_table
from eaxle_can.expressions import Binding

#: cantools' range tolerance, in units of the signal's scale.
RANGE_TOLERANCE = 1e-6
#: 1.5·2^52. For a double |x| < 2^51, ``x + ROUNDER`` is exactly ROUNDER plus the integer nearest x,
#: ties to even (IEEE round-to-nearest on the spacing 1 of doubles in [2^52, 2^53); ROUNDER is even),
#: which is Python's ``round(x)``; the sum's low mantissa bits hold that integer in two's complement.
ROUNDER = 6755399441055744.0
#: struct codes reading the low 8, 16 or 32 bits of a little-endian double.
_LOW_BITS = {8: "B7x", 16: "H6x", 32: "I4x"}
#: Signals up to this length take their raw value from :data:`ROUNDER` (the rest: ``round``).
_ROUNDED_MAX_LENGTH = 32


class EncodeError(ValueError):
    """A value cannot be encoded: not a finite number inside the signal's range."""


class SendCounts:
    """What one frame's send path did: payloads built (``sent``) and values clamped into range (``clamped``)."""

    __slots__ = ("clamped", "sent")

    def __init__(self) -> None:
        self.sent = 0
        self.clamped = 0


class RangeError(ValueError):
    """A received frame holds a raw value outside its signal's DBC range."""

    def __init__(self, frame: str, signal: str) -> None:
        super().__init__(f"{frame}.{signal} is outside its DBC range")
        self.frame = frame
        self.signal = signal


def _raw_bounds(s: SignalSpec, frame: str) -> tuple[int, int]:
    """The raw values whose physical value lies in the signal's range (with cantools' tolerance)."""
    tol = abs(s.scale) * RANGE_TOLERANCE
    lo = math.floor((s.minimum - s.offset) / s.scale) - 1
    while lo * s.scale + s.offset < s.minimum - tol:
        lo += 1
    hi = math.ceil((s.maximum - s.offset) / s.scale) + 1
    while hi * s.scale + s.offset > s.maximum + tol:
        hi -= 1
    if lo < s.raw_low or hi > s.raw_high or lo > hi:
        raise DbcError(f"{frame}.{s.name}: range [{s.minimum}, {s.maximum}] does not fit its {s.length}-bit field")
    return lo, hi


def _is_bit(s: SignalSpec) -> bool:
    """A 1-bit [0, 1] signal of scale 1: its raw value is ``v > 0.5``, which is ``round(v)`` in its range."""
    return (s.length, s.signed, s.scale, s.offset, s.minimum, s.maximum) == (1, False, 1.0, 0.0, 0.0, 1.0)


def _scaled(s: SignalSpec, v: str) -> str:
    """Python source of ``(v − offset)/scale``; offset 0 and scale 1 left out (``v - 0.0``, ``v / 1.0`` are ``v``)."""
    x = v if s.offset == 0.0 else f"({v} - {s.offset!r})"
    return x if s.scale == 1.0 else f"{x} / {s.scale!r}"


def _raw(s: SignalSpec, v: str) -> str:
    """Python source of the raw value (0 ≤ raw < 2^length, two's complement) of physical value ``v``.

    cantools' rounding.
    """
    if _is_bit(s):
        return f"({v} > 0.5)"
    return f"(round({_scaled(s, v)}) & {(1 << s.length) - 1})"


def _pieces(start: int, length: int, byte: int) -> tuple[int, int, int] | None:
    """Where bits ``start…start+length−1`` meet byte ``byte``: (shift in the field, shift in the byte, bits)."""
    lo, hi = max(start, 8 * byte), min(start + length, 8 * byte + 8)
    return None if lo >= hi else (lo - start, lo - 8 * byte, hi - lo)


def _byte_parts(fields: Sequence[tuple[str, int, int]], byte: int) -> list[tuple[int, str]]:
    """Python source of each field's bits in byte ``byte`` (raw fields: expression, start bit, length), by field."""
    parts = []
    for k, (raw, start, length) in enumerate(fields):
        piece = _pieces(start, length, byte)
        if piece is None:
            continue
        shift, pos, bits = piece
        x = raw if shift == 0 else f"({raw} >> {shift})"
        if shift + bits < length:  # the field goes on above this byte: keep only this byte's bits
            x = f"({x} & {(1 << bits) - 1})"
        parts.append((k, x if pos == 0 else f"{x} << {pos}"))
    return parts


def _byte(fields: Sequence[tuple[str, int, int]], byte: int) -> str:
    """Python source of byte ``byte`` from raw fields (expression, start bit, length)."""
    return " | ".join(x for _, x in _byte_parts(fields, byte)) or "0"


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


def send_lines(spec: FrameSpec, values: Sequence[Binding], tag: str, payload: bool) -> tuple[list[str], dict[str, Any]]:
    """One frame's send path as source lines for a generated function, and the globals they use.

    ``values`` are the data signals' values in DBC order: a constant, or the source of an expression
    evaluated where the lines run (a source that is the lines' own local ``x<tag>_<i>`` of signal i
    is taken as already set there). The lines clamp every value into its DBC range (NaN to the
    value nearest zero) and count it in ``S<tag>.clamped``, count the frame in ``S<tag>.sent``,
    step the E2E counter of ``P<tag>`` and, with ``payload``, leave the protected payload in the
    local ``d<tag>``: raw values from one ``struct`` round trip of doubles (of one value, ``round``: the
    same integer, quicker alone), a 16-bit signal that fills
    two bytes one ``H`` field and one CRC look-up by its raw value, every other byte one look-up.
    Without ``payload`` they only count and step the counter (what a payload nobody takes needs).
    What depends on constants only — their clamping and count, raw values, bytes and CRC
    contributions, for a frame of constants the whole payload per counter value — is worked out
    here, by the same code run once. The caller provides the globals ``P<tag>`` (the frame's
    :class:`~eaxle_can.e2e.Profile2Protector`, for a protected frame) and ``S<tag>`` (its
    :class:`SendCounts`); the returned mapping holds the others, each named with ``tag``.
    """
    signals = spec.data_signals
    if len(values) != len(signals):
        raise ValueError(f"{spec.name} has {len(signals)} data signals, got {len(values)} values")
    counts, counter, e2e = f"S{tag}", f"P{tag}", spec.e2e
    x = [f"x{tag}_{i}" for i in range(len(signals))]
    lines: list[str] = []
    constant: dict[int, Any] = {}
    varying: list[int] = []
    clamped_now = 0
    for i, (s, value) in enumerate(zip(signals, values, strict=True)):
        if not isinstance(value, str):
            done = _run(_clamp(s, "v", "k"), v=value, k=0)
            constant[i], clamped_now = done["v"], clamped_now + done["k"]
        elif payload or len([v for v in values if isinstance(v, str)]) > 1:
            varying.append(i)
            if value != x[i]:
                lines.append(f"{x[i]} = {value}")
        else:  # the one value a count reads: read in place
            varying.append(i)
            x[i] = f"({value})" if value != x[i] else value
    if varying and payload:
        within = " and ".join(_within(signals[i], x[i]) for i in varying)
        lines += [f"if not ({within}):", f"    k{tag} = 0"]
        lines += [f"    {line}" for i in varying for line in _clamp(signals[i], x[i], f"k{tag}")]
        lines.append(f"    {counts}.clamped += k{tag}")
    elif len(varying) == 1:
        lines += [f"if not {_within(signals[varying[0]], x[varying[0]])}:", f"    {counts}.clamped += 1"]
    elif varying:
        within = " and ".join(_within(signals[i], x[i]) for i in varying)
        outside = " + ".join(f"(not {_within(signals[i], x[i])})" for i in varying)
        lines += [f"if not ({within}):", f"    {counts}.clamped += {outside}"]
    if clamped_now:
        lines.append(f"{counts}.clamped += {clamped_now}")
    lines.append(f"{counts}.sent += 1")
    step = f"({counter}.counter + 1) & {COUNTER_MASK}"
    if not payload:
        return [*lines, f"{counter}.counter = {step}"] if e2e is not None else lines, {}
    env: dict[str, Any] = {}
    # raw values: bits compared in place, the rest rounded by one struct round trip of doubles (or one ``round``)
    raw: dict[int, str] = {}
    rounded: list[tuple[int, str, str]] = []  # (signal, x + ROUNDER, low-bits code)
    for i, s in enumerate(signals):
        if _is_bit(s):
            raw[i] = _raw(s, x[i]) if i in varying else repr(int(_run([f"r = {_raw(s, 'v')}"], v=constant[i])["r"]))
        elif s.length <= _ROUNDED_MAX_LENGTH:
            width = min(w for w in _LOW_BITS if w >= s.length)
            code, mask = _LOW_BITS[width], (1 << s.length) - 1
            if i in varying:
                rounded.append((i, f"{_scaled(s, x[i])} + {ROUNDER!r}", code))
                raw[i] = f"r{tag}_{i}" if width == s.length else f"(r{tag}_{i} & {mask})"
            else:
                double = _run([f"r = {_scaled(s, 'v')} + {ROUNDER!r}"], v=constant[i])["r"]
                raw[i] = repr(struct.unpack(f"<{code}", struct.pack("<d", double))[0] & mask)
        elif i in varying:
            raw[i] = f"r{tag}_{i}"
            lines.append(f"r{tag}_{i} = {_raw(s, x[i])}")
        else:
            raw[i] = repr(_run([f"r = {_raw(s, 'v')}"], v=constant[i])["r"])
    if len(rounded) == 1:  # one value: ``round`` is quicker than a struct round trip (the same integer)
        i = rounded[0][0]
        raw[i] = f"r{tag}_{i}"
        lines.append(f"r{tag}_{i} = {_raw(signals[i], x[i])}")
    elif rounded:
        env[f"D{tag}"] = struct.Struct(f"<{len(rounded)}d").pack
        env[f"L{tag}"] = struct.Struct("<" + "".join(code for _, _, code in rounded)).unpack
        targets = "".join(f"r{tag}_{i}, " for i, _, _ in rounded)
        lines.append(f"{targets}= L{tag}(D{tag}({', '.join(source for _, source, _ in rounded)}))")
    fixed = {i for i in range(len(signals)) if i not in varying}
    fields = [(raw[i], s.start, s.length) for i, s in enumerate(signals)]
    tables = crc_tables(spec.dlc, e2e.data_id_list) if e2e is not None else ()
    c = f"c{tag}"
    if e2e is not None:
        fields.append((c, 8, 4))  # the counter in bits 8–11; byte 0 is the CRC
        lines += [f"{c} = {step}", f"{counter}.counter = {c}"]
    header = 2 if e2e is not None else 0  # the E2E header's bytes: the CRC, the counter's
    # a signal of 8 or 16 bits that fills its bytes (none of them the header's) is one struct field
    whole = {
        s.start // 8: i
        for i, s in enumerate(signals)
        if s.start % 8 == 0 and s.length in (8, 16) and s.start >= 8 * header
    }
    codes, args, crc = ["<B" if e2e is not None else "<"], [], []
    crc_fixed = 0  # the CRC contributions of the bytes that hold constants only
    small: list[str] = []  # the byte tables of this frame's own (not the shared word tables)
    j = 1 if e2e is not None else 0  # after the CRC
    while j < spec.dlc:
        if j in whole:
            field = whole[j]
            word = signals[field].length == 16
            codes.append("H" if word else "B")
            args.append(raw[field])
            if e2e is not None:
                table = crc_word_table(spec.dlc, j) if word else tables[j]
                if field in fixed:
                    crc_fixed ^= table[int(raw[field])]
                else:
                    env[f"W{tag}_{j}"] = table
                    crc.append(f"W{tag}_{j}[{raw[field]}]")
            j += 2 if word else 1
            continue
        parts = _byte_parts(fields, j)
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
    pack = f"M{tag}({', '.join(args)})"
    if varying:
        lines.append(f"d{tag} = {pack}")
    elif e2e is not None:  # constants only: the payload of each counter value, packed now
        env[f"PAY{tag}"] = tuple(eval(pack, {**env, c: n}) for n in range(COUNTER_MASK + 1))
        lines.append(f"d{tag} = PAY{tag}[{c}]")
    else:
        env[f"PAY{tag}"] = eval(pack, env)
        lines.append(f"d{tag} = PAY{tag}")
    return lines, env


def _send_path(spec: FrameSpec) -> tuple[str, dict[str, Any]]:
    """Source of ``sender(values)`` and ``skip(values)`` (values in DBC order) and the globals they need.

    :func:`send_lines` with every value read from ``values``: ``sender`` returns the payload,
    ``skip`` only counts and steps the counter. Their globals besides those returned: ``P``, the
    frame's :class:`~eaxle_can.e2e.Profile2Protector`, and ``S``, its :class:`SendCounts`.
    """
    names = [f"x_{i}" for i in range(len(spec.data_signals))]
    unpack = [f"{', '.join(names)}, = values"] if names else []
    send, env = send_lines(spec, names, "", True)
    skip, _ = send_lines(spec, names, "", False)

    def body(lines: Sequence[str]) -> str:
        return "".join(f"    {line}\n" for line in lines)

    return f"def sender(values):\n{body([*unpack, *send, 'return d'])}\ndef skip(values):\n{body(unpack + skip)}", env


@functools.cache
def _code(source: str, name: str) -> CodeType:
    """``source`` compiled once per process (every receiver and transmitter of a DBC shares it)."""
    return compile(source, f"<eaxle_can codec {name}>", "exec")


def compile_functions(source: str, name: str, env: dict[str, Any]) -> dict[str, Any]:
    """The functions ``source`` defines, with ``env`` as their globals (the code compiled once per process)."""
    namespace = dict(env)
    exec(_code(source, name), namespace)
    return namespace


class FrameCodec:
    """Encoder/decoder of one frame's data signals, compiled from its :class:`FrameSpec`."""

    def __init__(self, spec: FrameSpec) -> None:
        self.spec = spec
        self.name = spec.name
        self.dlc = spec.dlc
        signals = spec.data_signals
        self.names: tuple[str, ...] = tuple(s.name for s in signals)
        self.low: tuple[float, ...] = tuple(s.minimum for s in signals)
        self.high: tuple[float, ...] = tuple(s.maximum for s in signals)
        tol = [abs(s.scale) * RANGE_TOLERANCE for s in signals]
        #: the accepted range of each signal, cantools' tolerance included
        self.bounds = tuple((s.minimum - t, s.maximum + t) for s, t in zip(signals, tol, strict=True))
        raw_bounds = [_raw_bounds(s, spec.name) for s in signals]
        v = [f"v{i}" for i in range(len(signals))]
        unpack = f"    {', '.join(v)}, = values\n" if signals else ""
        raws = "".join(f"    r{i} = {_raw(s, x)}\n" for i, (s, x) in enumerate(zip(signals, v, strict=True)))
        fields = [(f"r{i}", s.start, s.length) for i, s in enumerate(signals)]
        data = [_byte(fields, j) for j in range(self.dlc)]
        in_range = " and ".join(f"{lo!r} <= {x} <= {hi!r}" for (lo, hi), x in zip(self.bounds, v, strict=True))
        send_source, send_env = _send_path(spec)
        decoded = []
        for i, (s, (lo, hi)) in enumerate(zip(signals, raw_bounds, strict=True)):
            parts = []
            for j in range(self.dlc):
                piece = _pieces(s.start, s.length, j)
                if piece is not None:
                    shift, pos, bits = piece
                    x = f"b{j}" if pos == 0 else f"(b{j} >> {pos})"
                    x = x if pos + bits == 8 else f"({x} & {(1 << bits) - 1})"
                    parts.append(x if shift == 0 else f"{x} << {shift}")
            decoded.append(f"    r{i} = {' | '.join(parts)}\n")
            if s.signed:
                decoded.append(f"    if r{i} > {(1 << (s.length - 1)) - 1}:\n        r{i} -= {1 << s.length}\n")
            if (lo, hi) != (s.raw_low, s.raw_high):  # else every raw value the field holds is in range
                decoded.append(f"    if strict and not {lo} <= r{i} <= {hi}:\n")
                decoded.append(f"        raise RangeError(NAME, {s.name!r})\n")
        phys = "".join(f"r{i} * {s.scale!r} + {s.offset!r}, " for i, s in enumerate(signals))
        unpacked = ", ".join(f"b{j}" for j in range(self.dlc))
        self.source = (
            f"def encode(values):\n{unpack}    if not ({in_range or 'True'}):\n        raise out_of_range(values)\n"
            f"{raws}    return PACK({', '.join(data)})\n\n"
            f"{send_source}\n"
            f"def decode(data, strict):\n    {unpacked}, = data\n{''.join(decoded)}    return ({phys})\n"
        )
        env: dict[str, Any] = {
            "out_of_range": self._out_of_range,
            "RangeError": RangeError,
            "NAME": spec.name,
            "PACK": struct.Struct(f"{self.dlc}B").pack,
        }
        env.update(send_env)
        self._env = env
        compiled = compile_functions(self.source, spec.name, env)
        self._encode: Callable[[Sequence[float]], bytes] = compiled["encode"]
        self._decode: Callable[[bytes | bytearray, bool], tuple[float, ...]] = compiled["decode"]

    def _out_of_range(self, values: Sequence[float]) -> EncodeError:
        for i, (v, (lo, hi)) in enumerate(zip(values, self.bounds, strict=True)):
            if not lo <= v <= hi:  # also NaN
                where = f"{self.name}.{self.names[i]}"
                return EncodeError(f"{where} = {v!r} is outside [{self.low[i]:g}, {self.high[i]:g}]")
        return EncodeError(f"{self.name}: values {values!r} are in range")  # not reached: encode found one

    def encode(self, values: Sequence[float]) -> bytearray:
        """The payload of ``values`` (data signals in order), E2E header bits zero.

        Raises :class:`EncodeError` like cantools' strict mode.
        """
        if len(values) != len(self.names):
            names = ", ".join(self.names)
            raise EncodeError(f"{self.name} takes {len(self.names)} values ({names}), got {len(values)}")
        return bytearray(self._encode(values))

    def encode_map(self, values: Mapping[str, float]) -> bytearray:
        """:meth:`encode` of a signal-name mapping that names every data signal exactly once."""
        if len(values) != len(self.names) or any(n not in values for n in self.names):
            raise EncodeError(f"{self.name} needs exactly the signals {', '.join(self.names)}, got {', '.join(values)}")
        return self.encode([values[n] for n in self.names])

    def decode(self, data: bytes | bytearray, strict: bool = True) -> tuple[float, ...]:
        """The data-signal values of the ``dlc`` bytes ``data``; ``strict`` raises :class:`RangeError` out of range."""
        if len(data) != self.dlc:
            raise ValueError(f"{self.name} has {self.dlc} bytes, got {len(data)}")
        return self._decode(data, strict)

    def decode_map(self, data: bytes | bytearray, strict: bool = True) -> dict[str, float]:
        """:meth:`decode` as a signal-name mapping."""
        return dict(zip(self.names, self.decode(data, strict), strict=True))

    def sender(self, protector: Profile2Protector | None, counts: SendCounts) -> Callable[[Sequence[float]], bytes]:
        """The send path in one function: ``values`` (exactly one per data signal) → the payload.

        Values outside their DBC range are clamped into it (NaN to the value nearest zero) and
        counted in ``counts.clamped``, every payload in ``counts.sent``; with a ``protector`` (the
        frame's E2E Profile 2 sender state) the payload carries the next counter and its CRC, as
        :meth:`~eaxle_can.e2e.Profile2Protector.protect` writes them.
        """
        return self._send_path(protector, counts)["sender"]  # type: ignore[no-any-return]

    def skipper(self, protector: Profile2Protector | None, counts: SendCounts) -> Callable[[Sequence[float]], None]:
        """What :meth:`sender` does to ``counts`` and ``protector`` for ``values``, without the payload.

        For a payload nobody takes: the frames sent afterwards, and the counts, are what they
        would have been had it been built.
        """
        return self._send_path(protector, counts)["skip"]  # type: ignore[no-any-return]

    def _send_path(self, protector: Profile2Protector | None, counts: SendCounts) -> dict[str, Any]:
        if (protector is None) != (self.spec.e2e is None):
            raise ValueError(f"{self.name}: a protector exactly when the DBC protects the frame")
        return compile_functions(self.source, self.name, {**self._env, "P": protector, "S": counts})


def codecs(bus: BusSpec) -> dict[str, FrameCodec]:
    """A :class:`FrameCodec` for every frame of ``bus``, by frame name."""
    return {f.name: FrameCodec(f) for f in bus.frames}
