"""The emulated board's EEPROM: the boot counter and the saved parameters, kept in a file.

Like the firmware's EEPROM image it survives reboots and is written all-or-nothing (a temporary
file renamed over the old one, with a CRC so a damaged file is noticed and ignored). Without a
path it lives in memory only, for the life of the process (what emu:// uses by default).
"""
from __future__ import annotations

import json
import os
import zlib
from pathlib import Path

from emulator.params import ParamStore

FORMAT = "micromouse-emulator-eeprom"
VERSION = 1


def default_eeprom_path() -> Path:
    """`$XDG_CACHE_HOME/micromouse-gs/emulator-eeprom.json` (~/.cache when unset)."""
    cache = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return cache / "micromouse-gs" / "emulator-eeprom.json"


def _crc(body: dict) -> int:
    return zlib.crc32(json.dumps(body, sort_keys=True).encode()) & 0xFFFFFFFF


class Eeprom:
    def __init__(self, path: str | os.PathLike | None = None) -> None:
        self.path = Path(path) if path is not None else None
        self.boot_count = 0
        self.saved_params: dict[str, float] | None = None
        self.problems: list[str] = []
        if self.path is not None and self.path.exists():
            self._read()

    def _read(self) -> None:
        try:
            image = json.loads(self.path.read_text())
            body = {"format": image["format"], "version": image["version"],
                    "boot_count": image["boot_count"], "params": image["params"]}
            if image["format"] != FORMAT or image["version"] != VERSION:
                raise ValueError(f"format {image['format']!r} version {image['version']!r}, "
                                 f"expected {FORMAT!r} version {VERSION}")
            if image.get("crc") != _crc(body):
                raise ValueError("CRC mismatch")
        except (OSError, ValueError, KeyError, TypeError) as error:
            self.problems.append(f"EEPROM {self.path}: unreadable ({error}); starting blank")
            return
        self.boot_count = int(body["boot_count"]) & 0xFFFF
        self.saved_params = dict(body["params"]) if body["params"] is not None else None

    def _write(self) -> None:
        if self.path is None:
            return
        body = {"format": FORMAT, "version": VERSION, "boot_count": self.boot_count,
                "params": self.saved_params}
        image = dict(body, crc=_crc(body))
        self.path.parent.mkdir(parents=True, exist_ok=True)
        tmp = self.path.with_name(self.path.name + f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(image, indent=1))
        os.replace(tmp, self.path)

    def count_boot(self) -> int:
        """Increment and store the boot counter (u16, wraps); returns the new count."""
        self.boot_count = (self.boot_count + 1) & 0xFFFF
        self._write()
        return self.boot_count

    def save_params(self, store: ParamStore) -> None:
        self.saved_params = store.as_dict()
        self._write()

    def load_params(self, store: ParamStore) -> list[str]:
        """Put the saved values into `store` (defaults stay where nothing valid was saved)."""
        problems = []
        for name, value in (self.saved_params or {}).items():
            try:
                index = store.index_of(name)
            except KeyError:
                problems.append(f"EEPROM: unknown parameter {name!r} skipped")
                continue
            result, _ = store.set(index, value)
            if result != "OK":
                problems.append(f"EEPROM: {name} = {value!r} refused ({result})")
        return problems
