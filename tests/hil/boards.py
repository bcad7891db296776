"""The boards the HIL suite runs against (`--board emu|sim|PORT`), each with a connected client.

- `emu`: `gs emulate --headless --fast --maze M --eeprom FILE` in its own process behind a real
  pty. Its controller plans in the maze it was started with, so a test that needs another maze
  gets a new emulator (`BoardPool.board_for(maze)`); a reset is a power cycle of the process
  (the EEPROM file stays).
- `sim`: the firmware (`make -C arduino`) in the simavr harness, free-running behind its pty,
  reset when the port opens like a Nano; a reset is the harness's reset (the EEPROM is kept).
- a serial port: the real board; a reset is closing and reopening the port (DTR pulse).

Every process started here is ended by `close()`, which the fixtures call even when a test fails.
"""
from __future__ import annotations

import os
import select
import signal
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

from groundstation.link import BoardClient, Link

REPO = Path(__file__).resolve().parents[2]
START_TIMEOUT_S = 20.0
REBOOT_TIMEOUT_S = 20.0
# `gs` as the installed script runs it (`python -m groundstation.cli` would load the CLI twice,
# as __main__ and as groundstation.cli, and its UserError would not be caught)
GS = [sys.executable, "-c", "import sys; from groundstation.cli import main; sys.exit(main())"]


def _read_pty_line(process: subprocess.Popen, timeout_s: float, stderr_path: Path) -> str:
    deadline = time.monotonic() + timeout_s
    buffer = b""
    fd = process.stdout.fileno()
    while b"\n" not in buffer:
        remaining = deadline - time.monotonic()
        if remaining <= 0 or process.poll() is not None:
            stderr = stderr_path.read_text(errors="replace")[-1500:]
            raise RuntimeError(f"no 'PTY ...' line from {process.args} within {timeout_s} s "
                               f"(exit code {process.poll()}, output {buffer!r}, stderr {stderr})")
        ready, _, _ = select.select([fd], [], [], remaining)
        if ready:
            chunk = os.read(fd, 4096)
            if not chunk:
                continue
            buffer += chunk
    line = buffer.split(b"\n", 1)[0].decode().strip()
    if not line.startswith("PTY "):
        raise RuntimeError(f"{process.args}: first line {line!r}, expected 'PTY /dev/pts/N'")
    return line.split(" ", 1)[1]


def _end_process(process: subprocess.Popen | None) -> None:
    if process is None or process.poll() is not None:
        return
    try:
        os.killpg(process.pid, signal.SIGTERM)
    except ProcessLookupError:
        return
    try:
        process.wait(10)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait(10)


class BoardUnderTest:
    """One board and a connected BoardClient (`client` changes after `reset()`)."""

    kind = "port"
    any_maze = True          # False: the board plans only in the maze it was started with

    def __init__(self, port: str) -> None:
        self.port = port
        self.maze_name: str | None = None
        self.link: Link | None = None
        self.client: BoardClient | None = None

    def connect(self) -> None:
        self.link = Link(self.port)
        self.link.open()
        self.client = BoardClient(self.link)

    def _connect_or_close(self, find_port):
        """Start (find_port() returns the port) and connect; on any failure end it all."""
        try:
            self.port = find_port()
            self.connect()
        except BaseException:
            self.close()
            raise
        return self

    def disconnect(self) -> None:
        if self.client is not None:
            self.client.close()
            self.client = None
        if self.link is not None:
            self.link.close()
            self.link = None

    @contextmanager
    def released(self):
        """The port free for another program (e.g. `gs hil PORT`), then connected again."""
        self.disconnect()
        try:
            yield self.port
        finally:
            self.connect()

    def reset(self) -> None:
        """A reset of the board; returns once the client is connected to the rebooted board."""
        self.disconnect()            # reopening the port pulses DTR: the Nano resets
        self.connect()

    def raw_write(self, data: bytes) -> None:
        """Bytes to the board as they are (bad frames), under the link's write lock."""
        link = self.link
        with link._write_lock:       # the link offers no raw write: it only sends good frames
            link._conn.write(data)
            link._conn.flush()

    def close(self) -> None:
        self.disconnect()


class EmulatorBoard(BoardUnderTest):
    kind = "emu"
    any_maze = False

    def __init__(self, maze_name: str, workdir: Path) -> None:
        super().__init__("")
        self.maze_name = maze_name
        self.eeprom_path = workdir / "emulator-eeprom.json"
        self.stderr_path = workdir / "emulator-stderr.log"
        self.process: subprocess.Popen | None = None

    def start(self) -> "EmulatorBoard":
        command = GS + ["emulate", "--headless", "--fast",
                   "--maze", self.maze_name, "--eeprom", str(self.eeprom_path)]
        with open(self.stderr_path, "wb") as stderr:
            self.process = subprocess.Popen(command, cwd=REPO, stdout=subprocess.PIPE,
                                            stderr=stderr, start_new_session=True)
        return self._connect_or_close(lambda: _read_pty_line(self.process, START_TIMEOUT_S,
                                                             self.stderr_path))

    def reset(self) -> None:
        """A power cycle: the process ends and starts again on the same EEPROM file."""
        self.disconnect()
        _end_process(self.process)
        self.start()

    def close(self) -> None:
        self.disconnect()
        _end_process(self.process)
        self.process = None


class SimBoard(BoardUnderTest):
    kind = "sim"

    def __init__(self, elf_path: Path, workdir: Path) -> None:
        super().__init__("")
        self.elf_path = elf_path
        self.eeprom_path = workdir / "simavr-eeprom.bin"
        self.sim = None

    def start(self) -> "SimBoard":
        from groundstation.sim import SimAvr

        self.sim = SimAvr(self.elf_path, reset_on_open=True, eeprom_path=self.eeprom_path)
        return self._connect_or_close(lambda: self.sim.start().pty_path)

    def reset(self) -> None:
        """The harness resets the MCU (as the Nano's reset pin): wait for the new boot's HELLO."""
        old = self.link.hello
        self.sim.reset()
        deadline = time.monotonic() + REBOOT_TIMEOUT_S
        while time.monotonic() < deadline:
            hello = self.link.hello
            if hello is not None and hello is not old and self.link.connected:
                return
            time.sleep(0.02)
        raise AssertionError(f"no HELLO from the simulated board within {REBOOT_TIMEOUT_S} s "
                             f"after the harness reset it")

    def close(self) -> None:
        self.disconnect()
        if self.sim is not None:
            self.sim.stop()
            self.sim = None


def build_firmware() -> Path:
    """`make -C arduino` under the build's file lock (`gs firmware build`'s own build: pytest-xdist
    workers starting together build once, the others wait and find it up to date); the ELF."""
    from groundstation.cli import UserError
    from groundstation.commands import firmware

    try:
        return firmware.build(quiet=True)
    except UserError as error:
        raise AssertionError(f"make -C arduino failed: {error}") from None


class BoardPool:
    """The board of the session; for the emulator one process per maze, kept until another
    maze is asked for."""

    def __init__(self, selection: str, elf_path: Path | None = None) -> None:
        self.selection = selection
        self.elf_path = elf_path
        self._workdir = tempfile.TemporaryDirectory(prefix="hil-boards-")
        self.workdir = Path(self._workdir.name)
        self.current: BoardUnderTest | None = None

    @property
    def kind(self) -> str:
        return self.selection if self.selection in ("emu", "sim") else "port"

    def board_for(self, maze_name: str = "paper-4x4") -> BoardUnderTest:
        current = self.current
        if current is not None and (current.any_maze or current.maze_name == maze_name):
            if current.client is None:
                current.connect()
            return current
        if current is not None:
            current.close()
            self.current = None
        if self.selection == "emu":
            board = EmulatorBoard(maze_name, self.workdir).start()
        elif self.selection == "sim":
            board = SimBoard(self.elf_path, self.workdir).start()
        else:
            board = BoardUnderTest(self.selection)
            board.connect()
        self.current = board
        return board

    def release_simulator(self) -> None:
        """Ends the free-running simulated board, if that is the current one (the next
        board_for starts it again, on the same EEPROM file): its harness simulates at full speed
        even while nobody talks to it, which costs a pin-level run on this machine a core."""
        if self.current is not None and self.current.kind == "sim":
            self.current.close()
            self.current = None

    def close(self) -> None:
        if self.current is not None:
            self.current.close()
            self.current = None
        self._workdir.cleanup()
