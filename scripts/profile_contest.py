"""Profile one full-physics contest of the emulator's robot (search, exploration until proven,
return, speed run; the robot alone, no board, no link), in CPU time, and print where it goes.

    python scripts/profile_contest.py [MAZE] [--seed N] [--top N]

It imports `emulator` from wherever Python finds it, so the same script profiles an older
checkout: `PYTHONPATH=/path/to/old/checkout python scripts/profile_contest.py corpus-05`.
docs/BENCHMARKS.md quotes its output before and after issue 19's speed-up.
"""
from __future__ import annotations

import argparse
import cProfile
import io
import pstats
import time

GROUPS = {  # (file part, function) -> the share printed
    "physics step": ("physics/robot.py", "step"),
    "sensor frame (ray casts + IR model)": ("physics/robot.py", "sensor_frame"),
    "controller tick": ("controller/controller.py", "tick"),
}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("maze", nargs="?", default="corpus-05")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--top", type=int, default=12)
    args = parser.parse_args()
    from emulator.device.maze_run import make_robot, run_exploration, run_speed_run
    from emulator.maze import load_maze

    robot = make_robot(load_maze(args.maze), seed=args.seed)
    cpu_0 = time.process_time()
    explore = run_exploration(robot, "floodfill")
    speed = run_speed_run(robot)
    cpu_s = time.process_time() - cpu_0
    sim_s = explore.sim_s + speed.sim_s
    print(f"{args.maze}: {sim_s:.1f} simulated s in {cpu_s:.2f} CPU s = {sim_s / cpu_s:.0f}x real "
          f"time per CPU second (unprofiled); {explore.cells_moved} + {speed.cells_moved} cells, "
          f"success {explore.success and speed.reached_goal}")
    robot = make_robot(load_maze(args.maze), seed=args.seed)
    profile = cProfile.Profile(time.process_time)
    profile.enable()
    run_exploration(robot, "floodfill")
    run_speed_run(robot)
    profile.disable()
    stats = pstats.Stats(profile)
    total = stats.total_tt
    for label, (file_part, function) in GROUPS.items():
        cumulative = sum(entry[3] for (file, _, name), entry in stats.stats.items()
                         if file.endswith(file_part) and name == function)
        print(f"  {label}: {100 * cumulative / total:.0f}% of the profiled time")
    buffer = io.StringIO()
    pstats.Stats(profile, stream=buffer).sort_stats("tottime").print_stats(args.top)
    lines = [line for line in buffer.getvalue().splitlines() if line.strip()]
    start = next(i for i, line in enumerate(lines) if line.lstrip().startswith("ncalls"))
    print("\n".join(lines[start:]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
