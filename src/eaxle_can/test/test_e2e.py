"""AUTOSAR E2E Profile 2 against published check values and the AUTOSAR check algorithm."""

from __future__ import annotations

import dataclasses
import functools
import operator

import cantools.autosar
import pytest
from crccheck.crc import Crc8Autosar  # type: ignore[import-untyped]
from hypothesis import given
from hypothesis import strategies as st

from eaxle_can.e2e import (
    ACCEPTED,
    CheckStatus,
    Profile2Checker,
    Profile2Config,
    Profile2Protector,
    crc8h2f,
    crc_tables,
    crc_word_table,
    profile2_crc,
)

# AUTOSAR SWS CRC Library, SWS_Crc_00053: Crc_CalculateCRC8H2F results.
SWS_CRC8H2F = [
    ("00 00 00 00", 0x12),
    ("F2 01 83", 0xC2),
    ("0F AA 00 55", 0xC6),
    ("00 FF 55 11", 0x77),
    ("33 22 55 AA BB CC DD EE FF", 0x11),
    ("92 6B 55", 0x33),
    ("FF FF FF FF", 0x6C),
]

# Profile 2 with an all-zero DataIDList and data 00…: the first protected frame (counter 1)
# (autosar-e2e's tests of its C E2E_P02Protect).
FIRST_ZERO_FRAME = bytes.fromhex("4501000000000000")
# 8 zero bytes protected 16 times with DataIDList 1…16 (counter 1, 2, …, 15, 0), same source.
SEQUENCE_CRCS = [0x1B, 0x98, 0x31, 0x0D, 0x18, 0x9B, 0x65, 0x08, 0x1D, 0x9E, 0x37, 0x0B, 0x1E, 0x9D, 0xCD, 0x0E]

payloads = st.binary(min_size=2, max_size=8)
data_ids = st.integers(0, 255)


@pytest.mark.parametrize(("hexdata", "crc"), SWS_CRC8H2F)
def test_crc8h2f_sws_check_values(hexdata: str, crc: int) -> None:
    assert crc8h2f(bytes.fromhex(hexdata)) == crc


def test_crc8h2f_catalogue_check_and_residue() -> None:
    assert crc8h2f(b"123456789") == 0xDF  # CRC-8/AUTOSAR check value
    data = b"123456789"
    # the magic check (residue): the CRC over data followed by its CRC, before the final XOR
    assert crc8h2f(data + bytes([crc8h2f(data)])) ^ 0xFF == 0x42


@given(st.binary(max_size=64))
def test_crc8h2f_equals_crccheck(data: bytes) -> None:
    assert crc8h2f(data) == Crc8Autosar.calc(data)


@given(payloads, data_ids)
def test_profile2_crc_equals_cantools(payload: bytes, data_id: int) -> None:
    assert profile2_crc(payload, data_id) == cantools.autosar.compute_profile2_crc(payload, data_id)


def test_profile2_cantools_published_vector() -> None:
    # cantools' own test: payload 00 51 22 with data ID 5 (counter 1… of its ARXML list) gives 0xAD
    assert profile2_crc(b"\x00\x51\x22", 5) == 0xAD


def test_protector_first_frame_with_zero_ids() -> None:
    protector = Profile2Protector(Profile2Config(data_id_list=(0,) * 16))
    frame = bytearray(8)
    protector.protect(frame)
    assert bytes(frame) == FIRST_ZERO_FRAME


def test_protector_counts_and_wraps_through_the_id_list() -> None:
    protector = Profile2Protector(Profile2Config(data_id_list=tuple(range(1, 17))))
    crcs, counters = [], []
    for _ in range(16):
        frame = bytearray(8)
        protector.protect(frame)
        crcs.append(frame[0])
        counters.append(frame[1])
    assert crcs == SEQUENCE_CRCS
    assert counters == [*range(1, 16), 0]


def test_protector_keeps_the_upper_nibble_of_byte_1() -> None:
    protector = Profile2Protector(Profile2Config(data_id_list=tuple(range(16))))
    frame = bytearray(b"\x00\x70\x01\x02\x03\x04\x05\x06")
    protector.protect(frame)
    assert frame[1] == 0x71
    assert cantools.autosar.check_profile2_crc(bytes(frame), 1) is True


@pytest.mark.parametrize(
    "field", ["data_id_list", "max_delta_counter_init", "max_no_new_or_repeated_data", "sync_counter_init"]
)
def test_config_refuses_what_autosar_does_not_define(field: str) -> None:
    bad = {
        "data_id_list": (0,) * 15,
        "max_delta_counter_init": 0,
        "max_no_new_or_repeated_data": 15,
        "sync_counter_init": 15,
    }
    values = {"data_id_list": (0,) * 16, field: bad[field]}
    with pytest.raises(ValueError, match=r"must be|16 byte values"):
        Profile2Config(**values)  # type: ignore[arg-type]


@given(
    st.integers(2, 8).flatmap(lambda n: st.binary(min_size=n, max_size=n)),
    st.lists(data_ids, min_size=16, max_size=16).map(tuple),
)
def test_the_crc_tables_give_the_profile2_crc_one_look_up_per_byte(payload: bytes, ids: tuple[int, ...]) -> None:
    tables = crc_tables(len(payload), ids)
    crc = functools.reduce(operator.xor, (tables[i][b] for i, b in enumerate(payload) if i), 0)
    assert crc == profile2_crc(payload, ids[payload[1] & 0x0F])


@given(
    st.integers(4, 8).flatmap(lambda n: st.tuples(st.binary(min_size=n, max_size=n), st.integers(2, n - 2))),
    st.lists(data_ids, min_size=16, max_size=16).map(tuple),
)
def test_a_word_table_gives_two_bytes_crc_contribution_in_one_look_up(
    frame: tuple[bytes, int], ids: tuple[int, ...]
) -> None:
    payload, at = frame
    tables, words = crc_tables(len(payload), ids), crc_word_table(len(payload), at)
    rest = functools.reduce(operator.xor, (tables[i][b] for i, b in enumerate(payload) if i and i not in (at, at + 1)))
    assert rest ^ words[payload[at] | payload[at + 1] << 8] == profile2_crc(payload, ids[payload[1] & 0x0F])


@pytest.mark.parametrize("at", [0, 1, 7])
def test_a_word_table_lies_after_the_e2e_header_inside_the_frame(at: int) -> None:
    with pytest.raises(ValueError, match="is not in bytes 2"):
        crc_word_table(8, at)


CONFIG = Profile2Config(data_id_list=tuple(range(0x10, 0x20)), max_delta_counter_init=1, sync_counter_init=2)


def frame(counter: int, data: bytes = b"\x11\x22\x33\x44\x55\x66") -> bytes:
    """A correctly protected frame with ``counter``."""
    payload = bytearray(b"\x00" + bytes([counter]) + data)
    crc = cantools.autosar.compute_profile2_crc(bytes(payload), CONFIG.data_id_list[counter])
    assert crc is not None
    payload[0] = crc
    return bytes(payload)


def run(counters: list[int]) -> list[CheckStatus]:
    checker = Profile2Checker(CONFIG)
    return [checker.check(frame(c)) for c in counters]


def test_in_sequence_frames_are_ok_after_the_initial_one_and_wrap() -> None:
    assert run([14, 15, 0, 1]) == [CheckStatus.INITIAL, CheckStatus.OK, CheckStatus.OK, CheckStatus.OK]


def test_one_lost_frame_is_tolerated_two_are_not() -> None:
    # MaxDeltaCounterInit = 1 grows by one at each call: a gap of one frame (delta 2) passes
    assert run([1, 3]) == [CheckStatus.INITIAL, CheckStatus.OKSOMELOST]
    assert run([1, 4]) == [CheckStatus.INITIAL, CheckStatus.WRONGSEQUENCE]


def test_a_repeated_counter_is_rejected() -> None:
    assert run([5, 5]) == [CheckStatus.INITIAL, CheckStatus.REPEATED]


def test_after_a_wrong_sequence_sync_counter_frames_resynchronise() -> None:
    statuses = run([1, 2, 9, 10, 11, 12])
    assert statuses == [
        CheckStatus.INITIAL,
        CheckStatus.OK,
        CheckStatus.WRONGSEQUENCE,
        CheckStatus.SYNC,  # SyncCounterInit = 2 frames in sequence before the data is trusted again
        CheckStatus.SYNC,
        CheckStatus.OK,
    ]
    assert [s in ACCEPTED for s in statuses] == [True, True, False, False, False, True]


def test_too_many_repetitions_force_a_resync() -> None:
    # MaxNoNewOrRepeatedData = 2: a third repetition makes the next good frame a SYNC
    assert run([1, 1, 1, 1, 2])[-1] == CheckStatus.SYNC
    assert run([1, 1, 1, 2])[-1] == CheckStatus.OK


@given(st.integers(0, 15), st.sampled_from([0, 1, 2, 3, 4, 5, 6, 7]), st.integers(1, 255))
def test_a_corrupted_byte_is_a_wrong_crc(counter: int, index: int, flip: int) -> None:
    if index == 1:
        flip &= 0xF0  # the counter nibble selects another data ID: that is two errors, not one
    bad = bytearray(frame(counter))
    bad[index] ^= flip or 0x10
    # CRC-8 detects every error burst of up to 8 bits, so every single corrupted byte
    assert Profile2Checker(CONFIG).check(bytes(bad)) == CheckStatus.WRONGCRC


def test_a_frame_with_another_frames_data_id_is_a_wrong_crc() -> None:
    other = Profile2Config(data_id_list=tuple(range(0x20, 0x30)))
    payload = bytearray(8)
    Profile2Protector(other).protect(payload)
    assert Profile2Checker(CONFIG).check(bytes(payload)) == CheckStatus.WRONGCRC


def test_reset_waits_for_the_first_data_again() -> None:
    checker = Profile2Checker(CONFIG)
    checker.check(frame(3))
    checker.reset()
    assert checker.check(frame(9)) == CheckStatus.INITIAL


def test_a_stale_frame_does_not_move_the_reference() -> None:
    # AUTOSAR's E2E_P02Check takes a WRONGSEQUENCE counter as the new reference, so the genuine
    # frames after a stale one are WRONGSEQUENCE, SYNC, SYNC; here the reference stays
    assert run([5, 6, 7, 2, 8, 9]) == [
        CheckStatus.INITIAL,
        CheckStatus.OK,
        CheckStatus.OK,
        CheckStatus.WRONGSEQUENCE,
        CheckStatus.OK,
        CheckStatus.OK,
    ]


def test_a_sender_that_jumped_is_followed_after_sync_counter_frames() -> None:
    # the counter jumps from 6 to 12 and continues: WRONGSEQUENCE, then SyncCounterInit = 2 SYNC
    # frames continuing the candidate, then its sequence is the reference
    statuses = run([5, 6, 12, 13, 14, 15, 0])
    assert statuses[2:] == [
        CheckStatus.WRONGSEQUENCE,
        CheckStatus.SYNC,
        CheckStatus.SYNC,
        CheckStatus.OK,
        CheckStatus.OK,
    ]


def test_a_candidate_not_continued_is_replaced_and_the_reference_kept() -> None:
    # 12 and 2 are stale or garbage with valid CRCs, neither continued: the reference 6 holds
    assert run([5, 6, 12, 2, 7]) == [
        CheckStatus.INITIAL,
        CheckStatus.OK,
        CheckStatus.WRONGSEQUENCE,
        CheckStatus.WRONGSEQUENCE,
        CheckStatus.OK,
    ]


def test_a_candidate_continued_within_the_window_losing_a_frame() -> None:
    # the candidate's sequence may lose a frame too (window MaxDeltaCounterInit + 1 = 2)
    checker = Profile2Checker(CONFIG)
    statuses = [checker.check(frame(c)) for c in [5, 6, 12, 14, 15, 1]]
    assert statuses[2:] == [CheckStatus.WRONGSEQUENCE, CheckStatus.SYNC, CheckStatus.SYNC, CheckStatus.OKSOMELOST]
    assert checker.last_valid_counter == 1 and checker.lost_data == 1


def test_without_sync_counter_the_first_frame_continuing_a_jump_is_taken() -> None:
    checker = Profile2Checker(dataclasses.replace(CONFIG, sync_counter_init=0))
    assert [checker.check(frame(c)) for c in [5, 6, 12, 13]][2:] == [CheckStatus.WRONGSEQUENCE, CheckStatus.OK]


def test_the_window_is_max_delta_counter_init_plus_one() -> None:
    checker = Profile2Checker(dataclasses.replace(CONFIG, max_delta_counter_init=3))
    # 1 → 5: four counts, three frames lost: within MaxDeltaCounterInit + 1 = 4
    assert [checker.check(frame(c)) for c in [1, 5, 10]] == [
        CheckStatus.INITIAL,
        CheckStatus.OKSOMELOST,
        CheckStatus.WRONGSEQUENCE,
    ]
    assert checker.lost_data == 3
