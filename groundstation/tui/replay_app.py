"""`gs replay` in the TUI: the ground station's app on a recording, with a timeline.

The same screens as a live board, plus the timeline bar (widgets/timeline_bar.py) above the
footer, and the replay's keys in the footer instead of the ones that drive a robot (which a
recording cannot do: those are off, and the palette's entries say so when chosen).
"""
from __future__ import annotations

from textual.binding import Binding
from textual.widgets import Footer, Log

from groundstation.tui.app import MOVING_ACTIONS, GroundStationApp
from groundstation.tui.widgets.timeline_bar import TimelineBar

# what a replay cannot do: drive the robot, change its telemetry, download its map
LIVE_ONLY_ACTIONS = MOVING_ACTIONS | {"estop", "stop", "telemetry_rate", "download_map"}
REPLAY_KEYS = (
    # (key, action, footer label, shown in the footer)
    ("p", "replay('pause')", "Play/Pause", True),
    ("comma", "replay('event-')", "◀Event", True),
    ("full_stop", "replay('event+')", "Event▶", True),
    ("less_than_sign", "replay('cell-')", "◀Cell", True),
    ("greater_than_sign", "replay('cell+')", "Cell▶", True),
    ("left_curly_bracket", "replay('seek-')", "-5s", True),
    ("right_curly_bracket", "replay('seek+')", "+5s", True),
    ("n", "replay('step')", "Frame▶", False),
    ("b", "replay('back')", "◀Frame", False),
    ("home", "replay('start')", "Start", False),
    ("end", "replay('end')", "End", False),
    ("left_square_bracket", "replay('slower')", "Slower", True),
    ("right_square_bracket", "replay('faster')", "Faster", True),
)


class ReplayApp(GroundStationApp):
    TITLE = "micromouse ground station: replay"
    CSS = GroundStationApp.CSS + """
    Screen > TabbedContent { height: 1fr; }
    """
    BINDINGS = [Binding(key, action, label, show=show) for key, action, label, show in REPLAY_KEYS]

    def on_mount(self) -> None:
        # GroundStationApp.on_mount has run first (Textual calls each class's handler)
        self.mount(TimelineBar(self.source, self.view, id="timeline"), before=self.query_one(Footer))

    def check_action(self, action: str, parameters: tuple) -> bool | None:
        if action in LIVE_ONLY_ACTIONS:
            return False
        return super().check_action(action, parameters)

    def action_replay(self, action: str) -> None:
        before = self.source.position
        super().action_replay(action)
        if self.source.position < before:
            self._rewrite_events()

    def _rewrite_events(self) -> None:
        """After a seek back the events log shows what had happened by then, no later lines."""
        log = self.query_one("#events", Log)
        log.clear()
        self._events_shown = self._logs_shown = 0
        self._seen_versions.pop("events", None)


def replay_view_factory(messages, true_maze=None):
    """Fresh views sized as the recording's board says (its HELLO), the true maze beneath."""
    import protocol
    from groundstation.tui import view_for_maze

    hello = next((m for _, m in messages if isinstance(m, protocol.Hello)), None)
    width = getattr(hello, "maze_width", 16) or 16
    height = getattr(hello, "maze_height", 16) or 16
    return lambda: view_for_maze(true_maze, width, height)


def build_replay_app(path, true_maze=None, speed: float = 1.0, paused: bool = False) -> ReplayApp:
    """The replay app on a recording file (RecordingError when it cannot be read)."""
    from pathlib import Path

    from groundstation.tui import header_title
    from groundstation.tui.timeline import RecordingTimeline, decode_recording
    from groundstation.tui.timeline_source import TimelineSource

    messages, meta, receiver = decode_recording(path)
    factory = replay_view_factory(messages, true_maze)
    timeline = RecordingTimeline(messages, factory)
    timeline.meta, timeline.stats = meta, receiver.stats
    source = TimelineSource(timeline, true_maze, name=Path(path).name, speed=speed,
                            paused=paused)
    app = ReplayApp(source, factory())
    app.title = header_title("gs replay", f"{Path(path).name} (from {meta.get('port', '?')})")
    return app
