"""A recording played on a timeline in the TUI: play, pause, speed, seek, step by event or by cell.

`TimelineSource` is the `BoardSource` of `gs replay` in the TUI. It never runs a thread: the
timeline bar's timer calls `advance()` on the app's thread, which folds the messages that are due
straight into the app's view; a seek forward folds the messages in between, a seek back puts the
view as it was then (`RecordingTimeline.view_at`) in place of the view's contents. Everything
happens on the app's thread, so nothing queued from before a seek can land after it.

Commands that would drive the robot are refused in words ("a recording cannot drive the robot").
"""
from __future__ import annotations

import time

from groundstation.tui.model import event_text
from groundstation.tui.source import BoardSource, CommandRefused
from groundstation.tui.timeline import RecordingTimeline

MAX_SPEED = 64.0
MIN_SPEED = 1 / 64
SEEK_STEP_S = 5.0


def put_view_in_place(view, state) -> None:
    """Make `view` (the object every widget holds) show `state`; every version counter moves on
    so that every widget redraws."""
    for name, value in vars(state).items():
        if name.startswith("version"):
            setattr(view, name, max(getattr(view, name, 0), value) + 1)
        else:
            setattr(view, name, value)


class TimelineSource(BoardSource):
    def __init__(self, timeline: RecordingTimeline, true_maze=None, name: str = "recording",
                 speed: float = 1.0, paused: bool = False) -> None:
        super().__init__()
        self.timeline = timeline
        self.true_maze = true_maze
        self.name = name
        self.speed = speed          # 0 = as fast as possible
        self.paused = paused
        self.position = 0
        self.view = None
        self._anchor_wall = time.monotonic()
        self._anchor_t_s = 0.0
        self._thresholds_key = None
        self._thresholds: tuple = (None,) * 4

    def bind(self, view) -> None:
        """The app's view, which this source fills (the timeline bar binds it on mount)."""
        self.view = view
        put_view_in_place(view, self.timeline.view_at(self.position))

    # -- playing ----------------------------------------------------------------------------

    def _reanchor(self) -> None:
        self._anchor_wall = time.monotonic()
        self._anchor_t_s = self.timeline.time_at(self.position)

    @property
    def finished(self) -> bool:
        return self.position >= len(self.timeline)

    def advance(self, now_s: float | None = None) -> int:
        """Fold in what is due by now (app thread); the number of messages applied."""
        if self.paused or self.view is None or self.finished:
            return 0
        if self.speed == 0:
            target = len(self.timeline)
        else:
            now_s = time.monotonic() if now_s is None else now_s
            due_t = self._anchor_t_s + (now_s - self._anchor_wall) * self.speed
            target = self.timeline.position_at_time(due_t)
        return self._forward_to(target)

    def _forward_to(self, position: int) -> int:
        start = self.position
        if position > start:
            self.timeline.apply(self.view, start, position)
            self.position = position
        return position - start

    def seek(self, position: int) -> None:
        position = max(0, min(position, len(self.timeline)))
        if position >= self.position:
            self._forward_to(position)
        else:
            put_view_in_place(self.view, self.timeline.view_at(position))
            self.position = position
        self._reanchor()

    # -- the replay keys ----------------------------------------------------------------------

    def replay_control(self, action: str) -> str:
        timeline = self.timeline
        if action == "pause":
            if self.finished:
                self.seek(0)              # at the end: play it again from the start
                self.paused = False
            else:
                self.paused = not self.paused
            self._reanchor()
            return "paused" if self.paused else f"playing x{self.speed:g}"
        if action in ("faster", "slower"):
            speed = self.speed or 1.0
            self.speed = min(MAX_SPEED, speed * 2) if action == "faster" else \
                max(MIN_SPEED, speed / 2)
            self._reanchor()
            return f"speed x{self.speed:g}"
        moves = {
            "step": lambda: self.position + 1,
            "back": lambda: self.position - 1,
            "event+": lambda: timeline.next_mark(timeline.event_marks, self.position),
            "event-": lambda: timeline.previous_mark(timeline.event_marks, self.position),
            "cell+": lambda: timeline.next_mark(timeline.cell_marks, self.position),
            "cell-": lambda: timeline.previous_mark(timeline.cell_marks, self.position),
            "start": lambda: 0,
            "end": lambda: len(timeline),
            "seek+": lambda: timeline.position_at_time(timeline.time_at(self.position)
                                                       + SEEK_STEP_S),
            "seek-": lambda: timeline.position_at_time(timeline.time_at(self.position)
                                                       - SEEK_STEP_S),
        }
        if action not in moves:
            raise CommandRefused(f"unknown replay key {action!r}")
        target = moves[action]()
        if target is None:
            kind = "event" if action.startswith("event") else "cell change"
            where = "after" if action.endswith("+") else "before"
            return f"no {kind} {where} {timeline.time_at(self.position):.2f} s"
        self.paused = True                  # a step stops the play where it went
        self.seek(target)
        return self.where()

    def seek_fraction(self, fraction: float) -> str:
        """A click on the timeline bar: that share of the recording's duration."""
        self.paused = True
        t_s = max(0.0, min(1.0, fraction)) * self.timeline.duration_s
        self.seek(self.timeline.position_at_time(t_s))
        return self.where()

    def where(self) -> str:
        """'12.31 s of 45.60 s, event 4 of 20: GOAL_REACHED (1,2)'"""
        timeline = self.timeline
        text = f"{timeline.time_at(self.position):.2f} s of {timeline.duration_s:.2f} s"
        events = timeline.mark_number(timeline.event_marks, self.position)
        text += f", event {events} of {len(timeline.event_marks)}"
        last = self.last_event()
        if last is not None:
            text += f": {' '.join(event_text(last).split())}"
        return text

    def last_event(self):
        marks = self.timeline.event_marks
        number = self.timeline.mark_number(marks, self.position)
        return self.timeline.message_before(marks[number - 1]) if number else None

    # -- what the panels show -------------------------------------------------------------------

    def link_status(self) -> tuple[str, dict]:
        state = "paused" if self.paused else ("end" if self.finished else f"x{self.speed:g}")
        stats = getattr(self.timeline, "stats", None)
        frames = {"frames": self.position}
        if stats is not None:
            snapshot = stats.snapshot()
            frames.update(loss_pct=snapshot.loss_pct, crc_errors=snapshot.crc_errors)
        return (f"REPLAY {self.timeline.time_at(self.position):.1f}/"
                f"{self.timeline.duration_s:.1f} s {state}", frames)

    def ir_thresholds_adc(self) -> tuple:
        """From the parameters the recording holds (as they were at this position)."""
        from groundstation.tui.source import _thresholds_adc
        if self.view is None:
            return (None,) * 4
        key = (id(self.view.params), self.view.version_params)
        if self._thresholds_key != key:
            self._thresholds_key = key
            self._thresholds = _thresholds_adc({p.name: p.value
                                                for p in self.view.params.values()})
        return self._thresholds

    # -- a recording cannot be steered ----------------------------------------------------------

    def _refuse(self, *_args, **_kwargs):
        raise CommandRefused(f"this is a recording ({self.name}): a replay cannot drive the "
                             "robot; `gs connect PORT` does")

    explore = stop = estop = return_to_start = speed_run = reset_maze = _refuse
    set_telemetry_rate = download_map = calibrate = _refuse
    list_params = set_param = save_params = reset_params = _refuse

