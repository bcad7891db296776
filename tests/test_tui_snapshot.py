"""Snapshot tests of the TUI on a replayed, deterministic recording (tests/tui_recording.py).

Regenerate the snapshots after an intended change with `pytest tests/test_tui_snapshot.py
--snapshot-update` and look at the SVGs in tests/__snapshots__/ before committing them.
"""
from __future__ import annotations

import pytest

from emulator.maze import load_maze
from groundstation.link import ReplaySource
from groundstation.tui import view_for_maze
from groundstation.tui.app import GroundStationApp
from groundstation.tui.source import ReplayBoardSource
from tests.tui_recording import write_paper_4x4_recording

pytestmark = pytest.mark.timeout(120)


def replay_app(tmp_path) -> GroundStationApp:
    path = tmp_path / "paper-4x4.rec"
    write_paper_4x4_recording(path)
    maze = load_maze("paper-4x4")
    replay = ReplaySource(path, speed=0)
    return GroundStationApp(ReplayBoardSource(replay, true_maze=maze), view_for_maze(maze))


async def _settle(pilot) -> None:
    app = pilot.app
    replay = app.source.replay
    for _ in range(200):
        if replay.finished.is_set() and app.backlog == 0:
            break
        await pilot.pause(0.05)
    app.drain_inbox()
    await pilot.pause(0.2)
    app.status("replay finished")
    await pilot.pause(0.1)


@pytest.mark.parametrize("size", [(100, 30), (120, 40), (200, 60)], ids=lambda s: f"{s[0]}x{s[1]}")
def test_run_view_after_replay(snap_compare, tmp_path, size):
    """The maze scales with the terminal (follows the robot at 100x30), the labels are whole."""
    assert snap_compare(replay_app(tmp_path), terminal_size=size, run_before=_settle)


def test_plots_after_replay(snap_compare, tmp_path):
    async def plots(pilot):
        await _settle(pilot)
        await pilot.press("2")
        await pilot.pause(0.2)

    assert snap_compare(replay_app(tmp_path), terminal_size=(100, 40), run_before=plots)


def test_flood_toggle_after_replay(snap_compare, tmp_path):
    async def flood(pilot):
        await _settle(pilot)
        await pilot.press("w")
        await pilot.pause(0.2)

    assert snap_compare(replay_app(tmp_path), terminal_size=(100, 40), run_before=flood)


def test_flood_of_a_learned_16x16_maze(snap_compare):
    """The host's flood of a whole 16x16 maze (generated-16x16-1, every wall known), readable at
    120x40: the values, the goal, the robot at the start."""
    import protocol
    from tests.test_tui_live import deliver_learned_map
    from tests.tui_sources import ScriptedSource

    maze = load_maze("generated-16x16-1")
    source = ScriptedSource()
    app = GroundStationApp(source, view_for_maze(maze))

    async def flood(pilot):
        deliver_learned_map(source, maze)
        source.deliver(protocol.Telemetry(time_ms=100, cell_x=0, cell_y=0, heading=0))
        await pilot.pause(0.3)
        await pilot.press("w")
        await pilot.pause(0.2)

    assert snap_compare(app, terminal_size=(120, 40), run_before=flood)
