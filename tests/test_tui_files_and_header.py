"""The TUI says where it writes (calibration files by full path) and what it shows (the header:
the port, REC while recording); `gs connect emu://MAZE` knows MAZE's true walls without --maze."""
from __future__ import annotations

import pytest

from emulator.maze import load_maze
from groundstation.commands.connect import load_true_maze
from groundstation.tui import header_title, view_for_maze
from groundstation.tui.app import GroundStationApp
from tests.tui_sources import ScriptedSource, wait_for

pytestmark = pytest.mark.timeout(60)


async def test_the_header_marks_a_recording_and_calibration_files_have_full_paths(tmp_path,
                                                                               monkeypatch):
    monkeypatch.chdir(tmp_path)
    app = GroundStationApp(ScriptedSource(), view_for_maze(load_maze("paper-4x4")))
    app.title = header_title(app.TITLE, "emu://paper-4x4", "/tmp/run.rec")
    async with app.run_test(size=(160, 60)) as pilot:
        await pilot.pause(0.1)
        shown = str(app.screen.query_one("HeaderTitle").render())
        assert shown.startswith("● REC run.rec · emu://paper-4x4"), shown
        assert "REC" not in header_title("gs", "/dev/ttyUSB0", None)
        await pilot.press("4")
        status = app.query_one("#cal-status")
        app.query_one("#cal-file").value = "bench-session.json"
        app.query_one("#calibration-pane").save_file()
        await wait_for(pilot, lambda: "saved" in str(status.render()), 5, "the save")
        assert str(status.render()) == f"calibration saved to {tmp_path / 'bench-session.json'}"
        assert (tmp_path / "bench-session.json").is_file()
        app.query_one("#calibration-pane").export_csv()
        await wait_for(pilot, lambda: "exported" in str(status.render()), 5, "the export")
        assert str(status.render()) == f"table exported to {tmp_path / 'bench-session.csv'}"


def test_an_emu_port_brings_its_true_maze():
    assert load_true_maze(None, "emu://paper-4x4?seed=3") == load_maze("paper-4x4")
    assert load_true_maze(None, "emu://corpus-07") == load_maze("corpus-07")
    assert load_true_maze("paper-4x4", "/dev/ttyUSB0") == load_maze("paper-4x4")
    assert load_true_maze(None, "/dev/ttyUSB0") is None
