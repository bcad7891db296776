"""An `emu://` board lives as long as the one command that opened it: say so where it matters.

`gs params emu://... set` reads the value back from a board that stops when the command ends;
the next command starts a fresh emulator (defaults, or what its `eeprom=FILE` holds). A run
started without `--wait` ends with the command too. These notes say what happens and the way
to keep a board between commands: `gs emulate --headless` and its PTY.
"""
from __future__ import annotations

KEEP_ONE_RUNNING = ("to keep a board between commands run `gs emulate --headless` and use the "
                    "PTY it prints")


def is_emulator_url(port: str) -> bool:
    return port.startswith("emu://")


def eeprom_file(port: str) -> str | None:
    from emulator.device.protocol_emu import parse_url
    from serial import SerialException
    try:
        return parse_url(port)[0].eeprom
    except SerialException:
        return None


def after_param_set(port: str) -> str:
    """What a set parameter becomes, for the line after `gs params PORT set`."""
    if not is_emulator_url(port):
        return "(read back; `gs params PORT save` keeps it after a reset)"
    eeprom = eeprom_file(port)
    fresh = "with the defaults" if eeprom is None else f"from {eeprom}"
    return (f"(read back from {port}, an emulator inside this command: it ends now and the value "
            f"with it; the next command starts a new emulator {fresh}; {KEEP_ONE_RUNNING})")


def after_save(port: str) -> str:
    if not is_emulator_url(port):
        return "parameters saved to EEPROM"
    eeprom = eeprom_file(port)
    if eeprom is None:
        return (f"parameters saved to the EEPROM of {port}, which is in memory only and ends "
                f"with this command (add ?eeprom=FILE to the URL to keep one; "
                f"{KEEP_ONE_RUNNING})")
    return f"parameters saved to EEPROM ({eeprom}, read by the next emu:// board that names it)"


def run_without_wait(port: str, action: str) -> str | None:
    """A note for `gs run emu://... ACTION` without --wait: the run dies with the command."""
    if not is_emulator_url(port):
        return None
    return (f"note: {port} is an emulator inside this command and stops with it, so the "
            f"{action} ends now too: add --wait to follow it, or {KEEP_ONE_RUNNING}")
