"""The paper's experiment (its Tables 2 and 3) with full physics on `paper-4x4`.

From the start (0, 0) the robot runs to each of five targets with flood fill and with DFS
backtracking, the paper's way (no exploration beyond the target: explore_until_proven = 0), then
returns to the start. The figures are simulated seconds of the emulated robot; the paper's
figures are printed beside them.
"""
from __future__ import annotations

from emulator.device.maze_run import make_robot, run_exploration
from emulator.params import ParamStore

MAZE = "paper-4x4"
START = (0, 0)
TARGETS = ((0, 3), (3, 0), (1, 2), (2, 0), (3, 3))
PAPER_FLOODFILL_TO_TARGET_S = (20.10, 12.24, 21.23, 10.21, 14.38)        # Table 2
PAPER_DFS_TO_TARGET_S = (29.0, 43.84, 25.45, 50.11, 19.60)               # Table 3
PAPER_DFS_BACK_S = (17.0, 10.0, 18.20, 7.22, 12.42)                      # Table 3


def run_paper_experiment(seed: int = 0, maze=None, max_sim_s: float = 600.0,
                         overrides: dict[str, float] | None = None) -> list[dict]:
    """One row per (algorithm, target): ours beside the paper's. `overrides`: board parameters
    by name for every run (checked by ParamStore: ValueError on a refused value)."""
    if maze is None:
        from emulator.maze import load_maze
        maze = load_maze(MAZE)
    rows = []
    for algorithm in ("floodfill", "dfs"):
        for number, target in enumerate(TARGETS):
            robot = make_robot(maze, seed=seed, explore_until_proven=False,
                               params=ParamStore(overrides))
            report = run_exploration(robot, algorithm, target, max_sim_s=max_sim_s)
            paper_to = (PAPER_FLOODFILL_TO_TARGET_S if algorithm == "floodfill"
                        else PAPER_DFS_TO_TARGET_S)[number]
            rows.append({
                "algorithm": algorithm, "number": number + 1, "start": list(START),
                "target": list(target),
                "time_to_target_s": _round(report.time_to_goal_s),
                "time_back_s": _round(report.time_back_s),
                "reached_target": report.reached_goal, "returned": report.returned,
                "collisions": len(report.collisions), "success": report.success,
                "cells_moved": report.cells_moved,
                "paper_time_to_target_s": paper_to,
                "paper_time_back_s": PAPER_DFS_BACK_S[number] if algorithm == "dfs" else None,
                "paper_success": True, "seed": seed,
            })
    return rows


def _round(value):
    return None if value is None else round(value, 2)


def _seconds(value) -> str:
    return "-" if value is None else f"{value:.2f}"


def format_tables(rows: list[dict]) -> str:
    lines = []
    titles = {"floodfill": "Table 2. Flood fill: start (0,0) to each target (full physics)",
              "dfs": "Table 3. DFS backtracking: start (0,0) to each target and back"}
    for algorithm in ("floodfill", "dfs"):
        lines.append(titles[algorithm])
        lines.append(f"{'No':>2}  {'Start':>5}  {'Target':>6}  {'to target s':>11}  "
                     f"{'paper':>6}  {'back s':>7}  {'paper':>6}  {'success':>7}  {'paper':>7}")
        for row in (r for r in rows if r["algorithm"] == algorithm):
            success = "yes" if row["success"] else "NO"
            problems = [text for text, bad in (("target not reached", not row["reached_target"]),
                                               ("no return", not row["returned"]),
                                               (f"{row['collisions']} collisions",
                                                row["collisions"] > 0)) if bad]
            detail = f"  ({', '.join(problems)})" if problems else ""
            lines.append(
                f"{row['number']:>2}  {'%d,%d' % tuple(row['start']):>5}  "
                f"{'%d,%d' % tuple(row['target']):>6}  {_seconds(row['time_to_target_s']):>11}  "
                f"{row['paper_time_to_target_s']:>6.2f}  {_seconds(row['time_back_s']):>7}  "
                f"{_seconds(row['paper_time_back_s']):>6}  {success:>7}  {'yes':>7}{detail}")
        ours = [r["time_to_target_s"] for r in rows if r["algorithm"] == algorithm
                and r["time_to_target_s"] is not None]
        paper = [r["paper_time_to_target_s"] for r in rows if r["algorithm"] == algorithm]
        if ours:
            lines.append(f"    mean to target: {sum(ours) / len(ours):.2f} s (paper "
                         f"{sum(paper) / len(paper):.2f} s); success "
                         f"{sum(r['success'] for r in rows if r['algorithm'] == algorithm)}/5 "
                         "(paper 5/5)")
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"
