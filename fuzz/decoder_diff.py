"""The decoder oracle: the C fast path, the pure-Python splitter and the spec must agree.

`check_stream(data, chunk_sizes)` feeds the same bytes, cut into the same chunks, to a
StreamDecoder on `protocol._framing` (C) and one on `protocol.framing.PyFrameSplitter`, and
compares everything they report: the packets (seq, message, COBS bytes), the drops (reason and
detail, in order) and the counters (bytes in, frames decoded, bytes dropped). It also checks both
against `reference_outcomes`, a straight transcription of SPEC.md section 3 ("the receiver, step
by step") that looks at the whole stream at once, so chunking cannot matter. Any difference
raises DecoderMismatch saying what differed; an exception from a decoder propagates (a decoder
must never raise on bad input). Used by the atheris target (fuzz/atheris_decoder.py) and the
hypothesis tests (tests/reliability/test_decoder_properties.py).
"""
from __future__ import annotations

from binascii import crc_hqx

from protocol import codec
from protocol.codec import MAX_ENCODED_FRAME_BYTES, MESSAGE_CLASSES, StreamDecoder
from protocol.framing import CFrameSplitter, PyFrameSplitter


class DecoderMismatch(AssertionError):
    """The implementations disagree; the message says on what."""


def _cobs_decode(encoded: bytes) -> bytes | None:
    """COBS as SPEC.md section 4 describes it (written here on purpose: an independent reading)."""
    out = bytearray()
    index = 0
    while index < len(encoded):
        code = encoded[index]
        index += 1
        end = index + code - 1
        if code == 0 or end > len(encoded):
            return None
        out += encoded[index:end]
        index = end
        if index < len(encoded) and code < 0xFF:
            out.append(0)
    return bytes(out)


def classify(encoded: bytes) -> tuple[str, bytes | None]:
    """('ok' | drop reason, raw frame or None) for one frame's COBS bytes, per SPEC.md 3."""
    if len(encoded) > MAX_ENCODED_FRAME_BYTES:
        return "oversize", None
    raw = _cobs_decode(encoded)
    if raw is None:
        return "cobs", None
    if len(raw) < 4:
        return "too_short", raw
    if crc_hqx(raw[:-2], 0xFFFF) != raw[-2] | raw[-1] << 8:
        return "crc", raw
    cls = MESSAGE_CLASSES.get(raw[0])
    if cls is None:
        return "unknown_type", raw
    if len(raw) - 4 != cls.PAYLOAD_BYTES:
        return "bad_length", raw
    return "ok", raw


def reference_outcomes(data: bytes) -> tuple[list[str], list[bytes]]:
    """(drop reasons in order, COBS bytes of the good frames in order) of a whole stream; an
    unterminated tail counts only when it is already too long to be a frame."""
    parts = data.split(b"\x00")
    tail = parts.pop()
    reasons, good = [], []
    for part in parts:
        if not part:
            continue
        outcome, _ = classify(part)
        if outcome == "ok":
            good.append(part)
        else:
            reasons.append(outcome)
    if len(tail) > MAX_ENCODED_FRAME_BYTES:
        reasons.append("oversize")
    return reasons, good


def _run(splitter_type, data: bytes, chunk_sizes) -> dict:
    decoder = StreamDecoder(keep_recent_drops=1 << 20, splitter_type=splitter_type)
    packets = []
    position = 0
    sizes = iter(chunk_sizes)
    while position < len(data):
        size = max(1, next(sizes, len(data)))
        packets += decoder.feed(data[position:position + size])
        position += size
    return {
        # repr: exact for floats and equal for NaN (a NaN field is a legal decode)
        "packets": [(p.seq, repr(p.message), bytes(p.frame)) for p in packets],
        "messages": [p.message for p in packets],
        "drops": [(d.reason, d.detail) for d in decoder.recent_drops],
        "bytes_in": decoder.bytes_in, "frames_ok": decoder.frames_ok,
        "bytes_dropped": decoder.bytes_dropped,
    }


def check_stream(data: bytes, chunk_sizes=()) -> dict:
    """Compare C, Python and the spec on `data` fed in `chunk_sizes` pieces (the rest in one);
    returns the Python result. Raises DecoderMismatch."""
    chunk_sizes = list(chunk_sizes)
    python = _run(PyFrameSplitter, data, chunk_sizes)
    if CFrameSplitter is not None:
        fast = _run(CFrameSplitter, data, chunk_sizes)
        for key in python:
            if key != "messages" and fast[key] != python[key]:
                raise DecoderMismatch(f"C and Python splitters differ in {key} on {data.hex()} "
                                      f"(chunks {chunk_sizes}): C {fast[key]!r}, Python "
                                      f"{python[key]!r}")
    reasons, good = reference_outcomes(data)
    if [reason for reason, _ in python["drops"]] != reasons:
        raise DecoderMismatch(f"drops {python['drops']} differ from the spec's {reasons} on "
                              f"{data.hex()}")
    if [frame for _, _, frame in python["packets"]] != good:
        raise DecoderMismatch(f"good frames differ from the spec's on {data.hex()}")
    if python["bytes_in"] != len(data) or python["frames_ok"] != len(good):
        raise DecoderMismatch(f"counters {python} do not match {len(data)} bytes, {len(good)} frames")
    for (seq, _, frame), message in zip(python["packets"], python["messages"]):
        raw = _cobs_decode(frame)
        if raw[1] != seq or type(message) is not MESSAGE_CLASSES[raw[0]]:
            raise DecoderMismatch(f"packet {message!r} seq {seq} is not frame {frame.hex()}")
        # every field the decoder produced packs back to the same payload (or is refused by the
        # encoder's range checks, which the decoder does not apply); texts are cut at their first
        # NUL and undecodable UTF-8 is replaced, so messages with texts cannot round-trip
        if any(f.base_type == "char" for f in message.SCHEMA.fields):
            continue
        try:
            payload = message.pack()
        except codec.EncodeError:
            continue
        if payload != raw[2:-2]:
            raise DecoderMismatch(f"{message!r} repacks to {payload.hex()}, not {raw[2:-2].hex()}")
    good_bytes = sum(len(frame) + 1 for frame in good)
    if python["bytes_dropped"] > len(data) or python["bytes_dropped"] + good_bytes > len(data):
        raise DecoderMismatch(f"bytes_dropped {python['bytes_dropped']} is more than was fed")
    return python


def chunks_from_seed(seed: int, length: int) -> list[int]:
    """A deterministic, varied list of chunk sizes (1..67 bytes) from one byte of fuzz input."""
    sizes, state, total = [], seed | 1, 0
    while total < length:
        state = (state * 1103515245 + 12345) & 0x7FFFFFFF
        size = 1 + (state >> 16) % 67 if seed else length
        sizes.append(size)
        total += size
    return sizes
