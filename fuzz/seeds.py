"""Seed inputs for the fuzzers, derived from protocol/golden_vectors.json.

`golden_frames()` gives every golden frame (delimiters included) with its name; `seed_streams()`
adds a few streams built from them that exercise the decoder's edges: all frames back to back,
frames without leading delimiters, a frame cut in half, a doubled delimiter, a frame with one byte
flipped, garbage before a frame, an oversize run. `write_corpus(directory)` writes them as files
(the libFuzzer and atheris corpus format: one input per file).

`firmware_scripts()` gives seeds for fuzz/firmware/fuzz_firmware.cpp, whose input is a script of
operations (see that file): every golden vector as a FRAME operation, and a few sessions (set
and save parameters then reboot, explore then speed run, HIL mode and sensor frames). Inputs
that once found a bug are kept in fuzz/regressions/TARGET/ and join the corpus.

    python -m fuzz.seeds DIR     writes DIR/fuzz_decoder, DIR/fuzz_firmware, DIR/atheris_decoder
"""
from __future__ import annotations

import hashlib
import json
import struct
import sys
from pathlib import Path

from protocol.golden import VECTORS_PATH


def golden_frames() -> list[tuple[str, bytes]]:
    """(message name, wire frame with both delimiters) for every golden vector."""
    vectors = json.loads(VECTORS_PATH.read_text())["vectors"]
    return [(v["name"], bytes.fromhex(v["frame_hex"])) for v in vectors]


def golden_requests() -> list[tuple[str, int, int, bytes]]:
    """(name, type id, seq, payload) of every golden vector (for structured fuzzers)."""
    vectors = json.loads(VECTORS_PATH.read_text())["vectors"]
    return [(v["name"], v["type"], v["seq"], bytes.fromhex(v["payload_hex"])) for v in vectors]


def seed_streams() -> list[bytes]:
    frames = [frame for _, frame in golden_frames()]
    streams = list(frames)
    streams.append(b"".join(frames))
    streams.append(b"".join(frame[1:] for frame in frames))           # one delimiter between
    longest = max(frames, key=len)
    streams.append(longest[: len(longest) // 2] + longest)            # a cut frame, then a whole one
    streams.append(b"\x00\x00\x00" + frames[2] + b"\x00\x00")
    flipped = bytearray(longest)
    flipped[len(flipped) // 2] ^= 0x10
    streams.append(bytes(flipped) + frames[2])
    streams.append(bytes(range(1, 256)) + frames[2])                  # garbage, oversize, a frame
    streams.append(b"\x55" * 200 + b"\x00" + frames[3])
    return streams


OP_FRAME, OP_RAW, OP_ADVANCE, OP_REBOOT, OP_SENSORS = 0, 4, 5, 6, 7


def _frame_op(type_id: int, seq: int, payload: bytes) -> bytes:
    return bytes((OP_FRAME, type_id, seq, len(payload))) + payload


def _command(seq: int, command: int, a: int = 0, b: int = 0, c: int = 0, value: int = 0) -> bytes:
    return _frame_op(0x30, seq, struct.pack("<BBBBH", command, a, b, c, value))


def _param_set(seq: int, index: int, value: float) -> bytes:
    return _frame_op(0x21, seq, struct.pack("<Bf", index, value))


def firmware_scripts() -> list[bytes]:
    scripts = [_frame_op(type_id, seq, payload) + bytes((OP_ADVANCE, 10))
               for _, type_id, seq, payload in golden_requests()]
    wait = bytes((OP_ADVANCE, 50))
    scripts.append(_param_set(1, 2, 1.5) + _param_set(2, 1, 1000.0) + _frame_op(0x24, 3, b"")
                   + wait + bytes((OP_REBOOT,)) + _frame_op(0x20, 4, b"\x02") + wait)
    scripts.append(_command(5, 1, 0, 255, 255) + wait
                   + bytes((OP_SENSORS,)) + struct.pack("<4Hbb", 900, 100, 100, 900, 20, 20)
                   + wait + _command(6, 5) + wait + _command(7, 2) + _command(7, 2))
    scripts.append(_command(8, 9, 1) + _frame_op(0x50, 9, bytes(26)) + wait + _command(10, 9, 0))
    scripts.append(_frame_op(0x23, 11, b"") + _frame_op(0x12, 12, struct.pack("<BHH", 0, 0, 0))
                   + wait + _command(13, 7, 0, 0, 0, 20) + wait)
    scripts.append(_param_set(14, 2, float("nan")) + _param_set(15, 0, 1e9) + _command(16, 99)
                   + bytes((OP_RAW, 8)) + b"\x05\x01\x02\x03\x04\x00\x07\x07" + wait)
    return scripts


def _write(directory: Path, inputs, prefix: bytes = b"") -> int:
    directory.mkdir(parents=True, exist_ok=True)
    for data in inputs:
        data = prefix + data
        (directory / hashlib.sha1(data).hexdigest()[:16]).write_bytes(data)
    return len(inputs)


def write_corpus(directory: str | Path, prefix: bytes = b"") -> int:
    """Write the seed streams into `directory` (one file each, named by hash), each after
    `prefix`; returns the count."""
    return _write(Path(directory), seed_streams(), prefix)


REGRESSIONS_DIR = Path(__file__).resolve().parent / "regressions"


def regressions(target: str) -> list[bytes]:
    """Inputs that once found a bug (fuzz/regressions/TARGET/*): always run first."""
    folder = REGRESSIONS_DIR / target
    return [path.read_bytes() for path in sorted(folder.glob("*"))] if folder.is_dir() else []


def write_all(root: str | Path) -> dict[str, int]:
    """Every target's seeds (and regression inputs) under `root`; returns the count per target."""
    root = Path(root)
    return {"fuzz_decoder": write_corpus(root / "fuzz_decoder")
            + _write(root / "fuzz_decoder", regressions("fuzz_decoder")),
            "atheris_decoder": write_corpus(root / "atheris_decoder", prefix=b"\x07"),
            "fuzz_firmware": _write(root / "fuzz_firmware", firmware_scripts()
                                    + regressions("fuzz_firmware"))}


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python -m fuzz.seeds DIR")
    for target, count in write_all(sys.argv[1]).items():
        print(f"{count} seeds for {target} in {Path(sys.argv[1]) / target}")
