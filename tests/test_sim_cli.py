"""`gs sim`: the clear errors (no firmware built, missing simavr packages) and a real run of the
test sketch behind the pty, ended by Ctrl-C, printing the measurements."""
from __future__ import annotations

import re
import signal
import subprocess
import sys

import pytest

import groundstation.sim
import groundstation.sim.build as sim_build
from groundstation.cli import main
from sim_support import SketchLink, end_process, require_sim_tools


def test_missing_default_firmware_says_how_to_build_it(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(groundstation.sim, "DEFAULT_FIRMWARE_ELF", tmp_path / "micromouse.elf")
    assert main(["sim"]) == 2
    error = capsys.readouterr().err
    assert "make -C arduino" in error and error.count("\n") == 1


def test_missing_simavr_headers_name_the_debian_packages(tmp_path, monkeypatch):
    monkeypatch.setattr(sim_build, "SIMAVR_HEADER", tmp_path / "sim_avr.h")
    with pytest.raises(sim_build.SimToolsMissing, match="libsimavr-dev"):
        sim_build.ensure_harness()


@pytest.mark.firmware
@pytest.mark.timeout(90)
def test_gs_sim_serves_the_firmware_and_reports_measurements(tmp_path):
    elf = require_sim_tools()
    eeprom = tmp_path / "eeprom.bin"
    process = subprocess.Popen(
        [sys.executable, "-m", "groundstation.cli", "sim", str(elf), "--eeprom", str(eeprom)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        first = process.stdout.readline()
        assert re.fullmatch(r"PTY /dev/pts/\d+\n", first), first

        class Opened:  # SketchLink needs only the pty path and the mode
            pty_path = first.split()[1]
            lockstep = False
        link = SketchLink(Opened())
        assert link.read_lines(1) == ["BOOT 255"]  # opening the pty reset the MCU
        assert link.command(b"M") == ["M"]
        assert link.command(b"W\x11") == ["W"]
        link.close()
        process.send_signal(signal.SIGINT)
        assert end_process(process, 30) == 0
        report = process.stdout.read()
        assert "simulated s per wall s" in report
        assert re.search(r"stack high-water: \d+ bytes of SRAM never used", report)
        assert "region 7: 1 times, cycles min 302 mean 302.0 max 302" in report
        assert eeprom.read_bytes()[0] == 0x11
    finally:
        end_process(process, 1)
