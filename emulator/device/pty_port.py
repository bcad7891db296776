"""The emulator's serial port: a pty pair, as a USB serial adapter would appear to the host.

The emulator keeps the master; the host opens the slave (`/dev/pts/N`) with pyserial like any
serial port. The slave is set raw at once and kept open here, so the master never reads EIO when
a client closes. Packet mode (TIOCPKT) with EXTPROC on the slave tells the emulator when a client
opens the port (pyserial configures it, then flushes its input): that stands in for the DTR pulse
a real board sees, and the board answers with a HELLO.

`unplug()` closes both ends (a client sees its port vanish); `replug()` opens a new pair. Linux
may hand out another /dev/pts number (it does while the old one is still held open), so with `link_path` the emulator keeps a stable symlink pointed
at the current slave (as udev does with /dev/serial/by-id) and removes it while unplugged.
"""
from __future__ import annotations

import errno
import fcntl
import os
import select
import struct
import termios
import time
import tty
from pathlib import Path

TIOCPKT_DATA = 0x00
TIOCPKT_FLUSHREAD = 0x01
TIOCPKT_IOCTL = 0x40
OPEN_FLUSH_WAIT_S = 0.1     # after a client configured the port, how long to wait for its flush
EXTPROC = getattr(termios, "EXTPROC", 0o200000)   # Linux value; Python does not export it
READ_BYTES = 4096


class PtyPort:
    def __init__(self, link_path: str | os.PathLike | None = None) -> None:
        self.link_path = Path(link_path) if link_path is not None else None
        self.master: int | None = None
        self.slave: int | None = None
        self.path: str | None = None
        self._opened = False
        self._configured_at: float | None = None
        self.opens = 0
        self.open()

    def open(self) -> None:
        master, slave = os.openpty()
        tty.setraw(slave)
        attributes = termios.tcgetattr(slave)
        attributes[3] |= EXTPROC
        termios.tcsetattr(slave, termios.TCSANOW, attributes)
        fcntl.ioctl(master, termios.TIOCPKT, struct.pack("i", 1))
        os.set_blocking(master, False)
        self.master, self.slave = master, slave
        self.path = os.ttyname(slave)
        if self.link_path is not None:
            self._point_link()

    def _point_link(self) -> None:
        tmp = self.link_path.with_name(f".{self.link_path.name}.{os.getpid()}.tmp")
        try:
            tmp.unlink()
        except FileNotFoundError:
            pass
        os.symlink(self.path, tmp)
        os.replace(tmp, self.link_path)

    def close(self) -> None:
        for fd in (self.master, self.slave):
            if fd is not None:
                try:
                    os.close(fd)
                except OSError:
                    pass
        self.master = self.slave = None
        if self.link_path is not None and self.link_path.is_symlink() and \
                os.readlink(self.link_path) == self.path:
            self.link_path.unlink()

    unplug = close

    def replug(self) -> None:
        self.close()
        self.open()

    def take_opened(self) -> bool:
        """True once after a client opened the port. pyserial's open configures the port
        (TIOCPKT_IOCTL) and then flushes its input (TIOCPKT_FLUSHREAD): the HELLO must come after
        the flush or the flush would eat it. A client that configures without flushing counts as
        opened OPEN_FLUSH_WAIT_S later; a flush alone (mid-session) does not count."""
        if self._configured_at is not None and \
                time.monotonic() - self._configured_at > OPEN_FLUSH_WAIT_S:
            self._configured_at = None
            self._opened = True
        opened, self._opened = self._opened, False
        return opened

    def poll(self, timeout_s: float) -> bytes:
        """Wait up to timeout_s for host bytes; returns them (b"" if none)."""
        if self.master is None:
            if timeout_s > 0:
                select.select([], [], [], timeout_s)
            return b""
        try:
            readable, _, _ = select.select([self.master], [], [], timeout_s)
            if not readable:
                return b""
            packet = os.read(self.master, READ_BYTES + 1)
        except (BlockingIOError, InterruptedError):
            return b""
        except OSError as error:
            if error.errno in (errno.EIO, errno.EBADF):
                return b""
            raise
        if not packet:
            return b""
        if packet[0] == TIOCPKT_DATA:
            return packet[1:]
        if packet[0] & TIOCPKT_IOCTL:
            self._configured_at = time.monotonic()
        if packet[0] & TIOCPKT_FLUSHREAD and self._configured_at is not None:
            self._configured_at = None
            self._opened = True
            self.opens += 1
        return b""

    def write(self, data: bytes) -> int:
        """Write what the pty takes now (non-blocking); returns the byte count written."""
        if self.master is None:
            return 0
        try:
            return os.write(self.master, data)
        except (BlockingIOError, InterruptedError):
            return 0
        except OSError as error:
            if error.errno in (errno.EIO, errno.EBADF):
                return 0
            raise
