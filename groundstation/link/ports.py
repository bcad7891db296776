"""Serial ports on this machine: which look like a Nano, and finding a USB board again by identity.

A USB serial bridge is identified by VID:PID and serial number, since its node name can change
on replug (/dev/ttyUSB0 comes back as /dev/ttyUSB1). `identify(path)` records that identity
when a link opens; `find_again(identity)` finds the port's current name.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

from serial.tools import list_ports

# USB serial bridges found on Arduino Nanos and their clones (VID, PID) -> what it is.
KNOWN_BRIDGES: dict[tuple[int, int], str] = {
    (0x1A86, 0x7523): "CH340 (most Nano clones)",
    (0x1A86, 0x55D4): "CH9102 (newer Nano clones)",
    (0x0403, 0x6001): "FT232R (original Nano)",
    (0x2341, 0x0043): "ATmega16U2 (Uno R3)",
    (0x2341, 0x0001): "ATmega8U2 (Uno)",
    (0x2341, 0x0058): "Arduino Nano Every",
    (0x10C4, 0xEA60): "CP2102 (some Nano clones)",
}


@dataclass(frozen=True)
class PortIdentity:
    """Enough to find a USB serial port again after a replug."""
    vid: int
    pid: int
    serial_number: str | None
    location: str | None

    def describe(self) -> str:
        serial_text = f" serial {self.serial_number}" if self.serial_number else ""
        return f"{self.vid:04x}:{self.pid:04x}{serial_text}"


@dataclass(frozen=True)
class PortInfo:
    device: str
    description: str
    identity: PortIdentity | None
    bridge: str | None          # a KNOWN_BRIDGES entry when this looks like a Nano
    accessible: bool            # this user may open it for reading and writing


def list_serial_ports() -> list[PortInfo]:
    """Every serial port the OS lists, likely Nanos first."""
    ports = []
    for port in list_ports.comports():
        identity = None
        bridge = None
        if port.vid is not None and port.pid is not None:
            identity = PortIdentity(port.vid, port.pid, port.serial_number, port.location)
            bridge = KNOWN_BRIDGES.get((port.vid, port.pid))
        accessible = os.access(port.device, os.R_OK | os.W_OK) if os.path.exists(port.device) \
            else True
        ports.append(PortInfo(port.device, port.description or "", identity, bridge, accessible))
    ports.sort(key=lambda p: (p.bridge is None, p.device))
    return ports


def identify(device: str) -> PortIdentity | None:
    """The USB identity of a port path, or None for a pty, a URL or a non-USB port."""
    real = os.path.realpath(device) if os.path.exists(device) else device
    for port in list_ports.comports():
        if port.vid is None or port.pid is None:
            continue
        if port.device in (device, real):
            return PortIdentity(port.vid, port.pid, port.serial_number, port.location)
    return None


def find_again(identity: PortIdentity) -> str | None:
    """The current device path of the USB port with this identity, or None if it is not plugged.

    With a serial number the match is exact; without one (many CH340s have none) the VID:PID
    must be unique, and the same USB location wins when there are several.
    """
    candidates = [p for p in list_ports.comports()
                  if p.vid == identity.vid and p.pid == identity.pid]
    if identity.serial_number:
        candidates = [p for p in candidates if p.serial_number == identity.serial_number]
    if len(candidates) > 1 and identity.location:
        same_place = [p for p in candidates if p.location == identity.location]
        candidates = same_place or candidates
    return candidates[0].device if len(candidates) == 1 else None
