"""The replay's timeline: the state at any position is what playing up to it gives, and the keys
step by event and by cell, back and forth, with the map, the robot and the flood as they were;
the footer shows them instead of the robot's keys (pilot, on the deterministic paper-4x4 recording of tests/tui_recording.py)."""
from __future__ import annotations

import pytest

import protocol
from emulator.maze import load_maze
from groundstation.tui import timeline as timeline_module
from groundstation.tui.replay_app import build_replay_app, replay_view_factory
from groundstation.tui.timeline import RecordingTimeline, decode_recording
from tests.tui_recording import write_paper_4x4_recording
from tests.tui_sources import wait_for

pytestmark = pytest.mark.timeout(60)


@pytest.fixture
def recording(tmp_path):
    path = tmp_path / "paper-4x4.rec"
    write_paper_4x4_recording(path)
    return path


def shown(view) -> tuple:
    """What the Run tab draws from: map, flood, visited cells, the robot, the events."""
    telemetry = view.telemetry
    robot = None if telemetry is None else (telemetry.cell_x, telemetry.cell_y, telemetry.heading)
    return (bytes(view.walls), tuple(view.flood), bytes(view.visited), robot,
            tuple(view.events), tuple(view.params))


def test_a_seek_gives_what_playing_up_to_there_gives(recording, monkeypatch):
    monkeypatch.setattr(timeline_module, "CHECKPOINT_EVERY", 7)     # many checkpoints, crossed
    messages, _, _ = decode_recording(recording)
    factory = replay_view_factory(messages, load_maze("paper-4x4"))
    timeline = RecordingTimeline(messages, factory)
    assert len(timeline) == len(messages) > 20
    for position in (len(timeline), 0, 20, 5, 13, len(timeline) - 1, 8, 14):   # back and forth
        played = factory()
        for _, message in messages[:position]:
            played.apply(message)
        assert shown(timeline.view_at(position)) == shown(played), position
    events = [i + 1 for i, (_, m) in enumerate(messages) if isinstance(m, protocol.Event)]
    assert timeline.event_marks == events
    assert timeline.next_mark(timeline.event_marks, 0) == events[0]
    assert timeline.previous_mark(timeline.event_marks, events[0]) is None


async def test_the_replay_keys_are_in_the_footer_and_step_through_the_run_and_back(recording):
    app = build_replay_app(recording, load_maze("paper-4x4"), speed=1.0, paused=True)
    async with app.run_test(size=(160, 45)) as pilot:
        source, view = app.source, app.view

        def footer_text() -> str:
            return " ".join(key.description for key in app.screen.query("FooterKey"))

        await wait_for(pilot, lambda: "Quit" in footer_text(), 10, "the footer")
        footer = footer_text()
        for label in ("Play/Pause", "◀Event", "Event▶", "◀Cell", "Cell▶", "-5s", "+5s"):
            assert label in footer, footer
        for live_only in ("Explore FF", "ESTOP", "Speed run"):
            assert live_only not in footer, footer
        await pilot.press("e")                              # off in a replay: nothing happens
        await pilot.pause(0.1)
        assert "explore" not in app.sub_title
        app.action_explore(0)                               # as the palette would
        await wait_for(pilot, lambda: "recording" in app.sub_title, 5, "the refusal")
        assert "Source" not in app.sub_title and "a replay cannot drive the robot" in \
            app.sub_title, app.sub_title
        assert source.position == 0 and view.telemetry is None
        for _ in range(4):
            await pilot.press("full_stop")                  # the next event
        await pilot.pause(0.1)
        fourth = source.last_event()
        assert source.position == source.timeline.event_marks[3]
        assert "event 4 of" in app.sub_title and "CELL_ENTERED" in app.sub_title, app.sub_title
        known_at_fourth = sum(1 for b in view.walls if b & 0xF0)
        visited_at_fourth = sum(view.visited)
        await pilot.press("greater_than_sign")              # the next cell
        await pilot.pause(0.1)
        moved = (view.telemetry.cell_x, view.telemetry.cell_y)
        assert moved == (source.timeline.messages[source.position - 1][1].cell_x,
                         source.timeline.messages[source.position - 1][1].cell_y)
        assert sum(1 for b in view.walls if b & 0xF0) >= known_at_fourth
        for _ in range(3):
            await pilot.press("comma")                      # back three events
        await pilot.pause(0.1)
        assert source.position == source.timeline.event_marks[1]
        assert sum(view.visited) < visited_at_fourth      # the map as it was then
        assert sum(1 for b in view.walls if b & 0xF0) < known_at_fourth
        assert source.last_event() != fourth
        await pilot.press("home")
        await pilot.pause(0.1)
        assert source.position == 0 and sum(view.visited) == 0
        await pilot.press("end")
        await pilot.pause(0.1)
        assert source.finished and "GOAL_REACHED" in app.sub_title


async def test_playing_reaches_the_end_and_a_click_on_the_bar_seeks(recording):
    app = build_replay_app(recording, load_maze("paper-4x4"), speed=0)    # as fast as possible
    async with app.run_test(size=(120, 45)) as pilot:
        source = app.source
        await wait_for(pilot, lambda: source.finished, 10, "the end of the recording")
        assert app.view.telemetry.state == 5                # REACHED_GOAL, the last frame
        bar = app.query_one("#timeline")
        await pilot.click("#timeline", offset=(2 + bar.bar_columns() // 2, 2))
        await pilot.pause(0.1)
        middle = source.timeline.position_at_time(source.timeline.duration_s / 2)
        assert source.paused and abs(source.position - middle) <= 6, (source.position, middle)
        assert 0 < sum(app.view.visited) < 16
