"""gs report: PNG plots and a summary from a recording made over the real link.

The recording is made the way a user makes one: `Link` to the in-process emulator
(`emu://paper-4x4`, five times real time) with a `Recorder` attached, a flood-fill exploration to
the goal and back, the maze size asked for, the link closed.
"""
from __future__ import annotations

import sys

import pytest

import protocol
from groundstation.cli import main
from groundstation.link import BoardClient, Link, Recorder
from groundstation.link.recording import HEADER, TRAILER, RecordKind, encode_json_record, encode_record
from groundstation.report.from_recording import trace_from_recording
from groundstation.report.summary import summarize_trace

pytestmark = pytest.mark.timeout(120)

FIGURES = ("maze", "speed", "pd_error", "ir", "pwm")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def record_exploration(path, raw_bytes: bool) -> None:
    # five times real time: at ten, on a loaded 2-core machine, the reader thread fell behind the
    # emulated UART once (1 frame of 1,176 dropped by the board side, as a real board would)
    link = Link("emu://paper-4x4?speed=5&seed=3", hello_timeout_s=5.0)
    link.open()
    try:
        client = BoardClient(link)
        recorder = Recorder(path, raw_bytes=raw_bytes, meta={"port": link.port}).attach(link)
        try:
            client.set_telemetry_rate(50)
            client.explore("floodfill").wait(timeout_s=60)
            client.params.get("maze_width")
            client.params.get("maze_height")
        finally:
            recorder.close()
    finally:
        link.close()


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    path = tmp_path_factory.mktemp("report") / "explore.rec"
    record_exploration(path, raw_bytes=True)
    return path


def _assert_png(path):
    data = path.read_bytes()
    assert data[:8] == PNG_MAGIC and len(data) > 10_000, path


def test_report_writes_the_plots_and_the_summary_of_a_recorded_run(recording, tmp_path, capsys):
    out = tmp_path / "report"
    assert main(["report", str(recording), "-o", str(out), "--maze", "paper-4x4"]) == 0
    printed = capsys.readouterr().out
    for name in FIGURES:
        _assert_png(out / f"{name}.png")
    summary = (out / "summary.txt").read_text()
    assert summary in printed
    assert "goal reached: yes" in summary and "run finished: yes" in summary
    assert "maze: 4x4" in summary and "0 lost" in summary


def test_the_trace_holds_the_run_as_the_board_reported_it(recording):
    trace = trace_from_recording(recording)
    summary = summarize_trace(trace)
    assert (trace.maze_width, trace.maze_height, trace.maze_size_source) == (4, 4, "PARAM_VALUE")
    assert summary["goal_reached"] and summary["cells_entered"] >= 6
    assert summary["cells_learned"] >= 6 and trace.wall_updates > 0
    assert trace.walls[(0, 0)] & 0x0F == 0b1110  # the start cell: walls E, S, W (paper-4x4)
    assert len(trace.time_s) > 200 and trace.duration_s > 5.0
    assert all(b >= a for a, b in zip(trace.time_s, trace.time_s[1:]))
    assert all(0.0 <= x <= 720.0 for x in trace.x_mm) and all(0.0 <= y <= 720.0 for y in trace.y_mm)
    assert max(trace.profile_pwm) >= 30 and max(max(r) for r in trace.ir_raw) > 100
    assert trace.frames_lost == 0 and trace.frames_dropped == 0


def test_a_frame_only_recording_gives_the_same_run(recording, tmp_path):
    frames_only = tmp_path / "frames.rec"
    record_exploration(frames_only, raw_bytes=False)
    trace = trace_from_recording(frames_only)
    assert summarize_trace(trace)["goal_reached"] and len(trace.time_s) > 200


def test_a_cut_recording_still_reports_what_it_holds(recording, tmp_path, capsys):
    cut = tmp_path / "cut.rec"
    data = recording.read_bytes()
    # cut 7 bytes into the first record that starts past the middle (never on a boundary)
    boundary = 0
    while boundary < len(data) // 2:
        length = int.from_bytes(data[boundary + 3:boundary + 5], "little")
        boundary += HEADER.size + length + TRAILER.size
    cut.write_bytes(data[: boundary + 7])
    out = tmp_path / "cut-report"
    assert main(["report", str(cut), "-o", str(out), "--json"]) == 0
    import json
    summary = json.loads(capsys.readouterr().out)
    assert summary["truncated_bytes"] > 0 and summary["telemetry_frames"] > 50
    assert len(summary["figures"]) == len(FIGURES)


def test_a_reboot_continues_the_time_axis(tmp_path):
    path = tmp_path / "reboot.rec"
    records = [encode_json_record(RecordKind.META, 0, {"format": "micromouse-gs recording",
                                                       "version": 1})]
    board_times_ms = [5000, 5050, 5100, 20, 70]  # the board rebooted after 5.1 s
    for seq, time_ms in enumerate(board_times_ms):
        frame = protocol.encode(protocol.Telemetry(time_ms=time_ms), seq)[1:-1]
        records.append(encode_record(RecordKind.RX_FRAME, 10**9 + seq * 10**7, frame))
    path.write_bytes(b"".join(records))
    trace = trace_from_recording(path)
    assert trace.time_s == pytest.approx([0.0, 0.05, 0.1, 0.12, 0.17])


def test_report_refuses_a_file_that_is_no_recording(tmp_path, capsys):
    bogus = tmp_path / "notes.txt"
    bogus.write_text("hello")
    assert main(["report", str(bogus), "-o", str(tmp_path / "out")]) == 2
    assert "is not a gs recording" in capsys.readouterr().err


def test_report_without_matplotlib_says_how_to_install_it(recording, tmp_path, capsys,
                                                          monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib -> ImportError
    assert main(["report", str(recording), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "pip install 'micromouse-gs[plot]'" in err
