"""The board client: parameters with read-back, refusals, retries with exactly-once execution,
progress, map download and ping (against the fake board on a pty)."""
from __future__ import annotations

import math

import pytest

from fakeboard import FakeBoard
from groundstation.link import BoardRefused, Link, ParamError, RequestTimeout
from groundstation.link.client import BoardClient
from link_helpers import board, client, link, wait_until  # noqa: F401  (fixtures)
from protocol import PARAMS, Command, ParamSet, enum_value

pytestmark = pytest.mark.timeout(60)


def test_param_list_has_every_parameter_with_its_range(client):
    table = client.params.list()
    assert [p.name for p in table] == [p.name for p in PARAMS]
    period = table[0]
    assert (period.name, period.min, period.max, period.unit) == ("control_period_ms", 2, 50, "ms")


def test_param_set_is_read_back_and_changes_the_board(board, client):
    assert client.params.set("kp_straight", 1.25) == 1.25
    assert board.params["kp_straight"] == 1.25
    assert client.params.get("kp_straight") == 1.25
    assert client.params.set("control_period_ms", 8) == 8


@pytest.mark.parametrize("name, value, words", [
    ("kp_straight", 99, "out of range 0..50"),
    ("control_period_ms", 1, "out of range 2..50 ms"),
    ("kp_straight", math.nan, "not a finite number"),
    ("kp_straight", "fast", "not a number"),
    ("control_period_ms", 2.5, "whole number"),
    ("kp_straigth", 1, "unknown parameter 'kp_straigth'"),
])
def test_param_set_refused_locally_says_why_and_sends_nothing(board, client, name, value, words):
    client.params.list()
    sets_before = board.received["ParamSet"]
    with pytest.raises(ParamError, match=words):
        client.params.set(name, value)
    assert board.received["ParamSet"] == sets_before
    assert board.params["kp_straight"] == 0.5


def test_board_refusal_names_the_result(client):
    with pytest.raises(BoardRefused, match="OUT_OF_RANGE") as error:
        client.request(ParamSet(index=2, value=500.0))
    assert error.value.result_name == "OUT_OF_RANGE"
    with pytest.raises(BoardRefused, match="COMMAND SPEED_RUN: BAD_STATE"):
        client.speed_run()


def test_save_and_reset(board, client):
    client.params.set("kp_straight", 2.0)
    client.params.save()
    assert board.saved_params["kp_straight"] == 2.0
    table = client.params.reset()
    assert {p.name: p.value for p in table}["kp_straight"] == 0.5


def test_commands_reach_the_board(board, client):
    client.explore("dfs", target=(3, 2))
    client.stop()
    client.estop()
    client.return_to_start()
    client.reset_maze()
    client.set_telemetry_rate(50)
    assert board.executed == {"START_EXPLORE": 1, "STOP": 1, "ESTOP": 1, "RETURN_TO_START": 1,
                              "RESET_MAZE": 1, "SET_TELEMETRY_RATE": 1}
    assert board.telemetry_rate_hz == 50


@pytest.mark.parametrize("faults", [dict(skip_first_ack=True), dict(drop_every_nth_rx=2)])
def test_retried_commands_run_exactly_once(faults):
    with FakeBoard(**faults) as faulty:
        connection = Link(faulty.path, hello_timeout_s=3.0)
        try:
            connection.open()
            board_client = BoardClient(connection, timeout_s=0.1, retries=4)
            for _ in range(10):
                board_client.reset_maze()
            board_client.explore()
            assert faulty.executed["RESET_MAZE"] == 10
            assert faulty.executed["START_EXPLORE"] == 1
            assert connection.stats.retries >= 5
        finally:
            connection.close()


def test_no_ack_at_all_times_out_with_the_link_state(board, client):
    board.drop_every_nth_rx = 1                       # the board hears nothing
    with pytest.raises(RequestTimeout, match=r"no ACK for COMMAND \(seq \d+\) after 2 tries"):
        client.request(Command(command=enum_value("Command", "STOP")), 0.05, retries=1)
    assert board.executed["STOP"] == 0


def test_calibration_reports_progress_and_returns_every_sample(client):
    progress = []
    samples = client.calibrate(10, on_progress=progress.append)
    assert [s.sample_index for s in samples] == list(range(10))
    assert samples[3].ir_raw == (103, 203, 303, 403)
    assert progress[-1] == 100 and progress == sorted(progress)


def test_map_download_is_whole(client):
    cells = client.download_map("WALLS")
    assert cells == bytes((i * 7) & 0xFF for i in range(256))
    assert client.download_map_sized("FLOOD")[:2] == (16, 16)


def test_ping_measures_a_round_trip(client):
    rtts = [client.ping() for _ in range(20)]
    assert all(0 < rtt < 0.5 for rtt in rtts)
    snapshot = client.stats()
    assert snapshot.rtt_median_s is not None and snapshot.frames_tx >= 20


def test_stats_count_lost_frames_and_crc_errors(board, link):
    from protocol import cobs

    from protocol import Telemetry, encode
    frames = [encode(Telemetry(time_ms=i), 100 + i) for i in range(10)]
    raw = bytearray(cobs.decode(frames[5][1:-1]))
    raw[6] ^= 0x40                                     # a payload bit: the CRC no longer matches
    corrupted = b"\x00" + cobs.encode(bytes(raw)) + b"\x00"
    board.send_heartbeats = False
    board.write(frames[0])                             # the stream now continues from #100
    assert wait_until(lambda: link.stats.frames_rx >= 1 and link.stats._expected_seq == 101)
    before = link.stats.snapshot()
    board.write(b"".join(frames[1:5] + [corrupted] + frames[6:8] + frames[9:]))
    assert wait_until(lambda: link.stats.frames_rx >= before.frames_rx + 7)
    after = link.stats.snapshot()
    assert after.crc_errors - before.crc_errors == 1
    assert after.lost - before.lost == 2               # #105 corrupted and #108 missing
    assert after.bad_bytes > before.bad_bytes
