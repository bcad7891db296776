"""The firmware's FrameDecoder from Python: builds fuzz/firmware/decoder_probe.cpp with the
sketch's frame_codec.cpp into fuzz/build/libdecoder_probe.so (g++ or clang++) and calls it.

`decode(data)` returns the firmware's results in order as (outcome, the kept first bytes of the frame or None, its length or None), outcome
one of "ok", "cobs", "too_short", "oversize", "crc" (its FRAME_* codes), so a test can compare
them with the Python decoder's reasons (which also has unknown_type and bad_length: the firmware
checks those after the CRC, in its handler).
"""
from __future__ import annotations

import ctypes
import shutil
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SOURCES = [REPO / "fuzz" / "firmware" / "decoder_probe.cpp",
           REPO / "arduino" / "micromouse" / "frame_codec.cpp"]
HEADERS = [REPO / "arduino" / "micromouse" / "frame_codec.h",
           REPO / "arduino" / "micromouse" / "protocol_generated.h"]
LIBRARY = REPO / "fuzz" / "build" / "libdecoder_probe.so"
MAX_RAW_FRAME_BYTES = 60
OUTCOMES = {1: "ok", 2: "cobs", 3: "too_short", 4: "oversize", 5: "crc"}

_library = None


class ToolMissing(RuntimeError):
    """No C++ compiler."""


def build() -> Path:
    newest = max(path.stat().st_mtime for path in SOURCES + HEADERS)
    if LIBRARY.exists() and LIBRARY.stat().st_mtime >= newest:
        return LIBRARY
    compiler = shutil.which("g++") or shutil.which("clang++")
    if compiler is None:
        raise ToolMissing("no C++ compiler: apt-get install g++ (or clang)")
    LIBRARY.parent.mkdir(parents=True, exist_ok=True)
    temporary = LIBRARY.with_suffix(".so.tmp")
    subprocess.run([compiler, "-std=gnu++11", "-O2", "-fPIC", "-shared", "-DMICROMOUSE_NATIVE=1",
                    f"-I{REPO / 'arduino' / 'micromouse'}", *map(str, SOURCES), "-o",
                    str(temporary)], check=True, capture_output=True, timeout=120)
    temporary.replace(LIBRARY)
    return LIBRARY


def _load():
    global _library
    if _library is None:
        _library = ctypes.CDLL(str(build()))
        _library.probe_decode.restype = ctypes.c_int
        _library.probe_kept_bytes.restype = ctypes.c_int
    return _library


def kept_bytes() -> int:
    """How many of a frame's first bytes the firmware's decoder keeps (DECODER_KEPT_BYTES)."""
    return _load().probe_kept_bytes()


def decode(data: bytes) -> list[tuple[str, bytes | None, int | None]]:
    """(outcome, the frame's kept first bytes, its whole decoded length) per result; the last two
    None unless the outcome is ok."""
    library = _load()
    capacity = len(data) + 1
    buffer = (ctypes.c_uint8 * max(1, len(data))).from_buffer_copy(data or b"\0")
    results = (ctypes.c_uint8 * capacity)()
    raws = (ctypes.c_uint8 * (capacity * MAX_RAW_FRAME_BYTES))()
    lengths = (ctypes.c_uint8 * capacity)()
    count = library.probe_decode(buffer, len(data), results, raws, lengths, capacity)
    out = []
    for i in range(count):
        kept = min(lengths[i], library.probe_kept_bytes())
        raw = bytes(raws[i * MAX_RAW_FRAME_BYTES:i * MAX_RAW_FRAME_BYTES + kept])
        ok = results[i] == 1
        out.append((OUTCOMES[results[i]], raw if ok else None, lengths[i] if ok else None))
    return out
