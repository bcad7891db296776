"""The simavr harness, free-running: its PTY line, serial round trips through the pty, exact
debug-pin cycle counts, the stack high-water mark, EEPROM persistence across resets and restarts,
reset on open, clean exits on signals. Driven with the harness's own test sketch."""
from __future__ import annotations

import json
import os
import re
import signal
import stat
import subprocess
import time

import pytest

from groundstation.sim import SimAvr, ensure_harness
from sim_support import SketchLink, greeted_link, running, end_process, require_sim_tools

pytestmark = [pytest.mark.firmware, pytest.mark.timeout(90)]


@pytest.fixture(scope="module")
def sketch_elf():
    return require_sim_tools()


@pytest.fixture
def sim(sketch_elf, tmp_path):
    with running(SimAvr(sketch_elf, eeprom_path=tmp_path / "eeprom.bin", reset_on_open=True)) as simulator:
        yield simulator


@pytest.fixture
def link(sim):
    with greeted_link(sim) as connection:  # opening the pty or a lock-step start boots it
        yield connection


def test_first_line_names_the_pty(sketch_elf, tmp_path):
    process = subprocess.Popen([str(ensure_harness()), str(sketch_elf)], stdin=subprocess.PIPE,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        first = process.stdout.readline()
        match = re.fullmatch(r"PTY (/dev/pts/\d+)\n", first)
        assert match, f"first line {first!r}"
        assert stat.S_ISCHR(os.stat(match.group(1)).st_mode)
    finally:
        process.terminate()
        assert end_process(process) == 0


def test_bytes_round_trip_through_the_pty(link):
    commands = set(b"MICPZWRDX")
    payload = bytes(b for b in range(256) if b not in commands) * 2
    link.write(payload)
    assert link.read_exactly(len(payload)) == payload


def test_debug_pin_region_cycles_are_exact(sim, link):
    for _ in range(3):
        assert link.command(b"M") == ["M"]
    regions = sim.stats().regions
    # region 7: a loop of exactly 300 cycles plus the 2-cycle sbi that raised the pin
    assert (regions[7].count, regions[7].min_cycles, regions[7].max_cycles) == (3, 302, 302)
    # region 8: sbi then cbi, nothing between: the edge-to-edge time is the sbi's 2 cycles
    assert (regions[8].count, regions[8].min_cycles, regions[8].max_cycles) == (3, 2, 2)
    assert set(regions) == {7, 8}


def test_stack_high_water_mark(sim, link, sketch_elf):
    symbols = subprocess.run(["avr-nm", str(sketch_elf)], capture_output=True, text=True,
                             check=True).stdout
    end_symbol = int(re.search(r"^([0-9a-f]+) \w _end$", symbols, re.M).group(1), 16) & 0xFFFF
    before = sim.stats()
    assert before.static_end == end_symbol
    sram_above_static = before.ramend + 1 - before.static_end
    assert 0 < before.stack_unused_bytes < sram_above_static
    assert link.command(b"D") == ["D"]  # 21 nested frames of >= 16 bytes each
    after = sim.stats()
    assert before.stack_unused_bytes - after.stack_unused_bytes >= 21 * 16
    assert after.stack_lowest_touched == after.static_end + after.stack_unused_bytes


def test_eeprom_persists_across_reset_and_restart(sketch_elf, tmp_path):
    eeprom = tmp_path / "eeprom.bin"
    with SimAvr(sketch_elf, eeprom_path=eeprom, reset_on_open=True) as sim:
        link = SketchLink(sim)
        assert link.read_lines(1) == ["BOOT 255"]
        assert link.command(b"W\x2a") == ["W"]
        sim.reset()                       # the harness's reset command
        assert link.read_lines(1) == ["BOOT 42"]
        assert link.command(b"W\x07") == ["W"]
        sim.send_signal(signal.SIGUSR2)   # the reset signal
        assert link.read_lines(1) == ["BOOT 7"]
        link.close()
    contents = eeprom.read_bytes()
    assert len(contents) == 1024 and contents[0] == 7 and contents[1:] == b"\xff" * 1023
    with SimAvr(sketch_elf, eeprom_path=eeprom, reset_on_open=True) as sim:
        link = SketchLink(sim)
        assert link.read_lines(1) == ["BOOT 7"]
        assert link.command(b"R") == ["R 7"]
        link.close()


def test_opening_the_pty_resets_the_mcu_like_dtr(sketch_elf):
    with SimAvr(sketch_elf, reset_on_open=True) as sim:
        for _ in range(2):
            link = SketchLink(sim)
            assert link.read_lines(1) == ["BOOT 255"]
            assert link.command(b"xyz\n") == ["xyz"]
            link.close()
        assert sim.stats().resets == 2


@pytest.mark.parametrize("signal_number", [signal.SIGTERM, signal.SIGINT])
def test_exits_cleanly_on_a_signal_and_writes_stats(sketch_elf, tmp_path, signal_number):
    stats_path = tmp_path / "stats.json"
    process = subprocess.Popen([str(ensure_harness()), str(sketch_elf), "--stats", str(stats_path)],
                               stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    try:
        assert process.stdout.readline().startswith("PTY ")
        process.stdin.write("stats\n")
        process.stdin.flush()
        assert process.stdout.readline().startswith("ok {")
        process.send_signal(signal_number)
        assert end_process(process) == 0
        stats = json.loads(stats_path.read_text())
        assert stats["cycles"] > 0 and stats["state"] == "running"
        assert "stack: " in process.stderr.read()
    finally:
        end_process(process)


def test_realtime_is_not_faster_than_the_wall_clock(sketch_elf):
    with SimAvr(sketch_elf, realtime=True) as sim:
        time.sleep(0.6)
        stats = sim.stats()
    assert stats.simulated_s > 0.1
    assert stats.sim_s_per_wall_s <= 1.05


def test_a_file_that_is_not_an_elf_is_refused(tmp_path):
    bogus = tmp_path / "firmware.elf"
    bogus.write_text("not an ELF\n")
    result = subprocess.run([str(ensure_harness()), str(bogus)], capture_output=True, text=True,
                            timeout=30)
    assert result.returncode == 1
    assert str(bogus) in result.stderr and "ELF" in result.stderr
    assert result.stdout == ""


def test_a_watchdog_reset_restarts_the_sketch_and_keeps_measuring(sim, link):
    assert link.command(b"D") == ["D"]
    used_before = sim.stats().stack_unused_bytes
    assert link.command(b"X") == ["X"]       # hangs with the watchdog armed
    assert link.read_lines(1) == ["BOOT 255"]
    assert link.command(b"ok?\n") == ["ok?"]  # running again after the watchdog reset
    stats = sim.stats()
    assert stats.resets == 2                 # the open, then the watchdog
    assert stats.stack_unused_bytes == used_before  # the high-water mark survives resets
