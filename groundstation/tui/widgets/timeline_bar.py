"""The replay's timeline: where the replay is, the recording's events as ticks, click to seek.

Line 1: play state, time of duration, speed, the event count and the last event. Line 2: the
bar, `┃` for each EVENT, `●` for the position (a click seeks there). It also owns the replay's
clock: a timer on the app's thread that lets the `TimelineSource` fold in what is due.
"""
from __future__ import annotations

from rich.text import Text
from textual.events import Click
from textual.widget import Widget

TICK_HZ = 20


class TimelineBar(Widget):
    DEFAULT_CSS = """
    TimelineBar { height: 4; border: round $primary; padding: 0 1; }
    """

    def __init__(self, source, view, **kwargs) -> None:
        super().__init__(**kwargs)
        self.source = source
        self.view = view
        self.border_title = "Replay"
        self._shown = None

    def on_mount(self) -> None:
        self.source.bind(self.view)
        self.set_interval(1.0 / TICK_HZ, self.tick)

    def tick(self) -> None:
        self.source.advance()
        state = (self.source.position, self.source.paused, self.source.speed, self.size.width)
        if state != self._shown:
            self._shown = state
            self.refresh()

    def bar_columns(self) -> int:
        return max(10, self.content_region.width)

    def render(self) -> Text:
        source = self.source
        timeline = source.timeline
        play = "❚❚ paused" if source.paused else ("■ end" if source.finished else "▶ playing")
        text = Text(no_wrap=True, overflow="ellipsis")
        text.append(f"{play}  ", "bold")
        text.append(source.where())
        text.append(f"  x{source.speed:g}\n" if source.speed else "  fastest\n", "grey70")
        columns = self.bar_columns()
        duration = timeline.duration_s or 1.0
        cells = ["─"] * columns
        for mark in timeline.event_marks:
            cells[min(columns - 1, int(timeline.time_at(mark) / duration * (columns - 1)))] = "┃"
        here = min(columns - 1, int(timeline.time_at(source.position) / duration * (columns - 1)))
        for column, char in enumerate(cells):
            if column == here:
                text.append("●", "bold bright_yellow")
            else:
                text.append(char, "grey50" if char == "─" else "bright_cyan")
        return text

    def on_click(self, event: Click) -> None:
        offset = event.get_content_offset(self)
        if offset is not None and offset.y >= 1:          # the bar's line
            where = self.source.seek_fraction(offset.x / (self.bar_columns() - 1))
            self.app.status(f"replay: {where}")
