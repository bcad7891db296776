"""What a UART at the wrong baud rate makes of a byte stream (for the bad-input corpus).

`misframe(data, sent_baud, receiver_baud)` serialises `data` as 8N1 frames (a start bit 0, eight
data bits least significant first, a stop bit 1; the line idles at 1) at `sent_baud`, and
receives that waveform as a UART at `receiver_baud` would: it waits for the line to fall (a start
bit), samples the middle of each bit period, and checks the stop bit. A byte whose stop bit
reads 0 is a framing error: Linux delivers it as 0x00 unless the port was set to ignore parity
and framing errors (`framing_error="zero"`, the default, as pyserial leaves a port), or drops it
(`"drop"`). 115200-baud data read at 57600 is the classic "wrong baud rate" garbage.
"""
from __future__ import annotations

SAMPLES_PER_BIT = 16     # a UART looks for the start edge at 16x its baud rate


def line_levels(data: bytes) -> list[int]:
    """The line level of each bit period, 8N1, least significant bit first."""
    levels = []
    for byte in data:
        levels.append(0)
        levels.extend((byte >> bit) & 1 for bit in range(8))
        levels.append(1)
    return levels


def misframe(data: bytes, sent_baud: int, receiver_baud: int,
             framing_error: str = "zero") -> bytes:
    if framing_error not in ("zero", "drop"):
        raise ValueError("framing_error is 'zero' or 'drop'")
    levels = line_levels(data)
    end_s = len(levels) / sent_baud

    def level(t_s: float) -> int:
        index = int(t_s * sent_baud)
        return levels[index] if 0 <= index < len(levels) else 1

    out = bytearray()
    step_s = 1.0 / (receiver_baud * SAMPLES_PER_BIT)
    bit_s = 1.0 / receiver_baud
    t = 0.0
    while t < end_s:
        if level(t) == 1:
            t += step_s
            continue
        start = t
        if level(start + 0.5 * bit_s) != 0:          # a glitch, not a start bit
            t += step_s
            continue
        byte = 0
        for bit in range(8):
            byte |= level(start + (1.5 + bit) * bit_s) << bit
        if level(start + 9.5 * bit_s) == 1:
            out.append(byte)
        elif framing_error == "zero":
            out.append(0)
        t = start + 9.5 * bit_s                      # look for the next start bit from here
    return bytes(out)
