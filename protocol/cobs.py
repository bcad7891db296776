"""Consistent Overhead Byte Stuffing (Cheshire and Baker, 1999), in plain Python.

`encode(data)` returns bytes without any 0x00: each block is a length code (1..255) followed
by up to 254 data bytes; a code below 0xFF stands for the data up to the next zero (which it
replaces), 0xFF for 254 bytes with no zero after them. `decode` reverses it. The streaming
decoder's fast path does the same decoding in C (protocol/_framing.c).
"""
from __future__ import annotations

MAX_BLOCK_BYTES = 254


class CobsError(ValueError):
    """Bytes that are not a valid COBS encoding."""


def encode(data: bytes) -> bytes:
    out = bytearray()
    segments = bytes(data).split(b"\x00")
    for index, segment in enumerate(segments):
        last = index == len(segments) - 1
        while len(segment) >= MAX_BLOCK_BYTES:
            out.append(0xFF)
            out += segment[:MAX_BLOCK_BYTES]
            segment = segment[MAX_BLOCK_BYTES:]
            if not segment and last:
                return bytes(out)
        out.append(len(segment) + 1)
        out += segment
    return bytes(out)


def decode(encoded: bytes) -> bytes:
    """Raises CobsError for a zero byte or a length code that points past the end."""
    out = bytearray()
    index, length = 0, len(encoded)
    while index < length:
        code = encoded[index]
        if code == 0:
            raise CobsError(f"a zero byte at offset {index}")
        end = index + code
        if end > length:
            raise CobsError(f"the length code at offset {index} points past the end")
        block = encoded[index + 1:end]
        if 0 in block:
            raise CobsError(f"a zero byte inside the block at offset {index}")
        out += block
        index = end
        if code < 0xFF and index < length:
            out.append(0)
    return bytes(out)
