"""`gs ports`: the serial ports on this machine, likely Nanos marked, and what to do about access.

Prints one line per port (device, VID:PID, serial number, description); a port whose USB bridge
is one found on Nanos (CH340, FT232R, ATmega16U2, ...) is marked `<- likely a Nano`. A port this
user may not open gets the dialout-group advice.
"""
from __future__ import annotations

import json

from groundstation.link import ports as port_list
from groundstation.link.transport import DIALOUT_ADVICE


def register(subparsers) -> None:
    parser = subparsers.add_parser("ports", help="list serial ports, likely Nanos marked",
                                   description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object per line")
    parser.set_defaults(func=run)


def run(args) -> int:
    found = port_list.list_serial_ports()
    if args.json:
        for port in found:
            identity = port.identity
            print(json.dumps({
                "device": port.device, "description": port.description,
                "vid": identity.vid if identity else None, "pid": identity.pid if identity else None,
                "serial_number": identity.serial_number if identity else None,
                "likely_nano": port.bridge is not None, "bridge": port.bridge,
                "accessible": port.accessible}))
        return 0
    if not found:
        print("no serial ports found: is the board plugged in (with a data cable, not a "
              "charge-only one)? `lsusb` should list it.")
        print("no board at hand? `gs emulate --headless` prints a pty to use as PORT, or use "
              "emu://paper-4x4")
        return 0
    blocked = []
    for port in found:
        identity = port.identity
        usb = f"{identity.vid:04x}:{identity.pid:04x}" if identity else "-        "
        serial_number = f" serial {identity.serial_number}" if identity and \
            identity.serial_number else ""
        mark = f"  <- likely a Nano ({port.bridge})" if port.bridge else ""
        access = "" if port.accessible else "  [no permission]"
        print(f"{port.device:<16} {usb} {port.description}{serial_number}{mark}{access}")
        if not port.accessible:
            blocked.append(port.device)
    if blocked:
        print(f"you may not open {', '.join(blocked)}: {DIALOUT_ADVICE}")
    return 0
