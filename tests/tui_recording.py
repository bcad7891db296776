"""A deterministic recording for TUI snapshot tests: the cell-level run of paper-4x4 as frames.

Every value derives from the maze and the cell-level simulator (no clocks, no threads), so the
replayed screen is the same on every machine.
"""
from __future__ import annotations

import protocol
from emulator.cellsim import simulate
from emulator.maze import load_maze
from groundstation.link.recording import RecordKind, encode_json_record, encode_record

HEADING_THETA_RAD = (1.5707964, 0.0, -1.5707964, 3.1415927)
CELL_MM = 180.0


def _frame(message, seq: int) -> bytes:
    return protocol.encode(message, seq).strip(b"\x00")


def write_paper_4x4_recording(path) -> None:
    maze = load_maze("paper-4x4")
    result = simulate(maze, "floodfill", record_trail=True)
    records = [encode_json_record(RecordKind.META, 0, {
        "format": "micromouse-gs recording", "version": 1,
        "protocol_version": protocol.PROTOCOL_VERSION, "schema_hash": protocol.SCHEMA_HASH,
        "raw_bytes": False, "port": "synthetic paper-4x4"})]
    seq = 0
    t_ns = 1_000_000_000

    def add(message) -> None:
        nonlocal seq
        records.append(encode_record(RecordKind.RX_FRAME, t_ns, _frame(message, seq)))
        seq = (seq + 1) & 0xFF

    add(protocol.Hello(protocol_version=protocol.PROTOCOL_VERSION,
                       schema_hash=protocol.SCHEMA_HASH, board_kind=1, maze_width=4,
                       maze_height=4, param_count=len(protocol.PARAMS), boot_count=1))
    states = (1, 2, 3)    # SENSE_UPDATE, EXECUTE_TURN, EXECUTE_FORWARD, round robin
    for step, (x, y, heading, phase) in enumerate(result.trail):
        if phase != "search":
            break
        t_ms = 500 * (step + 1)
        t_ns = t_ms * 1_000_000
        walls = maze.cell_walls(x, y) | 0xF0
        add(protocol.Walls(cell_x=x, cell_y=y, walls=walls, flood=0))
        add(protocol.Event(kind=1, phase=1, cell_x=x, cell_y=y, heading=heading, time_ms=t_ms,
                           count=step))
        speed = 120 + 10 * (step % 5)
        add(protocol.Telemetry(
            time_ms=t_ms, state=states[step % 3], phase=1, cell_x=x, cell_y=y, heading=heading,
            flags=0x20, pose_x_mm=(x + 0.5) * CELL_MM, pose_y_mm=(y + 0.5) * CELL_MM,
            pose_theta_rad=HEADING_THETA_RAD[heading], encoder_left=645 * step,
            encoder_right=645 * step + step % 3, speed_left_mm_s=speed, speed_right_mm_s=speed - 4,
            pwm_left=60 + step, pwm_right=58 + step, profile_pwm=60, pd_error=step % 3 - 1,
            ir_raw=(300 + 7 * step, 80 + step, 82 + step, 20 + 3 * step), battery_mv=7900,
            loop_time_us=410))
    t_ns += 1_000_000
    add(protocol.Event(kind=2, phase=1, cell_x=x, cell_y=y, heading=heading,
                       time_ms=t_ns // 1_000_000, duration_ms=t_ns // 1_000_000))
    add(protocol.Telemetry(time_ms=t_ns // 1_000_000, state=5, phase=1, cell_x=x, cell_y=y,
                           heading=heading, pose_x_mm=(x + 0.5) * CELL_MM,
                           pose_y_mm=(y + 0.5) * CELL_MM, battery_mv=7900, loop_time_us=400,
                           ir_raw=(300, 80, 82, 20)))
    with open(path, "wb") as handle:
        handle.write(b"".join(records))
