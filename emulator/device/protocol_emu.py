"""pyserial URL handler for `emu://`: an emulated board in this process, no pty needed.

    import serial
    serial.protocol_handler_packages.append("emulator.device")
    port = serial.serial_for_url("emu://paper-4x4?seed=1&speed=fast&faults=drop:5", timeout=0.1)

URL: `emu://MAZE?OPTIONS`, MAZE a built-in or corpus name (`emu://corpus-07`), a fetched real
maze (`emu://mazefiles:classic/kirei`) or a file path (`emu:///abs/path.txt`,
`emu://mazes/x.txt`; empty = paper-4x4). Options: `seed=N`,
`speed=X` or `speed=fast`, `baud=N`, `faults=SPEC` (emulator/device/faults.py), `eeprom=PATH`,
`rate=HZ` (telemetry rate at boot) and `name=NAME`. Without `name` each open starts its own
emulator and close stops it. With `name`, the emulator lives on in the process after close, and
later opens of a URL with the same name reattach to it (a new HELLO, state kept), which is how a
test reconnects after an unplug; `shutdown(name)` stops it.
"""
from __future__ import annotations

import threading
import urllib.parse

import serial
from serial.serialutil import PortNotOpenError, SerialBase, SerialException

from emulator.device.faults import FaultSpecError
from emulator.device.inprocess_port import InProcessPort, PortGone
from emulator.device.server import DEFAULT_MAZE, Emulator, EmulatorOptions

_named: dict[str, Emulator] = {}
_named_lock = threading.Lock()


def parse_url(url: str) -> tuple[EmulatorOptions, str | None]:
    """(options, name) from an emu:// URL; raises SerialException saying what is wrong."""
    parts = urllib.parse.urlsplit(url)
    if parts.scheme != "emu":
        raise SerialException(f"{url}: expected an emu:// URL")
    maze = urllib.parse.unquote(parts.netloc + parts.path) or DEFAULT_MAZE
    options = EmulatorOptions(maze=maze)
    name = None
    for key, value in urllib.parse.parse_qsl(parts.query, keep_blank_values=True):
        try:
            if key == "seed":
                options.seed = int(value)
            elif key == "speed":
                if value == "fast":
                    options.fast = True
                else:
                    options.speed = float(value)
                    if not options.speed > 0:
                        raise ValueError("must be positive")
            elif key == "baud":
                options.baud = int(value)
                if options.baud <= 0:
                    raise ValueError("must be positive")
            elif key == "faults":
                options.faults = value
            elif key == "eeprom":
                options.eeprom = value
            elif key == "rate":
                options.telemetry_rate_hz = float(value)
            elif key == "name":
                name = value
            else:
                raise SerialException(f"{url}: unknown option {key!r} (known: seed, speed, baud, "
                                      "faults, eeprom, rate, name)")
        except ValueError as error:
            raise SerialException(f"{url}: option {key}={value!r}: {error}") from None
    return options, name


def _start(options: EmulatorOptions) -> Emulator:
    from emulator.maze import MazeError

    try:
        return Emulator(options, InProcessPort()).start()
    except (FaultSpecError, MazeError) as error:
        raise SerialException(str(error)) from None
    except (OSError, ValueError) as error:
        raise SerialException(f"emu://{options.maze}: {error}") from None


def emulator_for(name: str) -> Emulator | None:
    """The running named emulator (for tests: unplug, replug, reboot through its runner)."""
    return _named.get(name)


def shutdown(name: str | None = None) -> None:
    """Stop one named emulator, or all of them."""
    with _named_lock:
        names = [name] if name is not None else list(_named)
        for key in names:
            emulator = _named.pop(key, None)
            if emulator is not None:
                emulator.stop()


class Serial(SerialBase):
    """A pyserial port whose other end is an emulated board running in this process."""

    def open(self) -> None:
        if self._port is None:
            raise SerialException("port must be configured before it can be used")
        if self.is_open:
            raise SerialException("port already open")
        options, self._name = parse_url(self._port)
        if self._name is None:
            self._emulator = _start(options)
        else:
            with _named_lock:
                if self._name not in _named:
                    _named[self._name] = _start(options)
                self._emulator = _named[self._name]
        self.emulator = self._emulator
        try:
            self._generation = self._emulator.port.host_open()
        except PortGone as error:
            self._release()
            raise SerialException(f"{self._port}: {error}") from None
        self.is_open = True

    def _release(self) -> None:
        if self._name is None and self._emulator is not None:
            self._emulator.stop()
        self._emulator = None

    def close(self) -> None:
        if self.is_open:
            self.is_open = False
            self._release()

    def _reconfigure_port(self) -> None:
        pass      # baud, parity and so on do not matter in process

    def from_url(self, url: str) -> str:
        parse_url(url)
        return url

    def _port_or_raise(self) -> InProcessPort:
        if not self.is_open or self._emulator is None:
            raise PortNotOpenError()
        return self._emulator.port

    @property
    def in_waiting(self) -> int:
        try:
            return self._port_or_raise().host_in_waiting(self._generation)
        except PortGone as error:
            raise SerialException(f"{self._port}: {error}") from None

    def read(self, size: int = 1) -> bytes:
        port = self._port_or_raise()
        try:
            return port.host_read(size, self._timeout, self._generation)
        except PortGone as error:
            raise SerialException(f"{self._port}: device disconnected ({error})") from None

    def write(self, data) -> int:
        port = self._port_or_raise()
        try:
            return port.host_write(bytes(data), self._generation)
        except PortGone as error:
            raise SerialException(f"{self._port}: device disconnected ({error})") from None

    def reset_input_buffer(self) -> None:
        self._port_or_raise().host_reset_input()

    def reset_output_buffer(self) -> None:
        self._port_or_raise()

    def flush(self) -> None:
        self._port_or_raise()

    @property
    def out_waiting(self) -> int:
        return 0

    def cancel_read(self) -> None:
        pass

    def cancel_write(self) -> None:
        pass


def register() -> None:
    """Make `serial.serial_for_url("emu://...")` find this handler."""
    if "emulator.device" not in serial.protocol_handler_packages:
        serial.protocol_handler_packages.append("emulator.device")
