"""Link state and statistics, pose, encoders, speeds, PWM, battery and loop time."""
from __future__ import annotations

import math

from rich.table import Table
from rich.text import Text
from textual.widget import Widget

from groundstation.tui.model import RobotView

HEADINGS = "NESW"


class TelemetryPanel(Widget):
    DEFAULT_CSS = """
    TelemetryPanel { height: auto; border: round $primary; padding: 0 1; }
    """

    def __init__(self, view: RobotView, link_status=lambda: ("?", {}), **kwargs) -> None:
        super().__init__(**kwargs)
        self.view = view
        self.link_status = link_status
        self.border_title = "Telemetry"

    def get_content_height(self, container, viewport, width) -> int:
        return 10

    def render(self) -> Table:
        table = Table.grid(padding=(0, 1))
        table.add_column(style="grey62", no_wrap=True, min_width=8)
        table.add_column(no_wrap=True, overflow="ellipsis")
        state, stats = self.link_status()
        link = Text(state, "bold green" if state == "CONNECTED" else "bold red")
        table.add_row("link", link)
        if stats:      # on a line of its own, so that the labels keep their width
            line = Text(f"{stats.get('frames', 0)} fr, loss {stats.get('loss_pct', 0.0):.1f}%, "
                        f"crc {stats.get('crc_errors', 0)}", "grey70")
            if stats.get("bytes_per_s") is not None:
                line.append(f", {stats['bytes_per_s']:.0f} B/s", "grey70")
            rtt = stats.get("rtt_ms")
            if rtt is not None:
                line.append(f", rtt {rtt:.1f} ms", "grey70")
            table.add_row("", line)
        m = self.view.telemetry
        if m is None:
            table.add_row("board", "waiting for telemetry")
            return table
        table.add_row("cell", f"({m.cell_x}, {m.cell_y}) facing {HEADINGS[m.heading % 4]}")
        table.add_row("pose", f"x {m.pose_x_mm:6.1f} y {m.pose_y_mm:6.1f} mm "
                              f"θ {math.degrees(m.pose_theta_rad):6.1f}°")
        table.add_row("encoders", f"L {m.encoder_left:>8} R {m.encoder_right:>8} counts")
        table.add_row("speed", f"L {m.speed_left_mm_s:>5} R {m.speed_right_mm_s:>5} mm/s")
        table.add_row("pwm", f"L {m.pwm_left:>4} R {m.pwm_right:>4}")
        table.add_row("profile", f"{m.profile_pwm:>4} pwm, PD error {m.pd_error:>4} counts")
        table.add_row("battery", f"{m.battery_mv / 1000:.2f} V  loop {m.loop_time_us} us  "
                                 f"t {m.time_ms / 1000:.2f} s")
        flags = m.flags
        table.add_row("flags", " ".join(name for bit, name in enumerate(
            ("wall-L", "wall-F", "wall-R", "ESTOP", "HIL", "moving")) if flags & (1 << bit)) or "-")
        return table
