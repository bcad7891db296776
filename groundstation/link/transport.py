"""Opening a serial port or a pyserial URL, with errors that say what to do.

Accepts device paths (/dev/ttyUSB0, /dev/pts/5, COM3) and every pyserial URL (socket://,
rfc2217://, loop://, spy://) plus the emulator's in-process `emu://` scheme, served by
`emulator.device.protocol_emu` through pyserial's `protocol_handler_packages`.
"""
from __future__ import annotations

import errno
import os
import stat
import sys

import serial

from groundstation.link.errors import (
    PortBusy, PortNotFound, PortOpenFailed, PortPermissionDenied,
)

EMULATOR_HANDLER_PACKAGE = "emulator.device"
READ_TIMEOUT_S = 0.1
WRITE_TIMEOUT_S = 1.0

DIALOUT_ADVICE = ("add yourself to the group that owns it (Debian/Ubuntu: sudo usermod -aG dialout "
                  "$USER; Arch: uucp), then log out and back in")
BUSY_ADVICE = ("another program holds it: close the Arduino IDE's serial monitor, another gs, or "
               "stop ModemManager")


def is_url(port: str) -> bool:
    return "://" in port


def register_emulator_scheme() -> None:
    """Let `serial.serial_for_url` find the emulator's `emu://` handler."""
    if EMULATOR_HANDLER_PACKAGE not in serial.protocol_handler_packages:
        serial.protocol_handler_packages.append(EMULATOR_HANDLER_PACKAGE)


def open_port(port: str, baud: int = 115200, *, dtr: bool = True) -> serial.SerialBase:
    """Open `port` for the link: blocking reads with a short timeout, exclusive where possible.

    `dtr=True` (pyserial's default) resets a Nano on open, which is what we want: the sketch
    then sends its HELLO. Raises PortNotFound, PortPermissionDenied, PortBusy or PortOpenFailed.
    """
    register_emulator_scheme()
    if not is_url(port):
        _refuse_non_device(port)
    kwargs = dict(baudrate=baud, timeout=READ_TIMEOUT_S, write_timeout=WRITE_TIMEOUT_S,
                  do_not_open=True)
    if not is_url(port) and os.name == "posix":
        kwargs["exclusive"] = True
    try:
        connection = serial.serial_for_url(port, **kwargs)
    except ValueError as error:
        raise PortNotFound(f"{port}: {error} (known schemes: socket://, rfc2217://, loop://, "
                           f"spy://, emu://)") from None
    except serial.SerialException as error:
        raise _explain(port, error) from None
    connection.dtr = dtr
    try:
        connection.open()
    except (serial.SerialException, OSError) as error:
        raise _explain(port, error) from None
    except Exception as error:     # a URL handler's own error (emu://NOSUCHMAZE): say it plainly
        raise PortOpenFailed(f"cannot open {port}: {error}") from None
    return connection


NOT_A_PORT_ADVICE = ("give the board's serial device (/dev/ttyUSB0, /dev/ttyACM0, COM3: `gs ports` "
                     "lists them), a pty from `gs emulate --headless`, or a URL such as "
                     "emu://paper-4x4")


def _refuse_non_device(port: str) -> None:
    """A regular file or a folder is never a serial port: say so before opening it (opening
    it read-write would work, and pyserial's first ioctl would then fail with ENOTTY)."""
    try:
        mode = os.stat(port).st_mode
    except OSError:
        return                       # missing or unreadable: the open says which
    if stat.S_ISDIR(mode):
        raise PortOpenFailed(f"{port} is a folder, not a serial port: {NOT_A_PORT_ADVICE}")
    if stat.S_ISREG(mode):
        raise PortOpenFailed(f"{port} is a regular file, not a serial port: "
                             f"{NOT_A_PORT_ADVICE}")


def _explain(port: str, error: Exception):
    code = getattr(error, "errno", None)
    text = str(error)
    if code == errno.ENOENT or "No such file" in text or "FileNotFoundError" in text:
        return PortNotFound(f"no such port {port}: is the board plugged in? (`gs ports` lists "
                            f"the serial ports)")
    if code == errno.EACCES or (code is None and "Permission denied" in text):
        return PortPermissionDenied(f"permission denied opening {port}: {DIALOUT_ADVICE}")
    if code in (errno.EBUSY, errno.EAGAIN, errno.EWOULDBLOCK) or "lock" in text.lower() or \
            (sys.platform == "win32" and "Access is denied" in text):
        return PortBusy(f"{port} is busy: {BUSY_ADVICE}")
    if code == errno.ENOTTY or "Inappropriate ioctl" in text:
        return PortOpenFailed(f"{port} is not a serial port (a device without a terminal's "
                              f"settings, such as /dev/null): {NOT_A_PORT_ADVICE}")
    if "unknown URL scheme" in text or "invalid URL" in text.lower():
        return PortNotFound(f"{port}: {text}")
    return PortOpenFailed(f"cannot open {port}: {text}")
