"""What the status line says when the board refuses a command: the way out, not the ACK's text.

The ACK's own words ("BAD_STATE (not possible in the current state (e.g. a ...") were cut off at
the header's width and named no key; after an emergency stop the only way on is `s` (stop),
which clears the latch (telemetry flag bit 3, phase ESTOPPED)."""
from __future__ import annotations

ESTOP_LATCHED_FLAG = 8
ESTOPPED_PHASE = "ESTOPPED"


def estop_latched(view) -> bool:
    telemetry = view.telemetry
    return telemetry is not None and (bool(telemetry.flags & ESTOP_LATCHED_FLAG)
                                      or view.phase_name() == ESTOPPED_PHASE)


def refusal_text(label: str, error: Exception, view) -> str:
    """The status line for a command that failed: a refusal in the wrong state says what to press."""
    if getattr(error, "result_name", None) == "BAD_STATE":
        if estop_latched(view):
            return f"{label}: refused, the emergency stop is latched: press s to clear it"
        if label == "speed run":
            return speed_run_refusal(view)
        return (f"{label}: refused in {view.state_name()} / {view.phase_name()}: "
                f"not possible now (s stops the run)")
    return f"{label}: {error}"


def speed_run_refusal(view) -> str:
    """A speed run needs an explored maze and a known path from the robot's cell to the goal:
    from the goal itself there is none (a second speed run after the first)."""
    telemetry = view.telemetry
    if telemetry is not None and (telemetry.cell_x, telemetry.cell_y) in view.goal:
        return "speed run: refused, the robot is in the goal: press r to return to the start first"
    return ("speed run: refused, no explored path from here to the goal: explore first (e or d), "
            "or r to return to the start")
