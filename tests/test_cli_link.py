"""The link commands of `gs`: ports, params, run, record, replay, export, connect, and their errors
(one line, exit 2, never a traceback), against the emulator over a pty and in process."""
from __future__ import annotations

import errno
import os
import pty
import subprocess
import sys
import tty

import pytest

from fakeboard import FakeBoard
from emulator.device.pty_port import PtyPort
from emulator.device.server import Emulator, EmulatorOptions
from groundstation.cli import main
from groundstation.link.transport import _explain

pytestmark = pytest.mark.timeout(90)


@pytest.fixture
def emulator_pty():
    port = PtyPort()
    emu = Emulator(EmulatorOptions(maze="paper-4x4", seed=3), port)
    try:
        emu.start()
        yield emu
    finally:
        emu.stop()


def gs(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(code, err, *words):
    assert code == 2
    assert err.count("\n") == 1 and "Traceback" not in err
    for word in words:
        assert word in err, err


def test_ports_lists_and_never_fails(capsys):
    code, out, err = gs(capsys, "ports")
    assert code == 0 and err == ""
    assert out.strip()


def test_params_list_get_set_save_reset(capsys, emulator_pty):
    port = emulator_pty.port.path
    code, out, _ = gs(capsys, "params", port, "list")
    assert code == 0 and "control_period_ms" in out and "range 2..50 ms" in out
    # an F32 parameter shows the step the board holds it in (protocol/schema.py frac_bits)
    assert "range 0.01..50 pwm/tick, step 0.000976562" in out
    code, out, _ = gs(capsys, "params", port, "set", "kp_straight", "2.5")
    assert code == 0 and "kp_straight = 2.5" in out and "read back" in out
    assert emulator_pty.board.params["kp_straight"] == 2.5
    code, out, _ = gs(capsys, "params", port, "get", "kp_straight")
    assert (code, out.strip()) == (0, "kp_straight = 2.5")
    assert gs(capsys, "params", port, "save")[0] == 0
    assert gs(capsys, "params", port, "reset")[0] == 0
    assert emulator_pty.board.params["kp_straight"] == 0.5


@pytest.mark.parametrize("argv, words", [
    (("set", "kp_straight", "99"), ["out of range 0..50"]),
    (("set", "kp_straight", "nan"), ["not a finite number"]),
    (("set", "nope", "1"), ["unknown parameter 'nope'"]),
])
def test_params_set_errors_say_why(capsys, emulator_pty, argv, words):
    one_line_error(*gs(capsys, "params", emulator_pty.port.path, *argv)[::2], *words)


def test_run_commands(capsys, emulator_pty):
    port = emulator_pty.port.path
    code, out, _ = gs(capsys, "run", port, "explore", "--algorithm", "dfs", "--target", "3,3")
    assert code == 0 and "explore: started" in out
    assert emulator_pty.board.robot.run_active
    code, out, err = gs(capsys, "run", port, "estop")
    assert code == 0 and "estop: done" in out, err
    one_line_error(*gs(capsys, "run", port, "explore", "--target", "x")[::2], "--target")


def test_record_replay_export(capsys, emulator_pty, tmp_path):
    port = emulator_pty.port.path
    recording = tmp_path / "session.rec"
    code, out, _ = gs(capsys, "record", port, "-o", str(recording), "--duration", "1.0",
                      "--rate", "100", "--raw")
    assert code == 0 and "recorded" in out
    code, out, _ = gs(capsys, "replay", str(recording), "--speed", "0")
    assert code == 0 and "replayed" in out and "IDLE" in out
    code, out, _ = gs(capsys, "export", str(recording), "--csv", str(tmp_path / "csv"))
    assert code == 0 and "TELEMETRY" in out
    rows = (tmp_path / "csv" / "telemetry.csv").read_text().splitlines()
    assert rows[0].startswith("time_s,unix_time_s,direction,seq,time_ms") and len(rows) > 50


def test_connect_prints_live_telemetry(capsys, emulator_pty):
    code, out, _ = gs(capsys, "connect", emulator_pty.port.path, "--rate", "50",
                      "--duration", "1.0")
    assert code == 0 and "connected to" in out and "cell (0,0)" in out


def test_connect_records_what_it_shows(capsys, emulator_pty, tmp_path):
    from groundstation.link.recording import RecordingReader
    recording = tmp_path / "connect.rec"
    code, out, _ = gs(capsys, "connect", emulator_pty.port.path, "--rate", "50",
                      "--duration", "1.0", "--record", str(recording))
    assert code == 0 and "cell (0,0)" in out
    reader = RecordingReader(recording)
    assert reader.check_format()["format"] == "micromouse-gs recording"
    assert sum(1 for record in reader if record.kind == 1) > 20     # RX frames: telemetry
    assert reader.damaged_bytes == 0


def test_no_such_port(capsys):
    one_line_error(*gs(capsys, "params", "/dev/ttyNOPE3", "list")[::2], "no such port",
                   "gs ports")


def test_port_busy(capsys, emulator_pty):
    from groundstation.link import Link
    with Link(emulator_pty.port.path) as holder:
        assert holder.connected
        one_line_error(*gs(capsys, "params", emulator_pty.port.path, "list")[::2], "busy",
                       "another program")


def test_no_hello(capsys):
    master, slave = pty.openpty()
    tty.setraw(slave)
    try:
        code, _, err = gs(capsys, "params", os.ttyname(slave), "--hello-timeout", "0.3", "list")
        one_line_error(code, err, "no HELLO", "sketch flashed", "baud")
    finally:
        os.close(master)
        os.close(slave)


def test_version_mismatch(capsys):
    with FakeBoard(schema_hash=0xDEADBEEF) as stale:
        one_line_error(*gs(capsys, "params", stale.path, "list")[::2], "0xdeadbeef",
                       "rebuild and flash")


def test_permission_denied_advice():
    # Tests run as root here, where EACCES cannot happen: check the wording of the mapping.
    error = _explain("/dev/ttyUSB0", OSError(errno.EACCES, "Permission denied"))
    assert "dialout" in str(error) and "/dev/ttyUSB0" in str(error)


def test_end_to_end_with_gs_emulate_in_another_process(tmp_path):
    emulator = subprocess.Popen([sys.executable, "-m", "groundstation.cli", "emulate",
                                 "--headless", "--maze", "paper-4x4", "--eeprom",
                                 str(tmp_path / "eeprom.json")],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        first = emulator.stdout.readline().split()
        assert first[0] == "PTY", first
        result = subprocess.run([sys.executable, "-m", "groundstation.cli", "params", first[1],
                                 "get", "control_period_ms"], capture_output=True, text=True,
                                timeout=30)
        assert result.returncode == 0, result.stderr
        assert result.stdout.strip() == "control_period_ms = 16 ms"
    finally:
        emulator.terminate()
        try:
            emulator.wait(10)
        except subprocess.TimeoutExpired:
            emulator.kill()
            emulator.wait(5)


def test_bench_link_prints_its_figures():
    result = subprocess.run([sys.executable, "-m", "groundstation.cli", "bench", "link", "--json",
                             "--pings", "20", "--seconds", "0.5"], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stderr
    import json
    figures = json.loads(result.stdout)
    assert figures["pings"] == 20 and figures["ping_median_ms"] > 0
    assert figures["receive_frames_per_s"] > 100 and 0 < figures["receive_cpu_pct"] < 100
