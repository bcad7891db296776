"""The recording file format: append-only, self-delimiting records, each with its own CRC-32.

    record = "MR" | kind u8 | length u16 LE | t_ns u64 LE | data (length bytes) | crc32 u32 LE

The CRC-32 (zlib) covers kind, length, t_ns and data. `t_ns` is the host's wall clock
(time.time_ns()) when the bytes arrived or left. A file starts with a META record (JSON: format,
version, protocol version, schema hash, port). Because every record carries its length and CRC,
a file cut at any byte (a crash, an unplugged disk) reads back every record before the cut, and
a damaged region costs only the records in it: the reader looks for the next "MR" whose record
checks out. Kinds are in RecordKind.
"""
from __future__ import annotations

import enum
import json
import struct
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from groundstation.link.errors import RecordingError

MAGIC = b"MR"
HEADER = struct.Struct("<2sBHQ")          # magic, kind, length, t_ns
TRAILER = struct.Struct("<I")
MAX_DATA_BYTES = 0xFFFF
FORMAT_NAME = "micromouse-gs recording"
FORMAT_VERSION = 1


class RecordKind(enum.IntEnum):
    META = 0        # JSON object: format, version, protocol_version, schema_hash, port, ...
    RX_FRAME = 1    # one frame from the board: its COBS bytes without the 0x00 delimiters
    TX_FRAME = 2    # one frame the host sent, the same way
    RX_BYTES = 3    # raw bytes as read from the port, garbage included (optional)
    EVENT = 4       # JSON object: a link event (state change, reboot)


@dataclass(frozen=True)
class Record:
    kind: RecordKind
    t_ns: int
    data: bytes

    def json(self) -> dict:
        return json.loads(self.data.decode("utf-8"))


def encode_record(kind: int, t_ns: int, data: bytes) -> bytes:
    if len(data) > MAX_DATA_BYTES:
        raise ValueError(f"record of {len(data)} bytes exceeds {MAX_DATA_BYTES}")
    head = HEADER.pack(MAGIC, kind, len(data), t_ns)
    crc = zlib.crc32(data, zlib.crc32(head[2:])) & 0xFFFFFFFF
    return head + data + TRAILER.pack(crc)


def encode_json_record(kind: int, t_ns: int, content: dict) -> bytes:
    return encode_record(kind, t_ns, json.dumps(content, sort_keys=True).encode("utf-8"))


class RecordingReader:
    """Iterate over the records of a file; counts what it had to skip.

    `damaged_bytes`: bytes skipped to resynchronise after a bad record; `truncated_bytes`: an
    incomplete record at the end (the cut)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        try:
            self._data = self.path.read_bytes()
        except OSError as error:
            raise RecordingError(f"cannot read recording {path}: {error.strerror}") from None
        self.damaged_bytes = 0
        self.truncated_bytes = 0
        self.meta: dict | None = None

    def check_format(self) -> dict:
        """The META record, or RecordingError when the file is not a recording."""
        first = next(iter(self), None)
        if first is None or first.kind != RecordKind.META:
            raise RecordingError(f"{self.path} is not a gs recording (no META record at the start)")
        meta = first.json()
        if meta.get("format") != FORMAT_NAME:
            raise RecordingError(f"{self.path}: META says format {meta.get('format')!r}, "
                                 f"expected {FORMAT_NAME!r}")
        if meta.get("version", 0) > FORMAT_VERSION:
            raise RecordingError(f"{self.path}: recording format version {meta['version']} is "
                                 f"newer than this gs reads ({FORMAT_VERSION})")
        self.meta = meta
        return meta

    def __iter__(self) -> Iterator[Record]:
        data = self._data
        size = len(data)
        position = 0
        self.damaged_bytes = self.truncated_bytes = 0
        overhead = HEADER.size + TRAILER.size
        bad_start = None          # where the current unreadable stretch began
        bad_is_cut = False        # ... and whether it looked like a record cut by the end of file
        while position + overhead <= size:
            magic, kind, length, t_ns = HEADER.unpack_from(data, position)
            end = position + HEADER.size + length + TRAILER.size
            if magic == MAGIC and end <= size:
                body = data[position + HEADER.size:end - TRAILER.size]
                crc = zlib.crc32(body, zlib.crc32(data[position + 2:position + HEADER.size]))
                if crc & 0xFFFFFFFF == TRAILER.unpack_from(data, end - TRAILER.size)[0] and \
                        kind in RecordKind._value2member_map_:
                    if bad_start is not None:
                        self.damaged_bytes += position - bad_start
                        bad_start = None
                    yield Record(RecordKind(kind), t_ns, body)
                    position = end
                    continue
            if bad_start is None:
                bad_start, bad_is_cut = position, magic == MAGIC and end > size
            following = data.find(MAGIC, position + 1)
            position = following if following >= 0 else size
        if bad_start is None and position < size:
            bad_start, bad_is_cut = position, True
        if bad_start is not None:
            if bad_is_cut:
                self.truncated_bytes = size - bad_start
            else:
                self.damaged_bytes += size - bad_start
