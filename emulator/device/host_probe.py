"""A bare pyserial host for benchmarks and tests: send typed messages, wait for decoded ones.

Not the ground station's client (groundstation/link): no retries, no link state, just enough to
drive the emulator and look at what it sends. Works on a pty path or any pyserial URL (emu://).
"""
from __future__ import annotations

import time
from collections import deque

import serial

import protocol
from protocol import StreamDecoder, encode, enum_value

IN_PROGRESS = enum_value("Result", "IN_PROGRESS")


class HostProbe:
    def __init__(self, port: str, timeout_s: float = 0.05) -> None:
        self.port = serial.serial_for_url(port, 115200, timeout=timeout_s)
        self.decoder = StreamDecoder()
        self.seq = 0
        self.pending: deque = deque()     # packets read but not looked at yet
        self.seen: list = []              # every message looked at, oldest first

    def send(self, message, seq: int | None = None) -> int:
        seq = self.seq if seq is None else seq
        self.port.write(encode(message, seq))
        self.seq = (seq + 1) & 0xFF
        return seq

    def command(self, name: str, arg_a=0, arg_b=0, arg_c=0, arg_value=0, seq=None) -> int:
        return self.send(protocol.Command(enum_value("Command", name), arg_a, arg_b, arg_c,
                                          arg_value), seq)

    def _read(self) -> None:
        self.pending.extend(self.decoder.feed(self.port.read(max(1, self.port.in_waiting))))

    def wait_for(self, predicate, timeout_s: float, on_packet=None):
        """The first message from now on for which predicate(message) is true."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if not self.pending:
                self._read()
            while self.pending:
                packet = self.pending.popleft()
                self.seen.append(packet.message)
                if on_packet is not None:
                    on_packet(packet)
                if predicate(packet.message):
                    return packet.message
        recent = ", ".join(m.SCHEMA.name for m in self.seen[-5:])
        raise TimeoutError(f"nothing matched within {timeout_s} s (last seen: {recent})")

    def wait_name(self, name: str, timeout_s: float = 5.0):
        return self.wait_for(lambda m: m.SCHEMA.name == name, timeout_s)

    def ack(self, seq: int, timeout_s: float = 5.0, final: bool = True):
        """The ACK of request `seq` (with final, the first that is not IN_PROGRESS)."""
        return self.wait_for(lambda m: m.SCHEMA.name == "ACK" and m.acked_seq == seq and
                             (not final or m.result != IN_PROGRESS), timeout_s)

    def collect(self, seconds: float) -> list:
        """Every message that arrives in the next `seconds`."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self._read()
        out = [packet.message for packet in self.pending]
        self.pending.clear()
        self.seen += out
        return out

    def close(self) -> None:
        self.port.close()
