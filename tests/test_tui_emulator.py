"""The TUI through Textual's pilot against the real emulator (in-process emu:// port)."""
from __future__ import annotations


import pytest

from emulator.maze import load_maze
from groundstation.link import BoardClient, Link
from groundstation.tui import view_for_maze
from groundstation.tui.app import GroundStationApp
from groundstation.tui.source import ClientSource
from tests.tui_sources import wait_for

pytestmark = pytest.mark.timeout(120)


@pytest.fixture
def emulated_client(tmp_path):
    link = Link(f"emu://paper-4x4?seed=3&speed=3&eeprom={tmp_path / 'eeprom.json'}")
    link.open(wait=True)
    client = BoardClient(link)
    try:
        yield client
    finally:
        client.close()
        link.close()




async def test_keys_run_the_emulated_robot_and_the_maze_fills_in(emulated_client):
    maze = load_maze("paper-4x4")
    source = ClientSource(emulated_client, true_maze=maze)
    app = GroundStationApp(source, view_for_maze(maze))
    async with app.run_test(size=(100, 40)) as pilot:
        view = app.view
        await wait_for(pilot, lambda: view.telemetry is not None, 10, "telemetry")
        known_before = sum(1 for b in view.walls if b & 0xF0)
        await pilot.press("e")
        await wait_for(pilot, lambda: view.phase_name() == "SEARCH", 10, "the search to start")
        await wait_for(pilot, lambda: sum(1 for b in view.walls if b & 0xF0) > known_before + 2,
                       30, "walls to be learned")
        await pilot.press("space")      # emergency stop
        await wait_for(pilot, lambda: view.telemetry.flags & 0x08, 5, "the estop flag")
        await wait_for(pilot, lambda: view.telemetry.pwm_left == 0 and view.telemetry.pwm_right == 0,
                       5, "the motors to stop")
        assert "EMERGENCY STOP" in app.sub_title
        await pilot.press("s")
        await wait_for(pilot, lambda: not view.telemetry.flags & 0x08, 5, "stop to clear the estop")
