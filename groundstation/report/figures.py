"""PNG figures of one run (a `RunTrace`), drawn with matplotlib's Agg backend.

`write_run_figures(trace, out_dir, prefix)` writes, when the trace has the data for them:
`maze.png` (the maze as learned, the true walls when known, the trajectory), `speed.png` (wheel
speeds against the profile's target), `pd_error.png`, `ir.png` and `pwm.png`; it returns the
paths written. matplotlib is an optional extra (`pip install 'micromouse-gs[plot]'`):
`load_pyplot()` imports it lazily and raises `PlotUnavailable` with a one-line message.
"""
from __future__ import annotations

from pathlib import Path

from groundstation.report.trace import RunTrace

CELL_MM = 180.0
WALL_SIDES = ((1, "N"), (2, "E"), (4, "S"), (8, "W"))
IR_NAMES = ("LEFT", "FRONT_LEFT", "FRONT_RIGHT", "RIGHT")
FIGURE_DPI = 100
TIME_LABEL = "time (s, board clock)"
EVENT_MARKS = {"GOAL_REACHED": ("goal reached", "tab:green"),
               "START_REACHED": ("start reached", "tab:purple"),
               "COLLISION": ("collision", "tab:red")}


class PlotUnavailable(RuntimeError):
    """matplotlib is missing."""


def load_pyplot():
    try:
        import matplotlib
    except ImportError:
        raise PlotUnavailable("plots need matplotlib, which is not installed: "
                              "pip install 'micromouse-gs[plot]'") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


# -- the maze --------------------------------------------------------------------------------------
def _segment(x: int, y: int, side: int):
    x0, y0, x1, y1 = x * CELL_MM, y * CELL_MM, (x + 1) * CELL_MM, (y + 1) * CELL_MM
    return {1: ((x0, x1), (y1, y1)), 2: ((x1, x1), (y0, y1)), 4: ((x0, x1), (y0, y0)),
            8: ((x0, x0), (y0, y1))}[side]


def draw_maze(ax, width: int, height: int, learned: dict, true_maze=None) -> None:
    """Posts, the true walls (light, when known), the learned cells (shaded) and walls (dark)."""
    for (x, y), byte in learned.items():
        if 0 <= x < width and 0 <= y < height and byte >> 4:
            ax.add_patch(_rectangle(x, y, facecolor="#dbe9f6", edgecolor="none", zorder=0))
    if true_maze is not None:
        first = True
        for y in range(true_maze.height):
            for x in range(true_maze.width):
                walls = true_maze.cell_walls(x, y)
                for bit, _ in WALL_SIDES:
                    if walls & bit:
                        xs, ys = _segment(x, y, bit)
                        ax.plot(xs, ys, color="#b0b0b0", linewidth=3, solid_capstyle="butt",
                                zorder=1, label="true walls" if first else None)
                        first = False
    first = True
    for (x, y), byte in learned.items():
        walls, known = byte & 0x0F, byte >> 4
        for bit, _ in WALL_SIDES:
            if walls & bit and known & bit:
                xs, ys = _segment(x, y, bit)
                ax.plot(xs, ys, color="#1f2a44", linewidth=2.5, solid_capstyle="butt", zorder=2,
                        label="walls as learned" if first else None)
                first = False
    posts_x = [i * CELL_MM for i in range(width + 1) for _ in range(height + 1)]
    posts_y = [j * CELL_MM for _ in range(width + 1) for j in range(height + 1)]
    ax.scatter(posts_x, posts_y, s=6, color="#555555", zorder=3)
    ax.set_xlim(-CELL_MM * 0.1, width * CELL_MM + CELL_MM * 0.1)
    ax.set_ylim(-CELL_MM * 0.1, height * CELL_MM + CELL_MM * 0.1)
    ax.set_aspect("equal")
    ax.set_xticks([i * CELL_MM for i in range(width + 1)])
    ax.set_yticks([j * CELL_MM for j in range(height + 1)])
    if width > 8:
        ax.tick_params(axis="x", labelrotation=90)
    ax.set_xlabel("x (mm, east)")
    ax.set_ylabel("y (mm, north)")
    ax.grid(True, color="#eeeeee", linewidth=0.5, zorder=-1)


def _rectangle(x, y, **style):
    from matplotlib.patches import Rectangle
    return Rectangle((x * CELL_MM, y * CELL_MM), CELL_MM, CELL_MM, **style)


def maze_figure(plt, trace: RunTrace, title: str):
    width = trace.maze_width or (trace.true_maze.width if trace.true_maze else 1)
    height = trace.maze_height or (trace.true_maze.height if trace.true_maze else 1)
    size = min(11.0, 3.0 + 0.55 * max(width, height))
    fig, ax = plt.subplots(figsize=(size + 1.5, size), dpi=FIGURE_DPI)
    draw_maze(ax, width, height, trace.walls, trace.true_maze)
    if trace.x_mm:
        ax.plot(trace.x_mm, trace.y_mm, color="tab:orange", linewidth=1.6, zorder=4,
                label="trajectory (odometry)")
    if trace.true_x_mm:
        ax.plot(trace.true_x_mm, trace.true_y_mm, color="tab:red", linewidth=1.0,
                linestyle="--", zorder=5, label="trajectory (true pose)")
    xs = trace.true_x_mm or trace.x_mm
    ys = trace.true_y_mm or trace.y_mm
    if xs:
        ax.plot(xs[0], ys[0], marker="o", markerfacecolor="none", markeredgecolor="tab:green",
                markeredgewidth=2.0, markersize=14, linestyle="none", zorder=6, label="start")
        ax.plot(xs[-1], ys[-1], marker="s", color="tab:red", markersize=6, linestyle="none",
                zorder=7, label="end")
    learned = sum(1 for byte in trace.walls.values() if byte >> 4)
    ax.set_title(f"{title}\nmaze {width}x{height} ({trace.maze_size_source or 'given'}), "
                 f"{learned} cells learned")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, frameon=False)
    fig.tight_layout()
    return fig


# -- time series -----------------------------------------------------------------------------------
def _time_axes(plt, title: str, ylabel: str, height_in: float = 4.2):
    fig, ax = plt.subplots(figsize=(10, height_in), dpi=FIGURE_DPI)
    ax.set_title(title)
    ax.set_xlabel(TIME_LABEL)
    ax.set_ylabel(ylabel)
    ax.grid(True, color="#e6e6e6", linewidth=0.6)
    return fig, ax


STATE_SHADES = ((2, "turning (EXECUTE_TURN)", "#ececec"), (4, "aligning (ALIGN_FRONT)", "#fdf1d6"))


def _shade_states(ax, trace: RunTrace) -> None:
    """Light bands where the robot turned or aligned (the PD error is then the rotation PD's)."""
    times, states = trace.time_s, trace.state
    for value, label, colour in STATE_SHADES:
        first = True
        i = 0
        while i < len(states):
            if states[i] != value:
                i += 1
                continue
            j = i
            while j + 1 < len(states) and states[j + 1] == value:
                j += 1
            end = times[j + 1] if j + 1 < len(times) else times[j]
            ax.axvspan(times[i], end, color=colour, zorder=-2, label=label if first else None)
            first = False
            i = j + 1


def _mark_events(ax, trace: RunTrace) -> None:
    for kind, (label, colour) in EVENT_MARKS.items():
        for i, t in enumerate(trace.event_times(kind)):
            ax.axvline(t, color=colour, linewidth=1.0, linestyle=":",
                       label=label if i == 0 else None)


def _finish(fig, ax, path: Path, extra_handles=()) -> Path:
    handles, labels = ax.get_legend_handles_labels()
    for handle in extra_handles:
        handles.append(handle)
        labels.append(handle.get_label())
    if handles:
        ax.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.16),
                  ncol=min(4, len(handles)), fontsize=9, frameon=False)
    fig.tight_layout()
    fig.savefig(path)
    return path


def _align_zeros(ax, twin, twin_top: float) -> None:
    """Scale the twin axis so that its zero sits at the height of the main axis' zero."""
    low, high = ax.get_ylim()
    high = max(high, 1e-9)
    if low < 0:
        twin.set_ylim(twin_top * low / high, twin_top)
    else:
        ax.set_ylim(0, high)
        twin.set_ylim(0, twin_top)


def speed_figure(plt, trace: RunTrace, title: str, path: Path) -> Path:
    fig, ax = _time_axes(plt, title, "wheel speed (mm/s)")
    t = trace.time_s
    ax.plot(t, trace.speed_left_mm_s, color="tab:blue", linewidth=0.9, alpha=0.8,
            label="left wheel (encoder)")
    ax.plot(t, trace.speed_right_mm_s, color="tab:cyan", linewidth=0.9, alpha=0.8,
            label="right wheel (encoder)")
    if trace.ground_speed_mm_s:
        ax.plot(t, trace.ground_speed_mm_s, color="black", linewidth=1.2,
                label="body over ground (true)")
    _shade_states(ax, trace)
    _mark_events(ax, trace)
    target = ax.twinx()
    (line,) = target.plot(t, trace.profile_pwm, color="tab:orange", linewidth=1.5,
                          linestyle="--", label="profile target (PWM, right axis)")
    target.set_ylabel("profile target speed (PWM)")
    _align_zeros(ax, target, max(10.0, max(trace.profile_pwm, default=0.0)) * 1.1)
    result = _finish(fig, ax, path, (line,))
    plt.close(fig)
    return result


def pd_error_figure(plt, trace: RunTrace, title: str, path: Path, disturbance=None) -> Path:
    fig, ax = _time_axes(plt, title, "PD error (encoder counts)")
    ax.axhline(0.0, color="#888888", linewidth=0.8)
    ax.plot(trace.time_s, trace.pd_error, color="tab:purple", linewidth=1.1, label="PD error",
            drawstyle="steps-post")
    if disturbance is not None:
        start_s, end_s, band, settle_s = disturbance
        ax.axvspan(start_s, end_s, color="tab:red", alpha=0.2, label="disturbance")
        ax.axhspan(-band, band, color="tab:green", alpha=0.12, label=f"5 % band (+-{band:.1f})")
        if settle_s is not None:
            ax.axvline(settle_s, color="tab:green", linewidth=1.2,
                       label=f"settled ({(settle_s - start_s) * 1000:.0f} ms)")
        ax.set_xlim(max(trace.time_s[0], start_s - 0.15),
                    min(trace.time_s[-1], (settle_s or start_s + 1.0) + 0.4))
    _shade_states(ax, trace)
    _mark_events(ax, trace)
    result = _finish(fig, ax, path)
    plt.close(fig)
    return result


def ir_figure(plt, trace: RunTrace, title: str, path: Path) -> Path:
    fig, ax = _time_axes(plt, title, "IR reading (ADC counts, emitter on - off)")
    colours = ("tab:blue", "tab:orange", "tab:green", "tab:red")
    for sensor, (name, colour) in enumerate(zip(IR_NAMES, colours)):
        ax.plot(trace.time_s, [row[sensor] for row in trace.ir_raw], color=colour,
                linewidth=0.9, label=f"{sensor} {name}")
    _mark_events(ax, trace)
    ax.set_ylim(bottom=0)
    result = _finish(fig, ax, path)
    plt.close(fig)
    return result


def pwm_figure(plt, trace: RunTrace, title: str, path: Path) -> Path:
    fig, ax = _time_axes(plt, title, "PWM (-255..255)")
    ax.plot(trace.time_s, trace.pwm_left, color="tab:blue", linewidth=0.9, label="left motor",
            drawstyle="steps-post")
    ax.plot(trace.time_s, trace.pwm_right, color="tab:cyan", linewidth=0.9, label="right motor",
            drawstyle="steps-post")
    ax.plot(trace.time_s, trace.profile_pwm, color="tab:orange", linewidth=1.4, linestyle="--",
            label="profile target")
    _shade_states(ax, trace)
    _mark_events(ax, trace)
    result = _finish(fig, ax, path)
    plt.close(fig)
    return result


FIGURE_KINDS = ("maze", "speed", "pd_error", "ir", "pwm")


def write_run_figures(trace: RunTrace, out_dir: str | Path, prefix: str = "",
                      title: str | None = None, disturbance=None,
                      kinds=FIGURE_KINDS) -> list[Path]:
    """The figures of `kinds` the trace has data for, as `<out_dir>/<prefix><kind>.png`."""
    plt = load_pyplot()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    title = title or trace.source
    written = []
    if "maze" in kinds and (trace.maze_width or trace.true_maze is not None):
        fig = maze_figure(plt, trace, f"Maze and trajectory: {title}")
        path = out_dir / f"{prefix}maze.png"
        fig.savefig(path)
        plt.close(fig)
        written.append(path)
    if not trace.has_telemetry():
        return written
    drawers = {
        "speed": lambda path: speed_figure(plt, trace, f"Speed against the profile: {title}", path),
        "pd_error": lambda path: pd_error_figure(plt, trace, f"PD error: {title}", path,
                                                 disturbance),
        "ir": lambda path: ir_figure(plt, trace, f"IR sensors: {title}", path),
        "pwm": lambda path: pwm_figure(plt, trace, f"Motor PWM: {title}", path),
    }
    for kind in kinds:
        if kind in drawers:
            written.append(drawers[kind](out_dir / f"{prefix}{kind}.png"))
    return written
