"""`RunTrace`: one run as time series and learned walls, whatever it came from.

A recording (groundstation/report/from_recording.py) and an experiment's move
(groundstation/report/from_experiment.py) both become a RunTrace; the figures
(groundstation/report/figures.py) and the text summary (groundstation/report/summary.py) only
read RunTraces, so a run from the emulator, from HIL or from a real board is drawn the same way.
Telemetry columns are parallel lists, one row per TELEMETRY frame (or control tick).
"""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class RunTrace:
    source: str  # what the run came from (a recording's path and port, an experiment's move)
    maze_width: int | None = None
    maze_height: int | None = None
    maze_size_source: str = ""  # where the size came from (MAP_CHUNK, PARAM_VALUE, cells seen)
    true_maze: object | None = None  # emulator.maze.Maze, when known (--maze, experiments)
    # telemetry, one row per frame; time_s from the board's clock, 0 at the first row
    time_s: list = field(default_factory=list)
    x_mm: list = field(default_factory=list)  # the robot's own pose estimate (odometry)
    y_mm: list = field(default_factory=list)
    theta_rad: list = field(default_factory=list)
    true_x_mm: list = field(default_factory=list)  # the physics' true pose (experiments only)
    true_y_mm: list = field(default_factory=list)
    ground_speed_mm_s: list = field(default_factory=list)  # the body's true speed (experiments)
    speed_left_mm_s: list = field(default_factory=list)
    speed_right_mm_s: list = field(default_factory=list)
    profile_pwm: list = field(default_factory=list)  # the trapezoid's target speed (PWM)
    pd_error: list = field(default_factory=list)  # counts
    pwm_left: list = field(default_factory=list)
    pwm_right: list = field(default_factory=list)
    ir_raw: list = field(default_factory=list)  # (LEFT, FRONT_LEFT, FRONT_RIGHT, RIGHT) ADC counts
    battery_mv: list = field(default_factory=list)
    state: list = field(default_factory=list)  # RobotState values
    phase: list = field(default_factory=list)  # RunPhase values
    cell: list = field(default_factory=list)  # (x, y)
    # learned walls: the last map byte per cell (walls | known << 4), and the order learned
    walls: dict = field(default_factory=dict)
    wall_updates: int = 0
    # events: (time_s, kind name, cell_x, cell_y, count)
    events: list = field(default_factory=list)
    # the link: frames received, lost (sequence gaps), dropped (undecodable), file damage
    frames_rx: int = 0
    frames_lost: int = 0
    frames_dropped: int = 0
    damaged_bytes: int = 0
    truncated_bytes: int = 0
    reboots: int = 0
    host_duration_s: float | None = None
    notes: list = field(default_factory=list)  # things the reader noticed (one line each)

    @property
    def duration_s(self) -> float:
        return self.time_s[-1] - self.time_s[0] if len(self.time_s) > 1 else 0.0

    def event_times(self, kind: str) -> list[float]:
        return [t for t, name, *_ in self.events if name == kind]

    def has_telemetry(self) -> bool:
        return bool(self.time_s)
