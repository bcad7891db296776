"""Explain a fuzz_firmware input: the operations it runs, one a line (for triaging a crash).

    python -m fuzz.firmware_script fuzz/build/artifacts/fuzz_firmware-crash-...

The format is the one fuzz/firmware/fuzz_firmware.cpp reads (its opening comment).
"""
from __future__ import annotations

import struct
import sys
from pathlib import Path

from protocol import MESSAGE_CLASSES

MAX_PAYLOAD_BYTES = 56


def operations(data: bytes) -> list[str]:
    lines, i = [], 0
    while i < len(data):
        op = data[i] & 7
        i += 1
        if op <= 3:
            if i + 3 > len(data):
                break
            type_id, seq, n = data[i], data[i + 1], data[i + 2] % (MAX_PAYLOAD_BYTES + 1)
            payload = data[i + 3:i + 3 + n].ljust(n, b"\x00")
            i += 3 + n
            cls = MESSAGE_CLASSES.get(type_id)
            name = cls.SCHEMA.name if cls else f"type 0x{type_id:02x}"
            shown = ""
            if cls is not None and len(payload) == cls.PAYLOAD_BYTES:
                shown = repr(cls.unpack(payload))
            lines.append(f"FRAME {name} seq {seq} payload {n} B {payload.hex()} {shown}")
        elif op == 4:
            if i >= len(data):
                break
            n = min(data[i], len(data) - i - 1)
            lines.append(f"RAW {data[i + 1:i + 1 + n].hex()}")
            i += 1 + n
        elif op == 5:
            if i >= len(data):
                break
            lines.append(f"ADVANCE {data[i] * 4} ms")
            i += 1
        elif op == 6:
            lines.append("REBOOT (EEPROM kept)")
        else:
            if i + 10 > len(data):
                break
            ir = [v & 0x3FF for v in struct.unpack_from("<4H", data, i)]
            steps = struct.unpack_from("<bb", data, i + 8)
            lines.append(f"SENSORS ir {ir} encoder steps {steps}")
            i += 10
    return lines


if __name__ == "__main__":
    for line in operations(Path(sys.argv[1]).read_bytes()):
        print(line)
