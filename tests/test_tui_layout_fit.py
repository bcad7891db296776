"""The Run tab's panels fit the terminal (issue 20, layout): at 100x30 the Events panel was off
screen and telemetry values were cut ("θ    0", "cou"). At 100x30, 120x40 and 200x60 the Events
panel lies inside the screen with at least 4 lines, every panel of the right-hand column is on
screen, and each telemetry line, with wide values, is drawn whole (no ellipsis); `gs replay`'s
app at 100x30 (a timeline bar under the tabs) keeps 3 Events lines above the bar. Pilot tests."""
from __future__ import annotations

import math

import pytest
from rich.console import Console

import protocol
from groundstation.tui.app import GroundStationApp
from tests.test_tui_app import four_by_four_view, settle
from tests.tui_sources import ScriptedSource

pytestmark = pytest.mark.timeout(60)

WIDE_TELEMETRY = protocol.Telemetry(
    time_ms=123456, cell_x=15, cell_y=15, heading=3, pose_x_mm=2879.9, pose_y_mm=-1234.5,
    pose_theta_rad=math.radians(-179.9), encoder_left=-1234567, encoder_right=1234567,
    speed_left_mm_s=-1234, speed_right_mm_s=1234, pwm_left=-255, pwm_right=255,
    profile_pwm=-255, pd_error=-999, battery_mv=8400, loop_time_us=1600, flags=0b111)
WHOLE_VALUES = ("-179.9°", "1234567 counts", "-999 counts", "1234 mm/s", "R  255",
                "t 123.46 s", "wall-L wall-F wall-R")


def panel_lines(panel) -> list[str]:
    """The panel's content as drawn at its content width."""
    console = Console(width=panel.content_size.width, record=True, color_system=None)
    console.print(panel.render())
    return console.export_text().splitlines()


async def test_run_tab_panels_fit_the_terminal():
    """One app session, resized from 100x30 to 120x40 and 200x60 (the short layout, then the
    boxed one)."""
    source = ScriptedSource()
    app = GroundStationApp(source, four_by_four_view())
    async with app.run_test(size=(100, 30)) as pilot:
        source.deliver(WIDE_TELEMETRY)
        await settle(pilot, app, lambda: app.view.telemetry is not None)
        for size in ((100, 30), (120, 40), (200, 60)):
            await pilot.resize_terminal(*size)
            await pilot.pause(0.2)
            check_fit(app, size)


def check_fit(app, size) -> None:
    screen = app.screen.region
    assert screen.size == size, (screen, size)
    events = app.query_one("#events")
    assert screen.contains_region(events.region), (size, events.region, screen)
    assert events.content_region.height >= 4, (size, events.content_region)
    for panel_id in ("#state", "#telemetry", "#ir", "#maze"):
        region = app.query_one(panel_id).region
        assert screen.contains_region(region) and region.height > 0, (size, panel_id, region)
        assert not region.overlaps(events.region) or panel_id == "#maze", (size, panel_id, region)
    telemetry = app.query_one("#telemetry")
    lines = panel_lines(telemetry)
    text = "\n".join(lines)
    assert "…" not in text, (size, text)
    for value in WHOLE_VALUES:
        assert value in text, (size, value, text)
    assert len(lines) <= telemetry.content_region.height, (size, lines, telemetry.content_region)


async def test_the_replay_keeps_the_events_above_its_timeline_at_100x30(tmp_path):
    from emulator.maze import load_maze
    from groundstation.tui.replay_app import build_replay_app
    from tests.tui_recording import write_paper_4x4_recording

    path = tmp_path / "paper-4x4.rec"
    write_paper_4x4_recording(path)
    app = build_replay_app(path, load_maze("paper-4x4"), paused=True)
    async with app.run_test(size=(100, 30)) as pilot:
        await pilot.pause(0.3)
        events, timeline = app.query_one("#events"), app.query_one("#timeline")
        assert events.content_region.height >= 3, events.content_region
        assert events.region.bottom <= timeline.region.y, (events.region, timeline.region)
        ir = app.query_one("#ir")
        assert ir.region.bottom <= events.region.y, (ir.region, events.region)
