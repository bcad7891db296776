"""The link: handshake, version check, errors on opening, loss, reboot and reconnection (fake board)."""
from __future__ import annotations

import os
import pty
import threading
import tty

import pytest

from fakeboard import FakeBoard
from groundstation.link import (
    Link, LinkState, NoHello, PortBusy, PortNotFound, VersionMismatch,
)
from link_helpers import board, link, wait_until  # noqa: F401  (fixtures)
from protocol import PROTOCOL_VERSION, SCHEMA_HASH, Telemetry

pytestmark = pytest.mark.timeout(30)


def test_handshake_reports_the_boards_hello_and_connects(board, link):
    assert link.state is LinkState.CONNECTED
    assert link.hello.protocol_version == PROTOCOL_VERSION
    assert link.hello.schema_hash == SCHEMA_HASH
    assert link.hello.boot_count == board.boot_count


def test_host_sends_heartbeats_at_about_2_hz(board, link):
    before = board.received["Heartbeat"]
    assert wait_until(lambda: board.received["Heartbeat"] >= before + 3, timeout_s=3)


def test_stale_firmware_is_named_with_both_hashes_and_the_fix():
    with FakeBoard(schema_hash=0x1234ABCD) as stale:
        connection = Link(stale.path, hello_timeout_s=3.0)
        with pytest.raises(VersionMismatch) as error:
            connection.open()
        text = str(error.value)
        assert "0x1234abcd" in text and f"{SCHEMA_HASH:#010x}" in text
        assert "gs firmware flash" in text
        assert connection.state is LinkState.DISCONNECTED
        assert not connection._threads


def test_silent_port_gives_no_hello_with_what_to_check():
    master, slave = pty.openpty()
    tty.setraw(slave)
    try:
        connection = Link(os.ttyname(slave), hello_timeout_s=0.5)
        with pytest.raises(NoHello) as error:
            connection.open()
        text = str(error.value)
        assert "sketch flashed" in text and "baud" in text and "another program" in text
        assert "received nothing" in text
    finally:
        os.close(master)
        os.close(slave)


def test_wrong_baud_garbage_is_mentioned():
    master, slave = pty.openpty()
    tty.setraw(slave)
    stop = threading.Event()

    def babble():                      # what a board at another baud rate looks like
        while not stop.wait(0.02):
            os.write(master, bytes(range(1, 60)))
    writer = threading.Thread(target=babble)
    writer.start()
    try:
        connection = Link(os.ttyname(slave), hello_timeout_s=0.5)
        with pytest.raises(NoHello, match="wrong baud"):
            connection.open()
    finally:
        stop.set()
        writer.join()
        os.close(master)
        os.close(slave)


def test_missing_port_and_busy_port_are_plain_errors(board, link):
    with pytest.raises(PortNotFound, match="no such port /dev/ttyNOPE7"):
        Link("/dev/ttyNOPE7").open()
    with pytest.raises(PortBusy, match="another program"):
        Link(board.path, hello_timeout_s=0.5).open()


def test_subscribers_get_telemetry_in_order(board, link):
    with link.subscribe_queue(Telemetry) as subscription:
        board.telemetry_rate_hz = 200
        messages = [subscription.get(timeout=2) for _ in range(20)]
    times = [m.time_ms for m in messages]
    assert times == sorted(times) and all(isinstance(m, Telemetry) for m in messages)


def test_silence_is_lost_after_1_5_s_and_frames_bring_it_back(board, link):
    changes = []
    link.add_state_listener(lambda old, new, reason: changes.append(new))
    board.send_heartbeats = False
    assert wait_until(lambda: link.state is LinkState.LOST, timeout_s=3)
    board.send_heartbeats = True
    assert wait_until(lambda: link.state is LinkState.CONNECTED, timeout_s=3)
    assert changes[:2] == [LinkState.LOST, LinkState.CONNECTED]


def test_reboot_in_mid_session_is_noticed(board, link):
    reboots = []
    link.add_reboot_listener(lambda old, new, reason: reboots.append((old.boot_count,
                                                                      new.boot_count)))
    board.reboot()
    assert wait_until(lambda: reboots, timeout_s=3)
    assert reboots[0] == (1, 2)
    assert link.stats.reboots == 1 and link.state is LinkState.CONNECTED


def test_reconnects_when_the_pty_comes_back(tmp_path):
    path = str(tmp_path / "board")
    first = FakeBoard(symlink=path).start()
    connection = Link(path, hello_timeout_s=3.0, reconnect_period_s=0.1)
    second = None
    try:
        connection.open()
        first.stop()
        assert wait_until(lambda: connection.state is LinkState.LOST, timeout_s=3)
        second = FakeBoard(symlink=path, boot_count=1).start()
        assert wait_until(lambda: connection.state is LinkState.CONNECTED, timeout_s=5)
        assert connection.stats.reconnects >= 1
        assert second.received["Heartbeat"] >= 1
    finally:
        connection.close()
        first.stop()
        if second:
            second.stop()
