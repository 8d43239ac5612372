"""python-can at the edge: a bus opened from parameters, and payloads as ``can.Message``.

``interface`` is any python-can interface name: ``socketcan`` with channel ``vcan0`` (or ``can0``)
for users, ``virtual`` (in-process) and ``udp_multicast`` (between processes, channel an IPv4
multicast group) in tests; :data:`NO_BUS` opens none, for runs that only mirror frames on ROS topics.
"""

from __future__ import annotations

from typing import Any

import can

from eaxle_params.schema import ParameterError, schema, spec

#: The ``interface`` value that opens no bus.
NO_BUS = "none"
#: Interfaces without a bit rate of their own (software buses).
_NO_BITRATE = frozenset({"virtual", "udp_multicast"})


@schema
class BusParams:
    """The bus a node opens (parameters shared by the bridge and the ECU emulator node)."""

    interface: str = spec("", "python-can interface (socketcan, virtual, udp_multicast, …); 'none' opens no bus")
    channel: str = spec("", "python-can channel: vcan0, can0; an IPv4 multicast group for udp_multicast")
    bitrate: int = spec("bit/s", "CAN bit rate (hardware interfaces)", 10_000, 1_000_000)
    poll_period: float = spec("s", "how often received frames are read from the bus", 1.0e-4, 0.1)
    dbc: str = spec("", "DBC file; empty: the shipped eaxle.dbc")


class BusError(ParameterError):
    """A bus cannot be opened: an interface python-can does not know, or one the system cannot open.

    A :class:`ParameterError` (the interface and channel are parameters), so that the hosts and
    the CLI report it as one line like any bad parameter.
    """


def open_bus(interface: str, channel: str, bitrate: int) -> can.BusABC | None:
    """The python-can bus for these parameters (classic CAN, standard IDs), or None for :data:`NO_BUS`.

    Raises :class:`BusError` whose message begins ``interface 'NAME'`` (so that a caller can put the
    option or parameter in front: ``--interface 'nosuch' …``, ``bridge.interface 'nosuch' …``) and
    names the channel or, for an unknown interface, the interfaces python-can has.
    """
    if interface == NO_BUS:
        return None
    if interface not in can.interfaces.VALID_INTERFACES:
        known = ", ".join(sorted(can.interfaces.VALID_INTERFACES))
        raise BusError(f"interface {interface!r} is not a python-can interface (one of {known}, or {NO_BUS!r})")
    kwargs: dict[str, Any] = {"interface": interface, "channel": channel}
    if interface == "udp_multicast":
        kwargs["fd"] = False
    if interface not in _NO_BITRATE:
        kwargs["bitrate"] = bitrate
    try:
        return can.Bus(**kwargs)
    except (can.CanError, OSError, ImportError, ValueError) as exc:  # a driver, device or channel the system lacks
        reason = " ".join(str(exc).split())
        raise BusError(f"interface {interface!r} channel {channel!r}: cannot open: {reason}") from exc


def message(frame_id: int, data: bytes | bytearray, timestamp: float = 0.0) -> can.Message:
    """A classic CAN data frame with a standard ID."""
    return can.Message(
        arbitration_id=frame_id, data=data, dlc=len(data), is_extended_id=False, timestamp=timestamp, check=True
    )


class Port:
    """A node's end of a bus (or of none): sends and drains frames, counting bus errors instead of raising."""

    def __init__(self, params: BusParams) -> None:
        self.where = f"{params.interface}:{params.channel}"
        self.bus = open_bus(params.interface, params.channel, params.bitrate)
        self.tx_frames = 0
        self.tx_errors = 0
        self.rx_frames = 0
        self.rx_errors = 0
        self.error_frames = 0

    @property
    def state(self) -> str:
        """python-can's bus state (ACTIVE, PASSIVE, ERROR), ``NONE`` without a bus."""
        if self.bus is None:
            return "NONE"
        return str(self.bus.state.name)

    def counters(self) -> dict[str, int]:
        """The frame and error counters by name."""
        names = ("tx_frames", "tx_errors", "rx_frames", "rx_errors", "error_frames")
        return {n: getattr(self, n) for n in names}

    def send(self, frame_id: int, data: bytes | bytearray) -> None:
        """Send one frame; a bus error is counted (the next cycle sends afresh)."""
        if self.bus is None:
            return
        try:
            self.bus.send(message(frame_id, data), timeout=0.0)
        except can.CanError:
            self.tx_errors += 1
        else:
            self.tx_frames += 1

    def drain(self, limit: int) -> list[can.Message]:
        """Every frame waiting on the bus, up to ``limit``; error frames are counted and returned too."""
        out: list[can.Message] = []
        for _ in range(limit if self.bus is not None else 0):
            try:
                msg = self.bus.recv(timeout=0.0)  # type: ignore[union-attr]
            except can.CanError:
                self.rx_errors += 1
                continue
            if msg is None:
                break
            self.rx_frames += 1
            self.error_frames += msg.is_error_frame
            out.append(msg)
        return out

    def close(self) -> None:
        """Shut the bus down."""
        if self.bus is not None:
            self.bus.shutdown()
