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
function, built for what a node sends every cycle from :func:`eaxle_can.sendpath.send_lines` (the
counter from an :class:`~eaxle_can.e2e.Profile2Protector`, raw values from one ``struct`` round trip
of doubles, one CRC look-up per field); the tests hold it byte for byte to cantools' encoder and
Profile 2 CRC. The same lines, written for values that are constants or expressions of a generated
function's arguments, are the bridge's send timer (:mod:`eaxle_can.sendplan`).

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
from eaxle_can.e2e import Profile2Protector
from eaxle_can.layout import byte, pieces, raw
from eaxle_can.sendpath import send_path

#: cantools' range tolerance, in units of the signal's scale.
RANGE_TOLERANCE = 1e-6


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
        raws = "".join(f"    r{i} = {raw(s, x)}\n" for i, (s, x) in enumerate(zip(signals, v, strict=True)))
        fields = [(f"r{i}", s.start, s.length) for i, s in enumerate(signals)]
        data = [byte(fields, j) for j in range(self.dlc)]
        in_range = " and ".join(f"{lo!r} <= {x} <= {hi!r}" for (lo, hi), x in zip(self.bounds, v, strict=True))
        send_source, send_env = send_path(spec)
        decoded = []
        for i, (s, (lo, hi)) in enumerate(zip(signals, raw_bounds, strict=True)):
            parts = []
            for j in range(self.dlc):
                piece = pieces(s.start, s.length, j)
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
