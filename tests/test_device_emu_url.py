"""The in-process `emu://` pyserial handler and the link faults, seen from a pyserial host."""
from __future__ import annotations

import time

import pytest
import serial

import protocol
from protocol import enum_value

from emulator.device import protocol_emu
from emulator.device.host_probe import HostProbe
from emulator.device.faults import FaultSpecError, parse_faults

pytestmark = pytest.mark.timeout(60)
protocol_emu.register()


@pytest.fixture
def hosts():
    made = []

    def make(url: str) -> HostProbe:
        host = HostProbe(url)
        made.append(host)
        return host
    yield make
    for host in made:
        host.close()
    protocol_emu.shutdown()


def test_hello_and_ping_in_process(hosts):
    host = hosts("emu://paper-4x4?seed=1")
    hello = host.wait_name("HELLO", 10)
    assert hello.maze_width == 4
    host.send(protocol.Ping(77))
    assert host.wait_name("PONG", 10).nonce == 77
    host.wait_name("HEARTBEAT", 5)


def test_drop_all_frames_means_silence(hosts):
    host = hosts("emu://paper-4x4?faults=drop:100")
    host.send(protocol.Ping(1))
    assert host.collect(1.2) == []
    assert host.port.emulator.runner.injector.frames_dropped_out > 0


def test_skip_first_ack_answers_the_retry(hosts):
    host = hosts("emu://?faults=skip-first-ack")
    host.wait_name("HELLO")
    seq = host.send(protocol.ParamGet(0))
    got = host.collect(0.4)
    assert [m for m in got if m.SCHEMA.name == "ACK"] == []
    assert [m.index for m in got if m.SCHEMA.name == "PARAM_VALUE"] == [0]
    host.send(protocol.ParamGet(0), seq=seq)
    ack = host.wait_name("ACK")
    assert (ack.acked_seq, ack.result) == (seq, enum_value("Result", "OK"))


def test_reboot_fault_sends_a_new_hello_with_the_next_boot_count(hosts, tmp_path):
    host = hosts(f"emu://paper-4x4?faults=reboot:0.5&eeprom={tmp_path / 'e.json'}")
    first = host.wait_name("HELLO")
    second = host.wait_name("HELLO", 5)
    assert second.boot_count == first.boot_count + 1
    assert second.reset_cause == 8


def test_corrupted_bytes_cost_only_their_frames(hosts):
    host = hosts("emu://paper-4x4?faults=corrupt:0.01&rate=200")
    got = host.collect(1.5)
    assert host.decoder.frames_dropped > 0
    assert sum(m.SCHEMA.name == "TELEMETRY" for m in got) > 100


def test_silent_window_then_frames_again(hosts):
    host = hosts("emu://paper-4x4?faults=silent:0.6@0.3&rate=50")
    host.collect(0.35)
    quiet = host.collect(0.4)
    assert quiet == []
    assert host.collect(0.6)


def test_unplug_kills_the_handle_and_a_named_board_can_be_reattached(hosts):
    host = hosts("emu://paper-4x4?name=unplug-test")
    hello = host.wait_name("HELLO")
    emulator = protocol_emu.emulator_for("unplug-test")
    emulator.runner.unplug()
    with pytest.raises(serial.SerialException):
        host.port.read(10)
    with pytest.raises(serial.SerialException):
        serial.serial_for_url("emu://paper-4x4?name=unplug-test", timeout=0.05)
    emulator.runner.replug()
    again = hosts("emu://paper-4x4?name=unplug-test")
    assert again.wait_name("HELLO").boot_count == hello.boot_count


def test_bad_urls_are_refused_with_the_reason():
    with pytest.raises(serial.SerialException, match="unknown option 'colour'"):
        serial.serial_for_url("emu://paper-4x4?colour=red")
    with pytest.raises(serial.SerialException, match="unknown fault 'explode'"):
        serial.serial_for_url("emu://paper-4x4?faults=explode")
    with pytest.raises(serial.SerialException, match="no such maze"):
        serial.serial_for_url("emu://no-such-maze")


def test_fault_grammar():
    spec = parse_faults("drop:5, corrupt:0.001,delay:20,skip-first-ack,reboot:30,silent:10@60,"
                        "unplug:20/2,drop-rx:1@5")
    assert (spec.drop_pct, spec.corrupt_rate, spec.delay_ms) == (5, 0.001, 20)
    assert spec.skip_first_ack and spec.reboot_at_s == 30
    assert (spec.silent_from_s, spec.silent_for_s) == (60, 10)
    assert (spec.unplug_every_s, spec.unplug_down_s) == (20, 2)
    assert not spec.active("drop-rx", 4.9) and spec.active("drop-rx", 5.0)
    for bad, message in (("drop:150", "outside"), ("delay", "needs a value"),
                         ("skip-first-ack:3", "no value"), ("reboot:5@3", "not allowed"),
                         ("drop:x", "not a number"), ("drop:1,,", "empty")):
        with pytest.raises(FaultSpecError, match=message):
            parse_faults(bad)


def test_speed_scales_board_time(hosts):
    host = hosts("emu://paper-4x4?speed=4&rate=20")
    host.wait_name("HELLO")
    frames = [m for m in host.collect(1.0) if m.SCHEMA.name == "TELEMETRY"]
    span_ms = frames[-1].time_ms - frames[0].time_ms
    assert 2500 <= span_ms <= 4600          # about 4 board seconds in one wall second
    assert 50 <= len(frames) <= 90          # 20 per board second


def test_delay_fault_holds_every_frame(hosts):
    host = hosts("emu://paper-4x4?faults=delay:300&rate=0")
    host.wait_name("HELLO", 3)
    sent = time.monotonic()
    host.send(protocol.Ping(9))
    assert host.wait_name("PONG", 3).nonce == 9
    assert time.monotonic() - sent >= 0.29


def test_host_side_faults_drop_and_corrupt_what_the_board_receives(hosts):
    deaf = hosts("emu://paper-4x4?faults=drop-rx:100&rate=0")
    deaf.wait_name("HELLO")
    for nonce in range(5):
        deaf.send(protocol.Ping(nonce))
    assert [m for m in deaf.collect(0.6) if m.SCHEMA.name == "PONG"] == []
    assert deaf.port.emulator.runner.injector.frames_dropped_in == 5
    noisy = hosts("emu://paper-4x4?faults=corrupt-rx:0.02&rate=0")
    noisy.wait_name("HELLO")
    for nonce in range(200):
        noisy.send(protocol.Ping(nonce))
    pongs = [m for m in noisy.collect(1.0) if m.SCHEMA.name == "PONG"]
    board = noisy.port.emulator.board
    assert board.rx_frames_bad > 0 and 0 < len(pongs) < 200
    assert all(0 <= p.nonce < 200 for p in pongs)
