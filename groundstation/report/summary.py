"""The short text summary of a run: duration, cells, events, goal reached, link loss.

`summarize_trace(trace)` returns a dict (the figures) and `format_summary(summary)` the lines
`gs report` prints and writes to summary.txt.
"""
from __future__ import annotations

from collections import Counter

from protocol.schema import ENUM_BY_NAME
from groundstation.report.trace import RunTrace

PHASES = ENUM_BY_NAME["RunPhase"]


def summarize_trace(trace: RunTrace) -> dict:
    counts = Counter(name for _, name, *_ in trace.events)
    cells_visited = sorted(set(trace.cell))
    goal_times = trace.event_times("GOAL_REACHED")
    finished = trace.event_times("RUN_FINISHED")
    failed = [(t, count) for t, name, _, _, count in trace.events if name == "RUN_FAILED"]
    learned = sum(1 for byte in trace.walls.values() if byte >> 4)
    expected = trace.frames_rx + trace.frames_lost
    return {
        "source": trace.source,
        "duration_s": trace.duration_s,
        "host_duration_s": trace.host_duration_s,
        "telemetry_frames": len(trace.time_s),
        "maze": (f"{trace.maze_width}x{trace.maze_height}" if trace.maze_width else None),
        "maze_size_source": trace.maze_size_source,
        "cells_visited": len(cells_visited),
        "cells_entered": counts.get("CELL_ENTERED", 0),
        "cells_learned": learned,
        "wall_updates": trace.wall_updates,
        "events": dict(sorted(counts.items())),
        "goal_reached": bool(goal_times),
        "time_to_goal_s": goal_times[0] if goal_times else None,
        "run_finished": bool(finished),
        "run_failed_reasons": [count for _, count in failed],
        "collisions": counts.get("COLLISION", 0),
        "final_phase": PHASES.name_of(trace.phase[-1]) if trace.phase else None,
        "battery_mv_first_last": ((trace.battery_mv[0], trace.battery_mv[-1])
                                  if trace.battery_mv else None),
        "frames_rx": trace.frames_rx,
        "frames_lost": trace.frames_lost,
        "loss_pct": 100.0 * trace.frames_lost / expected if expected else 0.0,
        "frames_dropped": trace.frames_dropped,
        "damaged_bytes": trace.damaged_bytes,
        "truncated_bytes": trace.truncated_bytes,
        "reboots": trace.reboots,
        "notes": list(trace.notes),
    }


def format_summary(summary: dict) -> str:
    def seconds(value):
        return "-" if value is None else f"{value:.2f} s"

    events = ", ".join(f"{name} {count}" for name, count in summary["events"].items()) or "none"
    goal = (f"yes, after {seconds(summary['time_to_goal_s'])}" if summary["goal_reached"]
            else "no")
    failed = (f"; run failed (reason {', '.join(map(str, summary['run_failed_reasons']))})"
              if summary["run_failed_reasons"] else "")
    battery = summary["battery_mv_first_last"]
    lines = [
        f"run: {summary['source']}",
        f"duration: {seconds(summary['duration_s'])} board time, {summary['telemetry_frames']} "
        f"telemetry frames (host: {seconds(summary['host_duration_s'])})",
        f"maze: {summary['maze'] or 'unknown'}"
        + (f" ({summary['maze_size_source']})" if summary["maze_size_source"] else ""),
        f"cells: {summary['cells_visited']} visited, {summary['cells_entered']} entered, "
        f"{summary['cells_learned']} learned ({summary['wall_updates']} wall updates)",
        f"goal reached: {goal}; run finished: {'yes' if summary['run_finished'] else 'no'}"
        f"{failed}; final phase {summary['final_phase'] or '-'}",
        f"events: {events}",
        f"collisions: {summary['collisions']}",
        f"battery: {battery[0]} -> {battery[1]} mV" if battery else "battery: -",
        f"link: {summary['frames_rx']} frames received, {summary['frames_lost']} lost "
        f"({summary['loss_pct']:.2f} %), {summary['frames_dropped']} undecodable, "
        f"{summary['reboots']} reboots; file: {summary['damaged_bytes']} damaged bytes, "
        f"{summary['truncated_bytes']} truncated",
    ]
    lines += [f"note: {note}" for note in summary["notes"]]
    return "\n".join(lines) + "\n"
