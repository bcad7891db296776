"""The bad-input corpus (fuzz/bad_input.py): every malformed maze file gets an error naming its
file, line and column; every bad frame, bad value, unknown command, wrong-state command and
stretch of garbage (wrong baud rate included) gets a clear error from the board, which keeps
answering PING: the emulator, and the firmware ELF under simavr when it builds."""
from __future__ import annotations

import os
import subprocess
import sys
import threading
import time
import tty
from pathlib import Path

import pytest

from conftest import IN_CI, require_tools
from emulator.maze import MazeError, load_maze
from fuzz import decoder_diff
from fuzz.bad_input import (
    MAZE_CASES, CorpusReport, build_firmware_elf, open_emulator_port, run_on_simavr,
    run_wire_corpus, wire_cases, write_maze_corpus,
)
from fuzz.seeds import golden_frames
from fuzz.uart import misframe
from groundstation.link import Link, NoHello

REPO = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.timeout(240)
# the `gs` entry point (not `python -m groundstation.cli`, under which a UserError raised by a
# command is another class than the one main() catches, and prints a traceback)
GS = [sys.executable, "-c", "import sys; from groundstation.cli import main; sys.exit(main())"]


@pytest.mark.parametrize("case", MAZE_CASES, ids=[case.filename for case in MAZE_CASES])
def test_a_malformed_maze_file_gets_a_located_error(tmp_path, case):
    (_, path), = [(c, p) for c, p in write_maze_corpus(tmp_path) if c is case]
    with pytest.raises(MazeError) as caught:
        load_maze(str(path))
    error = caught.value
    text = str(error)
    assert case.phrase in text
    where = str(path) + (f":{case.line}" if case.line else "") + \
        (f":{case.column}" if case.column else "")
    assert text.startswith(where + ": "), text
    assert getattr(error, "line", 0) == case.line and getattr(error, "column", 0) == case.column


def test_the_cli_says_what_is_wrong_in_one_line(tmp_path):
    for case, path in write_maze_corpus(tmp_path)[:6]:
        done = subprocess.run([*GS, "maze", "show", str(path)], capture_output=True, text=True,
                              timeout=60, cwd=REPO)
        assert done.returncode == 2, done
        assert "Traceback" not in done.stderr
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and str(path) in lines[0] and case.phrase in lines[0], lines


def test_the_emulator_refuses_every_bad_input_and_keeps_answering(tmp_path):
    emulator, port = open_emulator_port(tmp_path)
    try:
        report = CorpusReport("emulator", run_wire_corpus(port))
    finally:
        port.close()
        emulator.stop()
    print("\n".join(report.lines()))
    assert len(report.outcomes) == len(wire_cases()) > 100
    assert not report.failures, "\n".join(report.lines())
    assert emulator.runner.error is None


@pytest.fixture(scope="module")
def firmware_elf(tmp_path_factory):
    require_tools("avr-gcc", "make", "simavr")
    elf, problem = build_firmware_elf(REPO / "arduino", REPO / "fuzz" / "build" / "avr")
    if elf is None:
        message = f"the firmware does not build (make -C arduino): {problem}"
        if IN_CI:
            pytest.fail(message)
        pytest.skip(message)
    return elf


@pytest.mark.firmware
def test_the_firmware_under_simavr_refuses_every_bad_input_and_keeps_answering(firmware_elf):
    report, stats = run_on_simavr(firmware_elf)
    print("\n".join(report.lines()))
    print(f"simavr: {stats.state}, {stats.simulated_s:.1f} s simulated, stack never used "
          f"{stats.stack_unused_bytes} B")
    assert stats.state != "crashed", f"the firmware crashed under simavr (pc {stats.raw.get('pc')})"
    assert len(report.outcomes) == len(wire_cases())
    assert not report.failures, "\n".join(report.lines())


def _stream_of_board_frames() -> bytes:
    return b"".join(frame for _, frame in golden_frames()) * 3


@pytest.mark.parametrize("sent,received", [(115200, 57600), (57600, 115200), (115200, 38400),
                                           (250000, 115200)])
def test_wrong_baud_garbage_costs_only_itself_in_the_decoder(sent, received):
    garbage = misframe(_stream_of_board_frames(), sent, received)
    result = decoder_diff.check_stream(garbage + golden_frames()[2][1], [7, 31, 64])
    # the frame after the garbage gets through (the leading delimiter ends the garbage)
    assert result["packets"] and result["packets"][-1][2] == golden_frames()[2][1][1:-1]


def test_a_board_at_the_wrong_baud_gives_no_hello_with_the_hint():
    master, slave = os.openpty()
    tty.setraw(slave)
    path = os.ttyname(slave)
    garbage = misframe(_stream_of_board_frames(), 115200, 57600)
    stop = threading.Event()

    def board_at_115200_read_at_57600():
        while not stop.is_set():
            try:
                os.write(master, garbage[:200])
            except OSError:
                return
            time.sleep(0.05)
    writer = threading.Thread(target=board_at_115200_read_at_57600, daemon=True)
    writer.start()
    link = Link(path, baud=57600, hello_timeout_s=1.5, reconnect=False)
    try:
        with pytest.raises(NoHello, match="a wrong baud rate looks like this"):
            link.open()
    finally:
        stop.set()
        link.close()
        writer.join(2)
        os.close(master)
        os.close(slave)
