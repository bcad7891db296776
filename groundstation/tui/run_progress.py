"""The run as the status line tells it: phase, elapsed time, cells moved, and how it ended.

Folded from the board's EVENTs (no I/O, no widgets): a PHASE_CHANGED into a run phase starts a
run (or continues it: SEARCH -> EXPLORE -> RETURN is one exploration), CELL_ENTERED counts its
moves, RUN_FINISHED / RUN_FAILED / ESTOP end it with their outcome. Before this (issue 20,
defect 4) the status line kept the command's ACK ("running (1 ms)") forever.
"""
from __future__ import annotations

from dataclasses import dataclass

from protocol.schema import ENUM_BY_NAME

EVENT = ENUM_BY_NAME["EventKind"]
PHASE = ENUM_BY_NAME["RunPhase"]
RUN_PHASES = frozenset({"SEARCH", "EXPLORE", "RETURN", "SPEED_RUN"})
RUN_NAMES = {"SEARCH": "exploration", "EXPLORE": "exploration", "RETURN": "return",
             "SPEED_RUN": "speed run"}      # a run is named by the phase it started in
# RUN_FAILED's count (emulator/controller/navigator.py FAIL_*, arduino/micromouse/navigator.h)
FAIL_REASONS = {1: "the target is unreachable", 2: "DFS saw every cell without the target",
                3: "no known way home", 4: "stuck (no encoder progress)",
                5: "lost (a sensed wall blocks the planned move)"}


@dataclass
class RunProgress:
    running: bool = False
    name: str = ""
    phase: str = "NONE"
    started_ms: int = 0
    cells: int = 0
    ended_ms: int | None = None
    outcome: str = ""          # "RUN_FINISHED, ...", "RUN_FAILED, ...", "EMERGENCY STOP", ...

    def apply(self, event) -> None:
        kind = EVENT.name_of(event.kind)
        if kind == "PHASE_CHANGED":
            phase = PHASE.name_of(event.phase)
            if phase in RUN_PHASES and not self.running:
                self.running, self.started_ms, self.cells = True, event.time_ms, 0
                self.name = RUN_NAMES[phase]
                self.ended_ms, self.outcome = None, ""
            if phase in RUN_PHASES or self.running:
                self.phase = phase
            if phase == "NONE" and self.running:       # a stop
                self._end(event.time_ms, "stopped (s)")
        elif kind == "CELL_ENTERED" and self.running:
            self.cells = event.count
        elif kind == "RUN_FINISHED":
            self._end(event.time_ms, f"RUN_FINISHED, {event.count} cells, {event.turns} turns "
                                     f"in {event.duration_ms / 1000:.1f} s")
        elif kind == "RUN_FAILED":
            reason = FAIL_REASONS.get(event.count, f"reason {event.count}")
            self._end(event.time_ms, f"RUN_FAILED, {reason}")
        elif kind == "ESTOP":
            self._end(event.time_ms, "EMERGENCY STOP")

    def _end(self, time_ms: int, outcome: str) -> None:
        if self.running or not self.outcome:
            self.running, self.ended_ms, self.outcome = False, time_ms, outcome

    def elapsed_s(self, now_ms: int | None) -> float:
        end = self.ended_ms if self.ended_ms is not None else now_ms
        if end is None:
            return 0.0
        return max(0, end - self.started_ms) / 1000.0

    def text(self, now_ms: int | None, known_cells: int, total_cells: int) -> str:
        known = f"known {known_cells}/{total_cells} cells"
        if self.running:
            return (f"{self.name} running, phase {self.phase}, {self.elapsed_s(now_ms):.1f} s, "
                    f"{self.cells} cells moved, {known}")
        if self.outcome and self.name:
            return f"{self.name} ended in {self.phase}: {self.outcome}; {known}"
        if self.outcome:
            return f"{self.outcome}; {known}"
        return f"idle, {known}"
