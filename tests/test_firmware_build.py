"""The sketch builds with Debian's avr-gcc and Arduino core, fits the Nano's budgets (flash
<= 24,576 B, static RAM <= 1,280 B with the 16x16 maze), and `gs firmware` reports clearly."""
from __future__ import annotations

import subprocess

import pytest

from groundstation.commands import firmware
from groundstation import cli
from tests.conftest import require_tools

pytestmark = pytest.mark.timeout(600)


@pytest.fixture(scope="module")
def elf():
    require_tools("avr-g++", "avr-gcc", "avr-size", "make")
    return firmware.build(quiet=True)


def test_sketch_builds_elf_and_hex(elf):
    assert elf.exists() and firmware.HEX_PATH.exists()
    assert firmware.HEX_PATH.read_text().startswith(":")


# Issue 7's budgets are not met yet (docs/BENCHMARKS.md, "Firmware"): strict xfails, so the day
# a budget holds the marker must go, and a regression in the measured figures stays visible there.
@pytest.mark.xfail(strict=True, reason="flash is 30.7 KB against the 24,576 B budget (issue 7 open)")
def test_flash_budget(elf):
    report = firmware.budget_report(elf)
    assert report["flash_bytes"] <= firmware.FLASH_BUDGET_BYTES, report


@pytest.mark.xfail(strict=True, reason="static RAM is 1,367 B against the 1,280 B budget (issue 7 open)")
def test_static_ram_budget(elf):
    report = firmware.budget_report(elf)
    assert report["static_ram_bytes"] <= firmware.RAM_BUDGET_BYTES, report


def test_size_command_exit_code_follows_the_budget(elf, capsys):
    code = cli.main(["firmware", "size", "--elf", str(elf), "--json"])
    report = firmware.budget_report(elf)
    assert code == (0 if report["within_budget"] else 1)
    assert '"flash_bytes"' in capsys.readouterr().out


def test_missing_tool_is_a_one_line_user_error(monkeypatch, capsys):
    monkeypatch.setattr(firmware.shutil, "which", lambda tool: None)
    assert cli.main(["firmware", "flash", "/dev/ttyUSB0"]) == 2
    err = capsys.readouterr().err
    assert "avrdude is not installed: apt-get install avrdude" in err and len(err.splitlines()) == 1


def test_flash_tries_the_new_then_the_old_bootloader(tmp_path):
    commands = firmware.flash_commands("/dev/ttyUSB0", tmp_path / "x.hex")
    assert [c[c.index("-b") + 1] for c in commands] == ["115200", "57600"]
    assert all(c[:5] == ["avrdude", "-c", "arduino", "-p", "m328p"] for c in commands)


def test_sketch_opens_in_the_arduino_layout():
    sketch = firmware.ARDUINO_DIR / "micromouse"
    assert (sketch / "micromouse.ino").exists()
    # every source of the sketch sits beside the .ino (the IDE and arduino-cli compile them all)
    includes = subprocess.run(["grep", "-ho", '#include "[^"]*"', *map(str, sketch.glob("*.*"))],
                              capture_output=True, text=True).stdout.split("\n")
    for line in filter(None, includes):
        assert (sketch / line.split('"')[1]).exists(), line
