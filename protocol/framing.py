"""Splits a byte stream into frames and checks each one: delimiters, COBS, CRC, type and length.

`FrameSplitter(classes, packet_type, max_encoded_bytes, on_drop)` is fed byte chunks of any
size and returns, per chunk, the `packet_type(seq, message, frame)` tuples of the frames it
completed.
`classes` has 256 entries, the message class of each type id or None; a class gives
`PAYLOAD_BYTES`, `unpack_values` (a `struct.Struct.unpack`) and `GROUPS` (None when the struct
values are the fields, else one int per field: 1 scalar, 0 NUL-padded text, N > 1 an array of N).
Each rejected frame calls `on_drop(reason, detail)` (which should not raise); `bytes_in`,
`frames_ok` and `bytes_dropped` count the bytes fed, the frames decoded and every byte that was
not part of a good frame (delimiters of good frames excepted).

Two implementations with identical results: the C extension `protocol._framing` (built by
`pip install -e .` when a C compiler and the Python headers are there) and `PyFrameSplitter`
below, used automatically when the extension is missing (or when the environment variable
MICROMOUSE_PURE_PYTHON is set). The tests check that both agree.
"""
from __future__ import annotations

import os
from binascii import crc_hqx

from protocol import cobs

DROP_REASONS = ("oversize", "cobs", "too_short", "crc", "unknown_type", "bad_length")
MIN_RAW_FRAME_BYTES = 4          # type, seq, crc16


class DecodeError(ValueError):
    """A frame cannot be decoded; `reason` is one of DROP_REASONS."""

    def __init__(self, reason: str, detail: str = ""):
        super().__init__(f"{reason}: {detail}" if detail else reason)
        self.reason = reason
        self.detail = detail


def check_frame(encoded: bytes, classes, max_encoded_bytes: int):
    """(class, raw frame) of one frame's COBS bytes (no delimiters), or raise DecodeError."""
    if len(encoded) > max_encoded_bytes:
        raise DecodeError("oversize", f"frame of {len(encoded)} bytes, more than "
                                      f"{max_encoded_bytes}")
    try:
        raw = cobs.decode(encoded)
    except cobs.CobsError:
        raise DecodeError("cobs", "a length code points past the end of the frame") from None
    if len(raw) < MIN_RAW_FRAME_BYTES:
        raise DecodeError("too_short", f"{len(raw)} bytes decoded, at least "
                                       f"{MIN_RAW_FRAME_BYTES} needed")
    received = raw[-2] | raw[-1] << 8
    computed = crc_hqx(raw[:-2], 0xFFFF)
    if received != computed:
        raise DecodeError("crc", f"received 0x{received:04x}, computed 0x{computed:04x}")
    cls = classes[raw[0]]
    if cls is None:
        raise DecodeError("unknown_type", f"type 0x{raw[0]:02x}")
    if len(raw) - 4 != cls.PAYLOAD_BYTES:
        raise DecodeError("bad_length", f"type 0x{raw[0]:02x} needs {cls.PAYLOAD_BYTES} payload "
                                        f"bytes, got {len(raw) - 4}")
    return cls, raw


class PyFrameSplitter:
    """The pure-Python FrameSplitter (see the module docstring)."""

    def __init__(self, classes, packet_type, max_encoded_bytes: int, on_drop) -> None:
        if len(classes) != 256:
            raise ValueError("classes needs 256 entries, one per type id")
        self._classes = tuple(classes)
        self._packet_type = packet_type
        self._on_drop = on_drop
        self.max_encoded_bytes = max_encoded_bytes
        self.bytes_in = self.frames_ok = self.bytes_dropped = 0
        self._pending = b""
        self._discarding = False

    def feed(self, data: bytes) -> list:
        data = bytes(data)
        self.bytes_in += len(data)
        parts = data.split(b"\x00")
        tail = parts.pop()
        packets = []
        if parts:
            if self._discarding:
                self.bytes_dropped += len(parts[0]) + 1
                self._discarding = False
                parts[0] = b""
            else:
                parts[0] = self._pending + parts[0]
            self._pending = b""
            new = tuple.__new__
            for part in parts:
                if not part:
                    continue
                try:
                    cls, raw = check_frame(part, self._classes, self.max_encoded_bytes)
                except DecodeError as error:
                    self.bytes_dropped += len(part) + 1
                    self._on_drop(error.reason, error.detail)
                    continue
                packets.append(new(self._packet_type, (raw[1], cls.unpack(raw[2:-2]), part)))
        if self._discarding:
            self.bytes_dropped += len(tail)
        elif len(self._pending) + len(tail) > self.max_encoded_bytes:
            size = len(self._pending) + len(tail)
            self.bytes_dropped += size
            self._pending = b""
            self._discarding = True
            self._on_drop("oversize", f"{size} bytes without a delimiter, more than "
                                      f"{self.max_encoded_bytes}")
        else:
            self._pending += tail
        self.frames_ok += len(packets)
        return packets


try:
    if os.environ.get("MICROMOUSE_PURE_PYTHON"):
        raise ImportError("MICROMOUSE_PURE_PYTHON is set")
    from protocol._framing import FrameSplitter as CFrameSplitter
except ImportError:
    CFrameSplitter = None

FrameSplitter = CFrameSplitter or PyFrameSplitter
ACCELERATED = CFrameSplitter is not None
