"""The emulator on a pty behind a stable link path, as every reliability run uses it.

`pty_emulator(folder, ...)` returns (emulator, path): an `Emulator` (not started) in the paper's
maze on a `PtyPort` whose symlink `folder/board` always points at the current /dev/pts node (as
udev's /dev/serial/by-id does for a USB board), so a Link reconnects to the same path.
"""
from __future__ import annotations

from pathlib import Path


def pty_emulator(folder, *, telemetry_rate_hz: float | None = None, faults: str = "",
                 seed: int = 1, maze: str = "paper-4x4"):
    from emulator.device.pty_port import PtyPort
    from emulator.device.server import Emulator, EmulatorOptions

    path = Path(folder) / "board"
    options = EmulatorOptions(maze=maze, seed=seed, faults=faults,
                              telemetry_rate_hz=telemetry_rate_hz)
    return Emulator(options, PtyPort(link_path=path)), path
