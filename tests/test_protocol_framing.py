"""The C extension protocol._framing and the pure-Python splitter give identical results (packets,
drops with their details, dropped byte counts) on random streams cut at random places; the
extension is built wherever a compiler and the Python headers are (always in CI)."""
from __future__ import annotations

import os
from binascii import crc_hqx

import pytest
from hypothesis import given, settings, strategies as st

import protocol
from protocol import codec, framing
from protocol_strategies import any_message, chunked, cut_points
from tests.conftest import examples

IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")


@pytest.fixture(scope="module")
def c_splitter():
    if framing.CFrameSplitter is None:
        message = ("protocol._framing is not in use: MICROMOUSE_PURE_PYTHON is set, or it is not "
                   "built (it needs gcc and the Python headers, Debian python3-dev; then run "
                   "pip install -e . again)")
        if IN_CI:
            pytest.fail(message)
        pytest.skip(message)
    return framing.CFrameSplitter


def _piece(data):
    kind = data.draw(st.sampled_from(["good", "good", "garbage", "corrupted", "long", "raw",
                                      "short"]), label="kind")
    if kind == "good":
        return protocol.encode(data.draw(any_message), data.draw(st.integers(0, 255)))
    if kind == "garbage":
        return data.draw(st.binary(max_size=100), label="garbage")
    if kind == "corrupted":
        frame = bytearray(protocol.encode(data.draw(any_message), data.draw(st.integers(0, 255))))
        position = data.draw(st.integers(0, len(frame) - 1), label="position")
        frame[position] = data.draw(st.integers(0, 255), label="byte")
        return bytes(frame)
    if kind == "short":
        body = data.draw(st.binary(min_size=1, max_size=3).map(
            lambda b: b.replace(b"\x00", b"\x01")), label="short")
        return b"\x00" + body + b"\x00"
    if kind == "long":
        return data.draw(st.binary(min_size=50, max_size=400).map(
            lambda b: b.replace(b"\x00", b"\x07")), label="long run")
    type_id = data.draw(st.integers(0, 255), label="type")
    payload = data.draw(st.binary(max_size=70), label="payload")
    return protocol.encode_frame(type_id, data.draw(st.integers(0, 255)), payload)


def _run(splitter_type, chunks):
    drops = []
    splitter = splitter_type(codec._CLASS_TABLE, codec.Packet, codec.MAX_ENCODED_FRAME_BYTES,
                             lambda reason, detail: drops.append((reason, detail)))
    trace = []
    for chunk in chunks:
        packets = splitter.feed(chunk)
        trace.append((packets, list(drops), splitter.bytes_dropped, splitter.bytes_in,
                      splitter.frames_ok))
        assert all(type(p) is codec.Packet for p in packets)
        assert all(type(p.message) is codec.MESSAGE_CLASSES[p.message.TYPE_ID] for p in packets)
    return trace


@settings(max_examples=examples(300))
@given(data=st.data())
def test_c_and_python_splitters_agree(c_splitter, data):
    pieces = data.draw(st.lists(st.builds(lambda: None), max_size=12), label="pieces")
    stream = b"".join(_piece(data) for _ in pieces)
    chunks = chunked(stream, cut_points(data, len(stream)))
    assert _run(c_splitter, chunks) == _run(framing.PyFrameSplitter, chunks)


@given(data=st.binary(max_size=300))
def test_c_crc_equals_the_stdlib_crc(c_splitter, data):
    from protocol import _framing
    assert _framing.crc16(data) == crc_hqx(data, 0xFFFF)


def test_both_splitters_check_their_arguments(c_splitter):
    for splitter_type in (c_splitter, framing.PyFrameSplitter):
        with pytest.raises(ValueError, match="256 entries"):
            splitter_type([None] * 10, codec.Packet, 61, print)


def test_the_decoder_in_use_is_the_c_one_when_built(c_splitter):
    assert framing.FrameSplitter is c_splitter and framing.ACCELERATED
    assert isinstance(protocol.StreamDecoder()._splitter, c_splitter)
