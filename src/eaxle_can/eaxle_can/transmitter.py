"""The send side of a bus node: saturate, encode and E2E-protect the frames it owns."""

from __future__ import annotations

import operator
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, TypeVar

from eaxle_can.codec import FrameCodec, SendCounts
from eaxle_can.dbc import BusSpec, DbcError, FrameSpec
from eaxle_can.e2e import Profile2Protector
from eaxle_can.expressions import Binding
from eaxle_can.sendpath import send_lines

T = TypeVar("T")


class _Slot:
    def __init__(self, spec: FrameSpec) -> None:
        self.spec = spec
        self.codec = FrameCodec(spec)
        names = self.codec.names
        self.size = len(names)
        # the data signals in DBC order, read from a mapping in one call
        self.values: Callable[[Mapping[str, float]], tuple[float, ...]] = (
            operator.itemgetter(*names) if len(names) > 1 else lambda m: tuple(m[n] for n in names)
        )
        self.protector = Profile2Protector(spec.e2e) if spec.e2e is not None else None
        self.counts = SendCounts()
        self.build: Callable[[Mapping[str, float]], bytes] | None = None
        self.send: Callable[[Sequence[float]], bytes] | None = None  # values in DBC order
        self.skip: Callable[[Sequence[float]], None] | None = None


class Transmitter:
    """Builds the payloads of the frames that ``nodes`` send on ``bus``, each with its own E2E counter."""

    def __init__(self, bus: BusSpec, nodes: Iterable[str]) -> None:
        self._slots = {f.name: _Slot(f) for n in nodes for f in bus.sent_by(n)}

    @property
    def clamped(self) -> int:
        """Values clamped into their DBC range (or NaN replaced) since the start, every frame's."""
        return sum(s.counts.clamped for s in self._slots.values())

    def frames(self) -> tuple[FrameSpec, ...]:
        """The frames this transmitter sends."""
        return tuple(s.spec for s in self._slots.values())

    def sent(self, name: str) -> int:
        """How many payloads of frame ``name`` were built."""
        return self._slots[name].counts.sent

    def payload(self, name: str, signals: Mapping[str, float]) -> bytes:
        """The protected payload of frame ``name`` from its data-signal values (clamped into range)."""
        return self.payload_of(name)(signals)

    def payload_of(self, name: str) -> Callable[[Mapping[str, float]], bytes]:
        """:meth:`payload` of frame ``name`` as one function."""
        slot = self._slots[name]
        if slot.build is None:
            slot.build = self._builder(slot)
        return slot.build

    def sender(self, name: str, names: Sequence[str]) -> Callable[[Sequence[float]], bytes]:
        """The protected payload of frame ``name`` from the values of its data signals listed as ``names``.

        What a node calls every cycle: ``names`` is checked once here (every data signal exactly
        once, in any order; else :class:`~eaxle_can.dbc.DbcError`), then each call takes a tuple.
        """
        slot = self._slots[name]
        return self._in_order(slot, names, self._send(slot))

    def skipper(self, name: str, names: Sequence[str]) -> Callable[[Sequence[float]], None]:
        """:meth:`sender` for a cycle in which nobody takes the payload: its counts and E2E counter, no payload.

        The frames built afterwards and :attr:`clamped`, :meth:`sent` are what they would have been.
        """
        slot = self._slots[name]
        if slot.skip is None:
            slot.skip = slot.codec.skipper(slot.protector, slot.counts)
        return self._in_order(slot, names, slot.skip)

    def send_lines(
        self, name: str, names: Sequence[str], values: Sequence[Binding], tag: str, payload: bool
    ) -> tuple[list[str], dict[str, Any]]:
        """:meth:`sender` (``payload``) or :meth:`skipper` of frame ``name`` as source lines for a generated function.

        ``values`` of the data signals listed as ``names`` (checked as :meth:`sender` checks them): a
        constant, or the source of an expression evaluated where the lines run. The lines and their
        globals are :func:`eaxle_can.sendpath.send_lines`' (the payload in the local ``d<tag>``), with
        this frame's E2E counter and counts as ``P<tag>`` and ``S<tag>``: the same state as its
        :meth:`sender`, :meth:`payload` and :meth:`sent`.
        """
        slot = self._slots[name]
        order = self._order(slot, names)
        lines, env = send_lines(slot.spec, [values[i] for i in order], tag, payload)
        return lines, {**env, f"P{tag}": slot.protector, f"S{tag}": slot.counts}

    @classmethod
    def _in_order(
        cls, slot: _Slot, names: Sequence[str], fn: Callable[[Sequence[float]], T]
    ) -> Callable[[Sequence[float]], T]:
        """``fn`` (values in DBC order) for values in the order of ``names``, checked to be the frame's data signals."""
        order = cls._order(slot, names)
        if order == tuple(range(len(order))):
            return fn
        pick = operator.itemgetter(*order)
        return lambda values: fn(pick(values))

    @staticmethod
    def _order(slot: _Slot, names: Sequence[str]) -> tuple[int, ...]:
        """Where each data signal of the frame, in DBC order, is in ``names`` (checked: each exactly once)."""
        if sorted(names) != sorted(slot.codec.names):
            wrong = {
                "missing": [n for n in slot.codec.names if n not in names],
                "not in the frame": [n for n in names if n not in slot.codec.names],
                "repeated": sorted({n for n in names if list(names).count(n) > 1}),
            }
            what = "; ".join(f"{k} {', '.join(v)}" for k, v in wrong.items() if v)
            raise DbcError(f"{slot.spec.name} has the data signals {', '.join(slot.codec.names)}: {what}")
        return tuple(list(names).index(n) for n in slot.codec.names)

    def _send(self, slot: _Slot) -> Callable[[Sequence[float]], bytes]:
        """Values in DBC order → the payload, clamped, counted and protected (the codec's send path)."""
        if slot.send is None:
            slot.send = slot.codec.sender(slot.protector, slot.counts)
        return slot.send

    def _builder(self, slot: _Slot) -> Callable[[Mapping[str, float]], bytes]:
        values, send, size = slot.values, self._send(slot), slot.size

        def payload(signals: Mapping[str, float]) -> bytes:
            try:
                if len(signals) != size:
                    raise KeyError
                ordered = values(signals)
            except KeyError:
                names, got = ", ".join(slot.codec.names), ", ".join(signals)
                raise KeyError(f"{slot.spec.name} takes exactly the signals {names}; got {got}") from None
            return send(ordered)

        return payload
