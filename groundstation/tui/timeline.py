"""A recording as a timeline: every message with its time, the places worth stepping to, and what
the TUI showed at any position (no widgets, no I/O after loading).

A position is the number of messages applied, 0..len(timeline). `view_at(position)` builds the
`RobotView` as it was then (map, robot, flood, events, the plots' last seconds) by folding the
messages into a fresh view, starting from the nearest checkpoint: a copy of the view kept every
CHECKPOINT_EVERY messages, made the first time a seek passes it, so a seek back in a long
recording replays at most that many messages. Marks: `event_marks` (just after each EVENT) and
`cell_marks` (just after each telemetry frame that shows the robot in a new cell).

The messages come from the recording through the live link's own receive path (`Receiver`:
decoder, statistics, dispatch), like `ReplaySource`, but all at once.
"""
from __future__ import annotations

import bisect
import copy
from typing import Callable

import protocol
from groundstation.link.receiver import Receiver
from groundstation.link.recording import RecordingReader, RecordKind

CHECKPOINT_EVERY = 2000


def decode_recording(path) -> tuple[list[tuple[float, object]], dict, Receiver]:
    """[(seconds since the first record, message)] from the board, the META and the receiver
    (its stats are the recording's link statistics)."""
    reader = RecordingReader(path)
    meta = reader.check_format()
    records = list(reader)
    use_raw = any(r.kind == RecordKind.RX_BYTES for r in records)
    wanted = RecordKind.RX_BYTES if use_raw else RecordKind.RX_FRAME
    items = [r for r in records if r.kind == wanted]
    start_ns = items[0].t_ns if items else 0
    messages: list[tuple[float, object]] = []
    now = [0.0]
    receiver = Receiver()
    receiver.dispatcher.subscribe("all", lambda message: messages.append((now[0], message)))
    for record in items:
        now[0] = (record.t_ns - start_ns) / 1e9
        receiver.feed(record.data if use_raw else b"\x00" + record.data + b"\x00", record.t_ns)
    return messages, meta, receiver


class RecordingTimeline:
    def __init__(self, messages: list[tuple[float, object]], view_factory: Callable) -> None:
        self.messages = messages
        self.times_s = [t for t, _ in messages]
        self.view_factory = view_factory
        self.event_marks: list[int] = []
        self.cell_marks: list[int] = []
        last_cell = None
        for index, (_, message) in enumerate(messages):
            if isinstance(message, protocol.Event):
                self.event_marks.append(index + 1)
            elif isinstance(message, protocol.Telemetry):
                cell = (message.cell_x, message.cell_y)
                if cell != last_cell:
                    if last_cell is not None:
                        self.cell_marks.append(index + 1)
                    last_cell = cell
        self._checkpoints: dict[int, object] = {0: view_factory()}
        self.meta: dict = {}
        self.stats = None           # the recording's LinkStats, when decoded from a file

    def __len__(self) -> int:
        return len(self.messages)

    @property
    def duration_s(self) -> float:
        return self.times_s[-1] if self.times_s else 0.0

    def time_at(self, position: int) -> float:
        """The recorded time of the last message applied at `position` (0 before any)."""
        return self.times_s[position - 1] if position > 0 else 0.0

    def position_at_time(self, t_s: float) -> int:
        """The position once every message recorded at or before `t_s` is applied."""
        return bisect.bisect_right(self.times_s, t_s)

    def apply(self, view, start: int, end: int) -> None:
        for _, message in self.messages[start:end]:
            view.apply(message)

    def view_at(self, position: int):
        """A new RobotView as it was after `position` messages."""
        position = max(0, min(position, len(self.messages)))
        base = max(p for p in self._checkpoints if p <= position)
        view = copy.deepcopy(self._checkpoints[base])
        while base < position:
            step_end = min(position, (base // CHECKPOINT_EVERY + 1) * CHECKPOINT_EVERY)
            self.apply(view, base, step_end)
            base = step_end
            if base % CHECKPOINT_EVERY == 0 and base not in self._checkpoints:
                self._checkpoints[base] = copy.deepcopy(view)
        return view

    # -- marks ------------------------------------------------------------------------------

    @staticmethod
    def next_mark(marks: list[int], position: int) -> int | None:
        index = bisect.bisect_right(marks, position)
        return marks[index] if index < len(marks) else None

    @staticmethod
    def previous_mark(marks: list[int], position: int) -> int | None:
        index = bisect.bisect_left(marks, position) - 1
        return marks[index] if index >= 0 else None

    def mark_number(self, marks: list[int], position: int) -> int:
        """How many of `marks` lie at or before `position` (1 = the first has been passed)."""
        return bisect.bisect_right(marks, position)

    def message_before(self, position: int):
        return self.messages[position - 1][1] if position > 0 else None
