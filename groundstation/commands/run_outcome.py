"""What a finished run came to, in words, from the board's EVENTs (for `gs run ... --wait`).

`RunOutcome` is subscribed to EVENT before the run starts and keeps what the board reported:
where the target was reached, the run's totals from RUN_FINISHED (cells moved, turns, floods,
duration), a proven path's length, a failure. `text()` says it in one line.
"""
from __future__ import annotations

import threading

import protocol
from protocol.schema import ENUM_BY_NAME

GOAL_REACHED, START_REACHED, RUN_FINISHED, PATH_PROVEN, RUN_FAILED, ESTOP = (
    ENUM_BY_NAME["EventKind"].value(name) for name in
    ("GOAL_REACHED", "START_REACHED", "RUN_FINISHED", "PATH_PROVEN", "RUN_FAILED", "ESTOP"))


class RunOutcome:
    def __init__(self) -> None:
        self._lock = threading.Lock()
        self.goal_cell: tuple[int, int] | None = None
        self.start_reached = False
        self.finished = None          # the RUN_FINISHED event
        self.proven_cells: int | None = None
        self.failure_code: int | None = None
        self.estop = False
        self._subscription = None

    def follow(self, client) -> "RunOutcome":
        self._subscription = client.subscribe(protocol.Event, self.on_event)
        return self

    def cancel(self) -> None:
        if self._subscription is not None:
            self._subscription.cancel()
            self._subscription = None

    def on_event(self, event) -> None:
        with self._lock:
            if event.kind == GOAL_REACHED:
                self.goal_cell = (event.cell_x, event.cell_y)
            elif event.kind == START_REACHED:
                self.start_reached = True
            elif event.kind == RUN_FINISHED:
                self.finished = event
            elif event.kind == PATH_PROVEN:
                self.proven_cells = event.count
            elif event.kind == RUN_FAILED:
                self.failure_code = event.count
            elif event.kind == ESTOP:
                self.estop = True

    def text(self, result: str) -> str:
        """'OK: reached the goal at (2,2); 12 cells, 4 turns, 3 floods in 9.31 s; ...'"""
        with self._lock:
            parts = []
            if self.goal_cell is not None:
                parts.append(f"reached the goal at ({self.goal_cell[0]},{self.goal_cell[1]})")
            if self.start_reached:
                parts.append("back at the start")
            if self.failure_code is not None:
                parts.append(f"the run failed (reason code {self.failure_code})")
            if self.estop:
                parts.append("emergency stop")
            finished = self.finished
            if finished is not None:
                parts.append(f"{finished.count} cells, {finished.turns} turns, "
                             f"{finished.floods} floods in {finished.duration_ms / 1000:.2f} s")
            if self.proven_cells is not None:
                parts.append(f"shortest path proven: {self.proven_cells} cells")
        return f"{result}: " + ("; ".join(parts) if parts else "the board reported no events")
