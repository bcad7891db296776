"""Property tests (hypothesis) of the three decoders of the wire format on damaged streams.

Streams are built from frames of every type (and unknown ones, and wrong lengths), then damaged
(bits flipped, bytes inserted, zeroed or deleted, garbage spliced in) and cut into random chunks.
On every stream: the C fast path and the pure-Python splitter report exactly the same packets,
drops and counters, and agree with a transcription of the spec (fuzz/decoder_diff.py); and the
firmware's byte-at-a-time FrameDecoder (its native build, fuzz/firmware_decoder.py) reaches the
same verdict on every frame, with the same raw bytes for the good ones.
"""
from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import IN_CI
from fuzz import decoder_diff, firmware_decoder
from protocol import MESSAGE_CLASSES
from protocol.codec import encode_frame
from protocol.framing import CFrameSplitter
from tests.conftest import examples

pytestmark = pytest.mark.timeout(300)
TYPE_IDS = sorted(MESSAGE_CLASSES)


@st.composite
def frames(draw):
    type_id = draw(st.one_of(st.sampled_from(TYPE_IDS), st.integers(0, 255)))
    cls = MESSAGE_CLASSES.get(type_id)
    size = cls.PAYLOAD_BYTES if cls is not None and draw(st.booleans()) else draw(
        st.integers(0, 60))
    payload = draw(st.binary(min_size=size, max_size=size))
    return encode_frame(type_id, draw(st.integers(0, 255)), payload)


@st.composite
def damaged_streams(draw):
    stream = bytearray(b"".join(draw(st.lists(frames(), min_size=1, max_size=12))))
    for _ in range(draw(st.integers(0, 6))):
        kind = draw(st.sampled_from(["flip", "zero", "insert", "delete", "garbage"]))
        position = draw(st.integers(0, max(len(stream) - 1, 0)))
        if kind == "flip" and stream:
            stream[position] ^= 1 << draw(st.integers(0, 7))
        elif kind == "zero" and stream:
            stream[position] = 0
        elif kind == "insert":
            stream[position:position] = draw(st.binary(min_size=1, max_size=3))
        elif kind == "delete" and stream:
            del stream[position:position + draw(st.integers(1, 4))]
        elif kind == "garbage":
            stream[position:position] = draw(st.binary(min_size=1, max_size=120))
    return bytes(stream)


chunks = st.lists(st.integers(1, 80), max_size=40)


@settings(max_examples=examples(1500), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(damaged_streams(), chunks)
def test_c_and_python_decoders_agree_with_the_spec(stream, chunk_sizes):
    decoder_diff.check_stream(stream, chunk_sizes)


@settings(max_examples=examples(500), deadline=None)
@given(st.binary(max_size=600), chunks)
def test_random_bytes_never_break_a_decoder(stream, chunk_sizes):
    decoder_diff.check_stream(stream, chunk_sizes)


def test_the_c_fast_path_is_built():
    """Otherwise the comparison above would only compare Python with itself."""
    assert CFrameSplitter is not None, "protocol._framing is not built (pip install -e .)"


@pytest.fixture(scope="module")
def firmware():
    try:
        firmware_decoder.build()
    except firmware_decoder.ToolMissing as error:
        if IN_CI:
            pytest.fail(str(error))
        pytest.skip(str(error))
    return firmware_decoder


def expected_firmware_results(stream: bytes, kept: int) -> list[tuple[str, bytes | None, int | None]]:
    """What the firmware's decoder must report, from the spec: type and length are checked after
    the decoder (in the handler), so unknown_type and bad_length frames are good frames to it; of
    a good frame it keeps the first `kept` bytes and counts the whole length."""
    parts = stream.split(b"\x00")
    tail = parts.pop()
    expected = []
    for part in parts:
        if part:
            outcome, raw = decoder_diff.classify(part)
            if outcome in ("ok", "unknown_type", "bad_length"):
                expected.append(("ok", raw[:kept], len(raw)))
            else:
                expected.append((outcome, None, None))
    if len(tail) > decoder_diff.MAX_ENCODED_FRAME_BYTES:
        expected.append(("oversize", None, None))
    return expected


@settings(max_examples=examples(1500), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(damaged_streams())
def test_the_firmware_decoder_agrees_with_the_python_one(firmware, stream):
    assert firmware.decode(stream) == expected_firmware_results(stream, firmware.kept_bytes())
