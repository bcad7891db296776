"""The streaming decoder: the same messages whatever the chunk boundaries; garbage before, between
and inside frames skipped, decoding resuming at the next frame; any single corrupted byte rejected
at the cost of at most its frame; oversize frames, unknown types and bad lengths counted, never a
crash. Run against the decoder in use (the C extension when it is built)."""
from __future__ import annotations

import pytest
from hypothesis import given, strategies as st

import protocol
from protocol import codec
from protocol_strategies import (
    any_message, chunked, cut_points, decode_all, expected_after_decode, packet_list,
)

UNKNOWN_TYPES = sorted(set(range(256)) - set(codec.MESSAGE_CLASSES))


def _frames(packets):
    return [protocol.encode(message, seq) for seq, message in packets]


def _expected(packets):
    return [(seq, expected_after_decode(message)) for seq, message in packets]


@given(packets=packet_list, data=st.data())
def test_chunk_boundaries_do_not_matter(packets, data):
    stream = b"".join(_frames(packets))
    decoder, out = decode_all(chunked(stream, cut_points(data, len(stream))))
    assert out == _expected(packets)
    assert decoder.frames_dropped == 0 and decoder.bytes_dropped == 0
    assert decoder.frames_ok == len(packets)


@given(packets=packet_list, data=st.data())
def test_byte_by_byte_equals_all_at_once(packets, data):
    stream = b"".join(_frames(packets))
    _, whole = decode_all([stream])
    _, single = decode_all([stream[i:i + 1] for i in range(len(stream))])
    assert whole == single == _expected(packets)


@given(packets=packet_list, data=st.data())
def test_garbage_before_and_between_frames_is_skipped(packets, data):
    frames = _frames(packets)
    pieces, garbage_bytes = [], 0
    for frame in frames + [b""]:
        garbage = data.draw(st.binary(max_size=80), label="garbage")
        garbage_bytes += len(garbage) - garbage.count(0)
        pieces += [garbage, frame]
    stream = b"".join(pieces) + b"\x00"      # the last garbage ends at a delimiter too
    decoder, out = decode_all(chunked(stream, cut_points(data, len(stream))))
    assert out == _expected(packets)
    # every non-delimiter garbage byte is counted as dropped, no byte of a good frame is
    assert garbage_bytes <= decoder.bytes_dropped <= len(stream) - sum(len(f) - 2 for f in frames)


@given(packets=packet_list.filter(lambda p: len(p) >= 1), data=st.data())
def test_garbage_inside_a_frame_costs_that_frame_only(packets, data):
    frames = _frames(packets)
    victim = data.draw(st.integers(0, len(frames) - 1), label="victim")
    frame = frames[victim]
    # strictly inside: at least one COBS byte of the frame on each side of the garbage
    position = data.draw(st.integers(2, len(frame) - 2), label="position")
    garbage = data.draw(st.binary(min_size=1, max_size=80), label="garbage")
    frames[victim] = frame[:position] + garbage + frame[position:]
    stream = b"".join(frames)
    decoder, out = decode_all(chunked(stream, cut_points(data, len(stream))))
    expected = _expected(packets)
    assert out == expected[:victim] + expected[victim + 1:]
    assert decoder.frames_dropped >= 1


@given(packets=packet_list.filter(lambda p: len(p) >= 1), data=st.data())
def test_any_single_corrupted_byte_costs_at_most_its_frame(packets, data):
    frames = _frames(packets)
    stream = bytearray(b"".join(frames))
    position = data.draw(st.integers(0, len(stream) - 1), label="position")
    new_byte = data.draw(st.integers(0, 255).filter(lambda b: b != stream[position]),
                         label="new byte")
    stream[position] = new_byte          # a 0x00 here splits the frame, a delimiter joins two
    victim, start = 0, 0
    while start + len(frames[victim]) <= position:
        start += len(frames[victim])
        victim += 1
    stream += b"\x00"       # the next frame's leading delimiter, should the last one be hit
    decoder, out = decode_all(chunked(bytes(stream), cut_points(data, len(stream))))
    expected = _expected(packets)
    assert out == expected[:victim] + expected[victim + 1:], "a wrong message was accepted"
    assert decoder.frames_dropped >= 1


@given(data=st.data())
def test_oversize_unknown_type_and_bad_length_are_counted(data):
    pieces, good, expected_drops = [], [], {"oversize": 0, "unknown_type": 0, "bad_length": 0}
    for _ in range(data.draw(st.integers(1, 10), label="count")):
        kind = data.draw(st.sampled_from(["good", "oversize_run", "oversize_frame",
                                          "unknown_type", "bad_length"]), label="kind")
        seq = data.draw(st.integers(0, 255), label="seq")
        if kind == "good":
            message = data.draw(any_message, label="message")
            pieces.append(protocol.encode(message, seq))
            good.append((seq, message))
        elif kind == "oversize_run":       # a long run without any delimiter
            run = data.draw(st.binary(min_size=codec.MAX_ENCODED_FRAME_BYTES + 1, max_size=600)
                            .map(lambda b: b.replace(b"\x00", b"\x01")), label="run")
            pieces.append(b"\x00" + run + b"\x00")
            expected_drops["oversize"] += 1
        elif kind == "oversize_frame":     # a well-formed frame with a too-long payload
            payload = data.draw(st.binary(min_size=codec.MAX_RAW_FRAME_BYTES - 3, max_size=250),
                                label="payload")
            type_id = data.draw(st.sampled_from(sorted(codec.MESSAGE_CLASSES)), label="type")
            pieces.append(protocol.encode_frame(type_id, seq, payload))
            expected_drops["oversize"] += 1
        elif kind == "unknown_type":
            type_id = data.draw(st.sampled_from(UNKNOWN_TYPES), label="type")
            payload = data.draw(st.binary(max_size=56), label="payload")
            pieces.append(protocol.encode_frame(type_id, seq, payload))
            expected_drops["unknown_type"] += 1
        else:
            type_id = data.draw(st.sampled_from(sorted(codec.MESSAGE_CLASSES)), label="type")
            size = codec.MESSAGE_CLASSES[type_id].PAYLOAD_BYTES
            length = data.draw(st.integers(0, 56).filter(lambda n: n != size), label="length")
            pieces.append(protocol.encode_frame(type_id, seq, bytes(length)))
            expected_drops["bad_length"] += 1
    stream = b"".join(pieces)
    decoder, out = decode_all(chunked(stream, cut_points(data, len(stream))))
    assert out == _expected(good)
    assert dict(decoder.dropped) == {k: v for k, v in expected_drops.items() if v}
    assert all(drop.reason in codec.DROP_REASONS and drop.detail for drop in decoder.recent_drops)


@given(chunks=st.lists(st.binary(max_size=300), max_size=20), message=any_message,
       seq=st.integers(0, 255))
def test_random_bytes_never_crash_and_a_frame_after_them_decodes(chunks, message, seq):
    decoder = protocol.StreamDecoder()
    for chunk in chunks:
        decoder.feed(chunk)
    frame = protocol.encode(message, seq)
    packets = decoder.feed(frame)
    assert packets and packets[-1].seq == seq
    assert packets[-1].message == expected_after_decode(message)
    assert decoder.bytes_dropped <= decoder.bytes_in


def test_drop_reasons_and_details_are_reported():
    decoder = protocol.StreamDecoder()
    good = protocol.encode(protocol.Ping(nonce=7), 3)
    corrupted = bytearray(good)
    corrupted[4] ^= 0x55
    stream = (bytes(corrupted) + protocol.encode_frame(0xEE, 1, b"")
              + protocol.encode_frame(0x03, 1, b"\x01") + b"\x00\x05\x01\x00" + b"\x00\x01\x00"
              + good)
    packets = decoder.feed(stream)
    assert [(p.seq, p.message) for p in packets] == [(3, protocol.Ping(nonce=7))]
    assert dict(decoder.dropped) == {"crc": 1, "unknown_type": 1, "bad_length": 1, "cobs": 1,
                                     "too_short": 1}
    details = {d.reason: d.detail for d in decoder.recent_drops}
    assert details["unknown_type"] == "type 0xee"
    assert details["bad_length"] == "type 0x03 needs 4 payload bytes, got 1"
    assert details["cobs"] == "a length code points past the end of the frame"
    assert details["too_short"] == "0 bytes decoded, at least 4 needed"
    assert details["crc"].startswith("received 0x")
    assert str(decoder.recent_drops[0]).startswith("crc: received")


def test_sequence_numbers_wrap_and_packets_keep_their_frame():
    stream = b"".join(protocol.encode(protocol.Ping(nonce=n), n % 256) for n in range(250, 262))
    packets = protocol.StreamDecoder().feed(stream)
    assert [p.seq for p in packets] == [250, 251, 252, 253, 254, 255, 0, 1, 2, 3, 4, 5]
    assert all(b"\x00" + p.frame + b"\x00" == protocol.encode(p.message, p.seq) for p in packets)


def test_decode_frame_raises_with_the_reason():
    frame = bytearray(protocol.encode(protocol.Ping(nonce=7), 3)[1:-1])
    frame[2] ^= 1
    with pytest.raises(protocol.DecodeError) as error:
        protocol.decode_frame(bytes(frame))
    assert error.value.reason == "crc"
    with pytest.raises(protocol.DecodeError, match="oversize"):
        protocol.decode_frame(b"\x01" * 62)
