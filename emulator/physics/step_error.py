"""How far the emulator's larger physics step (config.EMULATOR_CONFIG: 4 ms substeps, implicit
back-EMF damping) is from the 1 ms reference, measured two ways:

1. open floor, no walls: the same motor commands for 2 s (the paper's ramp, a hard start, a
   turn in place); the difference in position, heading, encoder counts and slip distance;
2. whole contests (search, exploration until proven, return, speed run) on mazes x seeds, the
   robot's own controller closing the loop: the moves must be the same, and the difference in
   contest time is set beside the reference's own spread over the noise seeds.

`python -m emulator.physics.step_error [--mazes corpus-01,corpus-02,corpus-03] [--seeds 0,1,2]`
prints both tables (docs/PHYSICS.md quotes them).
"""
from __future__ import annotations

import argparse
import math
import statistics
from dataclasses import dataclass

from emulator.physics.config import EMULATOR_CONFIG, RobotConfig
from emulator.physics.frames import ActuatorFrame
from emulator.physics.robot import RobotPhysics

REFERENCE_CONFIG = RobotConfig()
TICK_S = 0.016
DRIVE_TICKS = 125                   # 2 s
START_MM = 5.5 * 180.0              # a cell centre in the middle of an empty 16x16 floor
PROFILES = {
    "paper ramp": lambda k: (min(30 + 0.5 * k, 255), min(30 + 0.5 * k, 255)),
    "hard start": lambda k: (255, 255),
    "turn in place": lambda k: (80, -80),
    "arc then brake": lambda k: (150, 90) if k < 80 else (0, 0),
}


@dataclass
class DriveError:
    profile: str
    position_mm: float
    heading_deg: float
    encoder_counts: int
    slip_mm: float
    distance_mm: float              # how far the reference went


def drive_error(profile: str, config: RobotConfig = EMULATOR_CONFIG) -> DriveError:
    from emulator.maze import Maze

    command = PROFILES[profile]
    robots = [RobotPhysics(Maze.bordered(16, 16), config=c, seed=0)
              for c in (REFERENCE_CONFIG, config)]
    for robot in robots:
        robot.reset_pose(START_MM, START_MM, 0.0)
        for k in range(DRIVE_TICKS):
            left, right = command(k)
            robot.step(ActuatorFrame(int(left), int(right)), TICK_S)
    ref, fast = robots
    (x0, y0, t0), (x1, y1, t1) = ref.pose, fast.pose
    counts = [abs(a - b) for a, b in zip(ref.encoder_counts(), fast.encoder_counts())]
    return DriveError(profile, math.hypot(x1 - x0, y1 - y0),
                      math.degrees(abs(math.remainder(t1 - t0, 2 * math.pi))), max(counts),
                      abs(ref.slip_distance_mm - fast.slip_distance_mm),
                      math.hypot(x0 - START_MM, y0 - START_MM))


@dataclass
class ContestRun:
    moves: list
    contest_s: float
    success: bool


def contest(maze, seed: int, config: RobotConfig) -> ContestRun:
    """One whole contest of the emulator's robot with this physics configuration."""
    from emulator.device.maze_run import EVENT, make_robot, run_exploration, run_speed_run

    robot = make_robot(maze, seed=seed, physics_factory=lambda m, s: RobotPhysics(m, config, s))
    moves = []
    original = robot.tick

    def tick():
        result = original()
        moves.extend((e.cell_x, e.cell_y, e.heading) for e in result.events
                     if e.kind == EVENT["CELL_ENTERED"])
        return result
    robot.tick = tick
    explore = run_exploration(robot, "floodfill")
    speed = run_speed_run(robot) if explore.success else None
    sim_s = explore.sim_s + (speed.sim_s if speed else 0.0)
    return ContestRun(moves, sim_s, explore.success and bool(speed and speed.reached_goal))


@dataclass
class ContestError:
    maze: str
    same_moves: bool
    all_succeeded: bool
    reference_mean_s: float
    reference_spread_s: float       # max - min over the seeds, 1 ms reference
    fast_mean_s: float
    fast_spread_s: float

    @property
    def mean_difference_s(self) -> float:
        return self.fast_mean_s - self.reference_mean_s


def contest_error(maze, seeds, config: RobotConfig = EMULATOR_CONFIG) -> ContestError:
    reference = [contest(maze, seed, REFERENCE_CONFIG) for seed in seeds]
    fast = [contest(maze, seed, config) for seed in seeds]
    ref_s = [run.contest_s for run in reference]
    fast_s = [run.contest_s for run in fast]
    return ContestError(maze.name, all(a.moves == b.moves for a, b in zip(reference, fast)),
                        all(run.success for run in reference + fast),
                        statistics.fmean(ref_s), max(ref_s) - min(ref_s),
                        statistics.fmean(fast_s), max(fast_s) - min(fast_s))


def main(argv=None) -> int:
    from emulator.maze import load_maze

    parser = argparse.ArgumentParser(prog="python -m emulator.physics.step_error",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--mazes", default="corpus-01,corpus-02,corpus-03")
    parser.add_argument("--seeds", default="0,1,2")
    args = parser.parse_args(argv)
    seeds = [int(s) for s in args.seeds.split(",")]
    print(f"EMULATOR_CONFIG: substep {EMULATOR_CONFIG.substep_s * 1000:g} ms, implicit damping "
          f"{EMULATOR_CONFIG.implicit_motor_damping}; reference: 1 ms, explicit")
    print("| 2 s on an open floor | reference distance mm | position error mm | heading error "
          "deg | encoder counts | slip distance mm |")
    print("|---|---|---|---|---|---|")
    for profile in PROFILES:
        e = drive_error(profile)
        print(f"| {profile} | {e.distance_mm:.1f} | {e.position_mm:.2f} | {e.heading_deg:.3f} | "
              f"{e.encoder_counts} | {e.slip_mm:.2f} |")
    print(f"\n| maze (seeds {args.seeds}) | same moves | all succeeded | reference mean s "
          "(spread) | emulator mean s (spread) | difference s |")
    print("|---|---|---|---|---|---|")
    for name in args.mazes.split(","):
        e = contest_error(load_maze(name), seeds)
        print(f"| {e.maze} | {'yes' if e.same_moves else 'NO'} | "
              f"{'yes' if e.all_succeeded else 'NO'} | {e.reference_mean_s:.2f} "
              f"({e.reference_spread_s:.2f}) | {e.fast_mean_s:.2f} ({e.fast_spread_s:.2f}) | "
              f"{e.mean_difference_s:+.2f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
