"""`gs experiment control --plot DIR`: the experiment's moves as RunTraces and figures.

`trace_from_move(result, maze)` turns a recorded move (emulator/experiments/moves.py) into a
`RunTrace` (the true pose of the physics beside the odometry); `write_experiment_figures`
writes the run figures of groundstation/report/figures.py for the longest straight with the
profile and with the step baseline, the PD error after the disturbance, the maze with every
move's true trajectory, and bar charts of the profile against the step baseline.
"""
from __future__ import annotations

from pathlib import Path

from groundstation.report.figures import (
    FIGURE_DPI, draw_maze, load_pyplot, write_run_figures,
)
from groundstation.report.trace import RunTrace
from emulator.experiments.control import disturbance_response

MODE_STYLE = {"profile": ("tab:blue", "-", "trapezoid profile (paper)"),
              "step": ("tab:red", "--", "step baseline")}


def trace_from_move(result, maze) -> RunTrace:
    move = result.trace
    spec = result.spec
    return RunTrace(
        source=f"{MODE_STYLE[result.mode][2]}, {spec.label} from cell ({spec.x},{spec.y})",
        maze_width=maze.width, maze_height=maze.height, maze_size_source="the experiment's maze",
        true_maze=maze, time_s=list(move.time_s), x_mm=list(move.odometry_x_mm),
        y_mm=list(move.odometry_y_mm), true_x_mm=list(move.true_x_mm),
        true_y_mm=list(move.true_y_mm), ground_speed_mm_s=list(move.ground_speed_mm_s),
        speed_left_mm_s=list(move.speed_left_mm_s), speed_right_mm_s=list(move.speed_right_mm_s),
        profile_pwm=list(move.profile_pwm), pd_error=list(move.pd_error_counts),
        pwm_left=list(move.pwm_left), pwm_right=list(move.pwm_right), ir_raw=list(move.ir_raw),
        battery_mv=list(move.battery_mv))


def _longest_straight(results):
    forwards = [r for r in results if r.spec.kind == "forward"]
    return max(forwards, key=lambda r: r.spec.amount) if forwards else None


def write_experiment_figures(report: dict, maze, out_dir: Path) -> list[Path]:
    plt = load_pyplot()
    out_dir.mkdir(parents=True, exist_ok=True)
    traces = report["traces"]
    written = [_moves_maze_figure(plt, traces["moves"], maze, out_dir / "moves-maze.png")]
    straights = {mode: _longest_straight(rows) for mode, rows in traces["moves"].items()}
    for mode, result in straights.items():
        if result is not None:
            written += write_run_figures(trace_from_move(result, maze), out_dir, prefix=f"{mode}-",
                                         title=trace_from_move(result, maze).source,
                                         kinds=("speed", "pd_error", "ir", "pwm"))
    if all(straights.values()):
        written.append(_speed_comparison(plt, straights, out_dir / "speed-profile-vs-step.png"))
    written.append(_disturbance_figure(report, maze, out_dir))
    written.append(_bars_figure(plt, report, out_dir / "profile-vs-step.png"))
    return written


def _moves_maze_figure(plt, moves: dict, maze, path: Path) -> Path:
    size = min(11.0, 3.0 + 0.55 * max(maze.width, maze.height))
    fig, ax = plt.subplots(figsize=(size + 2.5, size), dpi=FIGURE_DPI)
    draw_maze(ax, maze.width, maze.height, {}, maze)
    for mode, rows in moves.items():
        colour, style, label = MODE_STYLE[mode]
        for i, result in enumerate(rows):
            move = result.trace
            ax.plot(move.true_x_mm, move.true_y_mm, color=colour, linestyle=style, linewidth=1.4,
                    label=label if i == 0 else None, zorder=4)
            ax.plot(move.true_x_mm[-1], move.true_y_mm[-1], marker="x", color=colour,
                    markersize=7, zorder=5)
    ax.set_title(f"The move suite in {maze.name}: true trajectories\n(x = where each move ended)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, frameon=False)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def _speed_comparison(plt, straights: dict, path: Path) -> Path:
    fig, (ax, slip_ax) = plt.subplots(2, 1, figsize=(10, 6.2), dpi=FIGURE_DPI, sharex=True,
                                      gridspec_kw={"height_ratios": (2.2, 1.0)})
    for mode, result in straights.items():
        colour, style, label = MODE_STYLE[mode]
        move = result.trace
        ax.plot(move.time_s, move.ground_speed_mm_s, color=colour, linestyle=style, linewidth=1.5,
                label=f"{label}: body over ground")
        ax.plot(move.time_s, move.wheel_surface_mm_s, color=colour, linestyle=":",
                linewidth=1.2, label=f"{label}: tyre surface (mean of the wheels)")
        slip = [w - g for w, g in zip(move.wheel_surface_mm_s, move.ground_speed_mm_s)]
        slip_ax.plot(move.time_s, slip, color=colour, linestyle=style, linewidth=1.2, label=label)
    spec = next(iter(straights.values())).spec
    ax.set_title(f"{spec.label} from cell ({spec.x},{spec.y}): speed with the profile and with "
                 "the step baseline (true, from the physics)")
    ax.set_ylabel("speed (mm/s)")
    ax.grid(True, color="#e6e6e6", linewidth=0.6)
    ax.legend(loc="upper right", ncol=1, fontsize=8, frameon=False)
    slip_ax.axhline(0.0, color="#888888", linewidth=0.8)
    slip_ax.set_ylabel("slip (mm/s)\ntyre - body")
    slip_ax.set_xlabel("time from the start of the move (s)")
    slip_ax.grid(True, color="#e6e6e6", linewidth=0.6)
    slip_ax.legend(loc="lower right", fontsize=8, frameon=False)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def _disturbance_figure(report: dict, maze, out_dir: Path) -> Path:
    result, reference = report["traces"]["disturbance"]
    pd = report["pd_step_response"]
    move = result.trace
    start = move.disturbed.index(True)
    start_s = move.time_s[start]
    end_s = start_s + pd["disturbance_ms"] / 1000.0
    settle_s = None if pd["settle_time_ms"] is None else start_s + pd["settle_time_ms"] / 1000.0
    trace = trace_from_move(result, maze)
    trace.pd_error = disturbance_response(result, reference)
    trace.source = (f"{result.spec.label}, left wheel short-braked {pd['disturbance_ms']} ms "
                    "half a cell in\n(PD error minus that of the undisturbed move)")
    path = write_run_figures(trace, out_dir, prefix="disturbance-", title=trace.source,
                             disturbance=(start_s, end_s, pd["settle_band_counts"], settle_s),
                             kinds=("pd_error",))
    return path[0]


def _bars_figure(plt, report: dict, path: Path) -> Path:
    profile, step = report["profile"], report["step"]
    panels = (
        ("wheel slip per cell", "mm", profile["slip_mm_per_cell"], step["slip_mm_per_cell"]),
        ("motor energy per cell", "J", profile["motor_energy_j_per_cell"],
         step["motor_energy_j_per_cell"]),
        ("worst position error", "mm", profile["position_error_mm"]["worst"],
         step["position_error_mm"]["worst"]),
        ("worst heading error after turns", "deg", profile["turn_heading_error_deg"]["worst"],
         step["turn_heading_error_deg"]["worst"]),
    )
    fig, axes = plt.subplots(1, len(panels), figsize=(12, 3.8), dpi=FIGURE_DPI)
    for ax, (title, unit, ours, baseline) in zip(axes, panels):
        values = [ours or 0.0, baseline or 0.0]
        bars = ax.bar(["profile", "step"], values, color=[MODE_STYLE["profile"][0],
                                                          MODE_STYLE["step"][0]])
        for bar, value in zip(bars, values):
            ax.annotate(f"{value:.2f}", (bar.get_x() + bar.get_width() / 2, value),
                        ha="center", va="bottom", fontsize=9)
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(unit)
        ax.set_ylim(0, max(values) * 1.2 if max(values) > 0 else 1.0)
        ax.grid(True, axis="y", color="#e6e6e6", linewidth=0.6)
    runs = f"{report['runs']} run" + ("s" if report["runs"] != 1 else "")
    fig.suptitle(f"Trapezoid profile against the step baseline ({report['maze']}, {runs}, "
                 "same moves)")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path
