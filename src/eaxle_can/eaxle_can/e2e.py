"""AUTOSAR E2E Profile 2: CRC-8H2F, the protect side and the receiver's check.

Profile 2 (AUTOSAR SWS E2ELibrary / PRS E2EProtocol) with offset 0, as every eaxle frame uses it:
byte 0 holds the CRC, the low nibble of byte 1 the sequence counter 0…15, and the CRC covers bytes
1…n−1 followed by one data ID taken from a 16-entry ``DataIDList`` by the counter value.

The CRC is the library's: the CRC-8H2F definition (polynomial 0x2F, init 0xFF, xor-out 0xFF, not
reflected) is crccheck's ``Crc8Autosar``, the one cantools' ``cantools.autosar.end_to_end`` uses;
:data:`CRC8H2F_TABLE` is that function evaluated once per byte value (:func:`profile2_crc`: one
look-up per byte, each depending on the last). The CRC is affine in its input, so the send path
(:func:`crc_tables`, used by the compiled codec) adds up independent per-position contributions.
The tests hold both to the AUTOSAR check values and to ``cantools.autosar.compute_profile2_crc``.

The checker (:class:`Profile2Checker`) is ``E2E_P02Check`` called once per received frame, with
one change that keeps a stale frame from costing the genuine frames after it: a frame outside the
counter window does not move the reference counter at once, it only opens a resynchronisation
candidate (the receiver's rules and what a 4-bit counter cannot tell apart: ``README.md``).
"""

from __future__ import annotations

import dataclasses
import enum
import functools
from collections.abc import Sequence

from crccheck.crc import Crc8Autosar  # type: ignore[import-untyped]

#: Counter values of Profile 2 (0…15, wrapping).
COUNTER_MODULO = 16
COUNTER_MASK = COUNTER_MODULO - 1
#: CRC-8H2F start value and final XOR (AUTOSAR SWS CRC Library, Crc_CalculateCRC8H2F).
CRC8H2F_INIT = 0xFF
CRC8H2F_XOR = 0xFF


def _table() -> tuple[int, ...]:
    """Register after one byte from register ``b``: crccheck's CRC of the byte ``b ^ init``, un-xored."""
    return tuple(Crc8Autosar.calc(bytes([b ^ CRC8H2F_INIT])) ^ CRC8H2F_XOR for b in range(256))


CRC8H2F_TABLE: tuple[int, ...] = _table()


def crc8h2f(data: bytes | bytearray, start: int = 0) -> int:
    """CRC-8H2F of ``data[start:]`` (``Crc_CalculateCRC8H2F`` with a first call)."""
    table = CRC8H2F_TABLE
    crc = CRC8H2F_INIT
    for i in range(start, len(data)):
        crc = table[crc ^ data[i]]
    return crc ^ CRC8H2F_XOR


def profile2_crc(payload: bytes | bytearray, data_id: int) -> int:
    """Profile 2 CRC: CRC-8H2F over ``payload[1:]`` then the data ID byte (offset 0)."""
    table = CRC8H2F_TABLE
    crc = CRC8H2F_INIT
    for i in range(1, len(payload)):
        crc = table[crc ^ payload[i]]
    return table[crc ^ data_id] ^ CRC8H2F_XOR


@functools.cache
def _position_tables(length: int) -> tuple[tuple[int, ...], ...]:
    """``T[i][b]``: what byte value ``b`` at position ``i`` ≥ 1 of a ``length``-byte frame adds to its CRC.

    The CRC of that byte alone among zeros with zero start value and no final XOR; ``T[i][0]`` = 0.
    ``T[0]`` is empty (byte 0 is the CRC).
    """
    zero = bytes(length)
    base = profile2_crc(zero, 0)
    tables: list[tuple[int, ...]] = [()]
    for i in range(1, length):
        tables.append(tuple(profile2_crc(zero[:i] + bytes([b]) + zero[i + 1 :], 0) ^ base for b in range(256)))
    return tuple(tables)


@functools.cache
def crc_tables(length: int, data_id_list: tuple[int, ...]) -> tuple[tuple[int, ...], ...]:
    """The Profile 2 CRC of a ``length``-byte frame as one look-up per byte: xor of ``T[i][byte i]``, i ≥ 1.

    CRC-8H2F is affine: the CRC of a frame equals the CRC of an all-zero frame with the same data
    ID, xor the contribution of each byte at its position (the CRC of that byte alone among zeros,
    with zero start value and no final XOR). ``T[1]`` also holds the all-zero frame's CRC with the
    data ID that the counter in its low nibble selects; ``T[0]`` is empty (byte 0 is the CRC).
    """
    tables = list(_position_tables(length))
    by_counter = [profile2_crc(bytes(length), d) for d in data_id_list]
    tables[1] = tuple(t ^ by_counter[b & COUNTER_MASK] for b, t in enumerate(tables[1]))
    return tuple(tables)


@functools.cache
def crc_word_table(length: int, position: int) -> tuple[int, ...]:
    """What a little-endian 16-bit word ``w`` at bytes ``position``, ``position + 1`` (≥ 2) adds to the CRC.

    ``T[position][w & 0xFF] ^ T[position + 1][w >> 8]`` of :func:`crc_tables` in one look-up, for
    the send path of a 16-bit signal that fills two bytes: its raw value is the index. The
    contribution of bytes 2… does not depend on the data ID, so every frame of a length shares it.
    """
    if not 2 <= position < length - 1:
        raise ValueError(f"a word at byte {position} of a {length}-byte frame is not in bytes 2…{length - 1}")
    low, high = _position_tables(length)[position : position + 2]
    return tuple(low[w & 0xFF] ^ high[w >> 8] for w in range(1 << 16))


@dataclasses.dataclass(frozen=True)
class Profile2Config:
    """``E2E_P02ConfigType`` (the data length is the frame's DLC, the offset 0)."""

    data_id_list: tuple[int, ...]
    max_delta_counter_init: int = 1
    max_no_new_or_repeated_data: int = 2
    sync_counter_init: int = 2

    def __post_init__(self) -> None:
        if len(self.data_id_list) != COUNTER_MODULO or any(not 0 <= d <= 0xFF for d in self.data_id_list):
            raise ValueError(f"a Profile 2 DataIDList has 16 byte values, got {self.data_id_list!r}")
        if not 1 <= self.max_delta_counter_init <= 14:
            raise ValueError(f"MaxDeltaCounterInit must be 1..14, got {self.max_delta_counter_init}")
        if not 0 <= self.max_no_new_or_repeated_data <= 14:
            raise ValueError(f"MaxNoNewOrRepeatedData must be 0..14, got {self.max_no_new_or_repeated_data}")
        if not 0 <= self.sync_counter_init <= 14:
            raise ValueError(f"SyncCounterInit must be 0..14, got {self.sync_counter_init}")


class CheckStatus(enum.IntEnum):
    """``E2E_P02CheckStatusType`` with AUTOSAR's codes."""

    OK = 0x00
    NONEWDATA = 0x01
    WRONGCRC = 0x02
    SYNC = 0x03
    INITIAL = 0x04
    REPEATED = 0x08
    OKSOMELOST = 0x20
    WRONGSEQUENCE = 0x40


#: Statuses whose data a receiver uses. SYNC (the counter is being re-trusted) is not among them:
#: it maps to WRONGSEQUENCE as in ``E2E_P02MapStatusToSM`` before R4.2.2.
ACCEPTED = frozenset({CheckStatus.OK, CheckStatus.OKSOMELOST, CheckStatus.INITIAL})


class Profile2Protector:
    """``E2E_P02Protect``: increments the counter, writes it, then writes the CRC into byte 0."""

    def __init__(self, config: Profile2Config) -> None:
        self._ids = config.data_id_list
        self.counter = 0

    def protect(self, payload: bytearray) -> None:
        """Protect ``payload`` in place (its bytes 1… already hold the data)."""
        counter = (self.counter + 1) & COUNTER_MASK
        self.counter = counter
        payload[1] = (payload[1] & 0xF0) | counter
        payload[0] = profile2_crc(payload, self._ids[counter])


class Profile2Checker:
    """``E2E_P02Check`` state (``E2E_P02CheckStateType``) and algorithm, one call per received frame.

    The counter rules, for a frame with a correct CRC (δ = its counter − ``last_valid_counter``
    mod 16, window = MaxDeltaCounterInit + 1, the MaxDeltaCounter of the check after an accepted
    frame):

    * the first frame: INITIAL, its counter becomes the reference;
    * δ = 0: REPEATED;
    * 1 ≤ δ ≤ window: the reference moves on; OK (δ = 1) or OKSOMELOST (``lost_data`` = δ − 1),
      or SYNC while ``sync_counter`` frames are still to come after more than
      MaxNoNewOrRepeatedData repetitions (AUTOSAR's rule);
    * δ > window: stale, or the sender jumped. The reference stays (AUTOSAR moves it here, which
      makes every stale frame cost the genuine ones after it); the frame becomes the
      resynchronisation candidate: WRONGSEQUENCE. A frame that continues the candidate (within the
      window of the candidate's counter) is SYNC while SyncCounterInit frames are still needed, and
      the next one is OK: its counter becomes the reference. A sender that really jumped therefore
      costs WRONGSEQUENCE and SyncCounterInit SYNC frames, as in AUTOSAR.

    NONEWDATA never occurs (a call is a received frame): frames missing for long are the
    receiver's timeouts.
    """

    def __init__(self, config: Profile2Config) -> None:
        self.config = config
        self._window = config.max_delta_counter_init + 1
        self.reset()

    def reset(self) -> None:
        """``E2E_P02CheckInit``: wait for the first data again."""
        self.last_valid_counter = 0
        self.wait_for_first_data = True
        self.lost_data = 0
        self.sync_counter = 0
        self.no_new_or_repeated_data_counter = 0
        self.candidate: int | None = None
        self.candidate_sync = 0
        self.status = CheckStatus.NONEWDATA

    def check(self, payload: Sequence[int]) -> CheckStatus:
        """Check one received frame (any length ≥ 2); returns (and keeps) its status."""
        received = payload[1] & COUNTER_MASK
        if payload[0] != profile2_crc(bytes(payload), self.config.data_id_list[received]):
            self.status = CheckStatus.WRONGCRC
        else:
            self.status = self._sequence(received)
        return self.status

    def _sequence(self, received: int) -> CheckStatus:
        """The counter part of the check (the CRC was right)."""
        if self.wait_for_first_data:
            self.wait_for_first_data = False
            self.last_valid_counter = received
            return CheckStatus.INITIAL
        delta = (received - self.last_valid_counter) & COUNTER_MASK
        if delta == 0:
            self.no_new_or_repeated_data_counter = min(self.no_new_or_repeated_data_counter + 1, COUNTER_MASK)
            return CheckStatus.REPEATED
        if delta <= self._window:
            return self._advance(received, delta)
        candidate = self.candidate
        if candidate is not None and 1 <= (received - candidate) & COUNTER_MASK <= self._window:
            if self.candidate_sync > 0:
                self.candidate_sync -= 1
                self.candidate = received
                return CheckStatus.SYNC
            # the sender did jump: its new sequence becomes the reference
            self.no_new_or_repeated_data_counter = 0
            self.sync_counter = 0
            return self._advance(received, (received - candidate) & COUNTER_MASK)
        self.candidate = received
        self.candidate_sync = self.config.sync_counter_init
        return CheckStatus.WRONGSEQUENCE

    def _advance(self, received: int, delta: int) -> CheckStatus:
        """The reference moves on to ``received``, ``delta`` counts after it."""
        cfg = self.config
        self.last_valid_counter = received
        self.lost_data = delta - 1
        self.candidate = None
        if self.no_new_or_repeated_data_counter > cfg.max_no_new_or_repeated_data:
            self.no_new_or_repeated_data_counter = 0
            self.sync_counter = cfg.sync_counter_init
            return CheckStatus.SYNC
        self.no_new_or_repeated_data_counter = 0
        if self.sync_counter > 0:
            self.sync_counter -= 1
            return CheckStatus.SYNC
        return CheckStatus.OK if delta == 1 else CheckStatus.OKSOMELOST
