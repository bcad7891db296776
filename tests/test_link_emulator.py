"""The link and client against the real emulator (emulator/device): over a pty and in process
(emu://): handshake, parameters with read-back, retries under the emulator's faults executed
exactly once, a reboot noticed, a reconnection after the pty goes away and comes back."""
from __future__ import annotations

import pytest

from emulator.device.pty_port import PtyPort
from emulator.device.server import Emulator, EmulatorOptions
from groundstation.link import BoardClient, BoardRefused, Link, LinkState
from link_helpers import wait_until
from protocol import enum_value

pytestmark = pytest.mark.timeout(90)


def spy_on_commands(board) -> list[str]:
    """Count every COMMAND the board really executes (its handler is wrapped, still called)."""
    executed = []
    handler = board._on_command

    def counting(packet, message):
        executed.append(message.command)
        return handler(packet, message)
    board._on_command = counting
    return executed


@pytest.fixture
def emulator(request, tmp_path):
    faults = getattr(request, "param", "")
    port = PtyPort(link_path=tmp_path / "board")
    emu = Emulator(EmulatorOptions(maze="paper-4x4", seed=1, faults=faults), port)
    try:
        emu.start()
        yield emu
    finally:
        emu.stop()


@pytest.fixture
def connected(emulator, tmp_path):
    link = Link(str(tmp_path / "board"), hello_timeout_s=5.0, reconnect_period_s=0.1)
    try:
        link.open()
        client = BoardClient(link)
        yield link, client
    finally:
        link.close()


def test_handshake_over_the_pty(emulator, connected):
    link, _ = connected
    assert link.state is LinkState.CONNECTED
    assert link.hello.board_kind == enum_value("BoardKind", "EMULATOR")
    assert link.hello.boot_count == emulator.board.boot_count


def test_param_set_with_read_back(emulator, connected):
    _, client = connected
    assert client.params.set("kp_straight", 1.5) == 1.5
    assert emulator.board.params["kp_straight"] == 1.5
    assert client.params.get("kp_straight") == 1.5
    client.params.reset()
    assert emulator.board.params["kp_straight"] == 0.5


@pytest.mark.parametrize("emulator", ["skip-first-ack", "drop-rx:30,drop:30"], indirect=True)
def test_commands_under_faults_run_exactly_once(emulator, connected):
    link, client = connected
    client.timeout_s = 0.1
    client.retries = 8
    executed = spy_on_commands(emulator.board)
    for _ in range(8):
        client.reset_maze()
    run = client.explore("floodfill")
    assert executed.count(enum_value("Command", "RESET_MAZE")) == 8
    assert executed.count(enum_value("Command", "START_EXPLORE")) == 1
    assert link.stats.retries > 0
    client.stop()
    with pytest.raises(BoardRefused, match="FAILED"):
        run.wait(5)


def test_reboot_is_noticed(emulator, connected):
    link, _ = connected
    reboots = []
    link.add_reboot_listener(lambda old, new, reason: reboots.append(reason))
    before = link.hello.boot_count
    emulator.runner.reboot()
    assert wait_until(lambda: reboots, timeout_s=5)
    assert link.hello.boot_count == before + 1
    assert link.state is LinkState.CONNECTED


def test_reconnects_after_the_pty_goes_away_and_comes_back(emulator, connected):
    link, client = connected
    states = []
    link.add_state_listener(lambda old, new, reason: states.append(new))
    emulator.runner.unplug()
    assert wait_until(lambda: link.state is LinkState.LOST, timeout_s=5)
    emulator.runner.replug()
    assert wait_until(lambda: link.state is LinkState.CONNECTED, timeout_s=10)
    assert link.stats.reconnects >= 1
    assert client.ping() < 0.5
    assert LinkState.WAITING_HELLO in states


def test_in_process_emulator_url():
    link = Link("emu://paper-4x4?seed=2&faults=skip-first-ack", hello_timeout_s=5.0)
    try:
        link.open()
        client = BoardClient(link, timeout_s=0.2)
        assert link.hello.board_kind == enum_value("BoardKind", "EMULATOR")
        assert client.params.set("profile_max_pwm", 100) == 100
        samples = client.calibrate(5)
        assert [s.sample_index for s in samples] == list(range(5))
        width, height, walls = client.download_map_sized("WALLS")
        assert (width, height) == (4, 4) and len(walls) == 16
    finally:
        link.close()
