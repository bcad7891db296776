"""Link faults the emulator can inject, in the manner of QGroundControl's MockLink.

A fault spec is a comma-separated list of `NAME[:VALUE][@START_S]` items (docs/EMULATOR.md):

    drop:5            drop 5 % of the frames the board sends
    drop-rx:5         drop 5 % of the frames the host sends (the board never sees them)
    corrupt:0.001     flip one bit in each byte the board sends with probability 0.001
    corrupt-rx:0.001  the same for the bytes the host sends
    delay:20          hold every frame the board sends for 20 ms
    skip-first-ack    the first ACK of every acked request is not sent (a retry gets it)
    reboot:30         the board reboots once, 30 s after the emulator started
    reboot-every:30   the board reboots every 30 s
    silent:10@60      the board sends nothing for 10 s from 60 s on (without @: from 0 s)
    unplug:20         every 20 s the port vanishes for 0.5 s and comes back (a new pty)
    unplug:20/2       ... and stays away 2 s

`@START_S` delays any fault's start. Times are wall-clock seconds since the emulator started.
Random choices come from a generator seeded with the emulator's seed, so a run repeats.
"""
from __future__ import annotations

import random
from dataclasses import dataclass, field

DELIMITER = 0


class FaultSpecError(ValueError):
    """A fault spec that cannot be parsed; the message names the item and what is wrong."""


@dataclass
class FaultSpec:
    drop_pct: float = 0.0
    drop_rx_pct: float = 0.0
    corrupt_rate: float = 0.0
    corrupt_rx_rate: float = 0.0
    delay_ms: float = 0.0
    skip_first_ack: bool = False
    reboot_at_s: float | None = None
    reboot_every_s: float | None = None
    silent_for_s: float = 0.0
    silent_from_s: float = 0.0
    unplug_every_s: float | None = None
    unplug_down_s: float = 0.5
    start_s: dict[str, float] = field(default_factory=dict)   # fault name -> start time
    text: str = ""

    def active(self, name: str, elapsed_s: float) -> bool:
        return elapsed_s >= self.start_s.get(name, 0.0)

    def silent_at(self, elapsed_s: float) -> bool:
        return self.silent_for_s > 0 and \
            self.silent_from_s <= elapsed_s < self.silent_from_s + self.silent_for_s

    @property
    def any(self) -> bool:
        return bool(self.text)


def _number(item: str, value: str | None, low: float, high: float, unit: str) -> float:
    if value is None or value == "":
        raise FaultSpecError(f"fault {item!r}: needs a value ({unit}, {low:g}..{high:g})")
    try:
        number = float(value)
    except ValueError:
        raise FaultSpecError(f"fault {item!r}: {value!r} is not a number ({unit})") from None
    if not low <= number <= high:
        raise FaultSpecError(f"fault {item!r}: {number:g} is outside {low:g}..{high:g} ({unit})")
    return number


def parse_faults(text: str | None) -> FaultSpec:
    """Parse a fault spec (see the module docstring); raises FaultSpecError naming the item."""
    spec = FaultSpec(text=(text or "").strip())
    if not spec.text:
        return spec
    for item in spec.text.split(","):
        item = item.strip()
        if not item:
            raise FaultSpecError(f"fault spec {text!r}: empty item")
        body, _, start = item.partition("@")
        name, _, value = body.partition(":")
        name = name.strip().lower()
        value = value.strip() if ":" in body else None
        if start:
            spec.start_s[name] = _number(item, start, 0, 1e6, "start seconds")
        if name == "drop":
            spec.drop_pct = _number(item, value, 0, 100, "percent")
        elif name == "drop-rx":
            spec.drop_rx_pct = _number(item, value, 0, 100, "percent")
        elif name == "corrupt":
            spec.corrupt_rate = _number(item, value, 0, 1, "probability per byte")
        elif name == "corrupt-rx":
            spec.corrupt_rx_rate = _number(item, value, 0, 1, "probability per byte")
        elif name == "delay":
            spec.delay_ms = _number(item, value, 0, 60000, "ms")
        elif name == "skip-first-ack":
            if value is not None:
                raise FaultSpecError(f"fault {item!r}: takes no value")
            spec.skip_first_ack = True
        elif name in ("reboot", "reboot-every"):
            if start:
                raise FaultSpecError(f"fault {item!r}: the value is the time; @ is not allowed")
            seconds = _number(item, value, 0.1, 1e6, "seconds")
            if name == "reboot":
                spec.reboot_at_s = seconds
            else:
                spec.reboot_every_s = seconds
        elif name == "silent":
            spec.silent_for_s = _number(item, value, 0.001, 1e6, "seconds")
            spec.silent_from_s = spec.start_s.pop("silent", 0.0)
        elif name == "unplug":
            every, _, down = (value or "").partition("/")
            spec.unplug_every_s = _number(item, every, 0.1, 1e6, "seconds between unplugs")
            if down:
                spec.unplug_down_s = _number(item, down, 0.0, 1e6, "seconds unplugged")
        else:
            raise FaultSpecError(
                f"fault {item!r}: unknown fault {name!r} (known: drop, drop-rx, corrupt, "
                "corrupt-rx, delay, skip-first-ack, reboot, reboot-every, silent, unplug)")
    return spec


class FaultInjector:
    """Applies the byte and frame faults of a spec to the two directions of the link.

    `outgoing(frame, elapsed_s)` takes one whole encoded frame from the board and returns it
    (possibly corrupted) or None when it is dropped; `incoming(data, elapsed_s)` takes host bytes
    in any chunking and returns what the board gets. Counters say what was injected.
    """

    def __init__(self, spec: FaultSpec, seed: int = 0) -> None:
        self.spec = spec
        self._random = random.Random(f"faults:{seed}")
        self._rx_frame = bytearray()
        self._rx_dropping = False
        self.frames_dropped_out = 0
        self.frames_dropped_in = 0
        self.bytes_corrupted_out = 0
        self.bytes_corrupted_in = 0

    def _corrupt(self, data: bytes, rate: float) -> tuple[bytes, int]:
        if rate <= 0:
            return data, 0
        out = bytearray(data)
        flips = 0
        rnd = self._random.random
        for i in range(len(out)):
            if rnd() < rate:
                out[i] ^= 1 << self._random.randrange(8)
                flips += 1
        return bytes(out), flips

    def outgoing(self, frame: bytes, elapsed_s: float) -> bytes | None:
        spec = self.spec
        if spec.drop_pct and spec.active("drop", elapsed_s) and \
                self._random.random() * 100 < spec.drop_pct:
            self.frames_dropped_out += 1
            return None
        if spec.corrupt_rate and spec.active("corrupt", elapsed_s):
            frame, flips = self._corrupt(frame, spec.corrupt_rate)
            self.bytes_corrupted_out += flips
        return frame

    def incoming(self, data: bytes, elapsed_s: float) -> bytes:
        spec = self.spec
        if spec.drop_rx_pct and spec.active("drop-rx", elapsed_s):
            data = self._drop_incoming_frames(data)
        if spec.corrupt_rx_rate and spec.active("corrupt-rx", elapsed_s):
            data, flips = self._corrupt(data, spec.corrupt_rx_rate)
            self.bytes_corrupted_in += flips
        return data

    def _drop_incoming_frames(self, data: bytes) -> bytes:
        """Pass whole frames on or drop them; a frame ends at a delimiter byte."""
        out = bytearray()
        for byte in data:
            if byte == DELIMITER:
                if self._rx_frame:
                    if self._random.random() * 100 < self.spec.drop_rx_pct:
                        self.frames_dropped_in += 1
                    else:
                        out += self._rx_frame
                    self._rx_frame.clear()
                out.append(DELIMITER)
            else:
                self._rx_frame.append(byte)
        return bytes(out)
