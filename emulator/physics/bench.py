"""Benchmark of the physics model: simulated seconds per wall second of `step()` + `sensor_frame()`.

Run: `python -m emulator.physics.bench [--seconds S] [--period-ms P]`. The robot drives a
scripted loop of straights and turns in a 16x16 bordered maze with walls, at one control tick
per period, as the emulator's loop does. The budget: a 16x16 search + return + speed run at
>= 100x real time needs the physics well above that.
"""
from __future__ import annotations

import argparse
import math
import time

from emulator.maze import Direction, Maze
from emulator.physics.config import RobotConfig
from emulator.physics.frames import ActuatorFrame
from emulator.physics.robot import RobotPhysics


def corridor_maze() -> Maze:
    maze = Maze.bordered(16, 16)
    for y in range(15):
        maze.set_wall(0, y, Direction.E)  # a long corridor in column 0 with walls on both sides
    return maze


def run(simulated_s: float, period_ms: int, substep_ms: float = 1.0) -> dict[str, float]:
    robot = RobotPhysics(corridor_maze(), RobotConfig(substep_s=substep_ms / 1000.0), seed=1)
    dt = period_ms / 1000.0
    ticks = int(simulated_s / dt)
    pwm = 30.0
    heading = 1
    path_mm = 0.0
    start = time.perf_counter()
    for tick in range(ticks):
        frame = robot.sensor_frame()
        y = robot.pose.y_mm
        if heading > 0 and y > 15 * 180 or heading < 0 and y < 180:
            heading, pwm = -heading, 30.0
        pwm = min(pwm + 0.5, 160.0)
        correction = 0.3 * (frame.encoder_left - frame.encoder_right) * heading
        left = heading * pwm - correction
        right = heading * pwm + correction
        robot.step(ActuatorFrame(int(max(-255, min(255, left))), int(max(-255, min(255, right)))), dt)
        path_mm += abs(robot.forward_speed_mm_s) * dt
    wall_s = time.perf_counter() - start
    simulated = ticks * dt
    return {
        "simulated_s": simulated,
        "wall_s": wall_s,
        "speedup": simulated / wall_s,
        "us_per_simulated_ms": wall_s / (simulated * 1000.0) * 1e6,
        "collisions": float(len(robot.collisions)),
        "distance_mm": path_mm,
    }


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated seconds (default 60)")
    parser.add_argument("--period-ms", type=int, default=16, help="control period (default 16)")
    parser.add_argument("--substep-ms", type=float, default=1.0, help="physics substep (default 1)")
    args = parser.parse_args(argv)
    result = run(args.seconds, args.period_ms, args.substep_ms)
    print(f"physics: {result['simulated_s']:.1f} simulated s in {result['wall_s']:.2f} wall s "
          f"= {result['speedup']:.0f}x real time, {result['us_per_simulated_ms']:.1f} us per simulated ms "
          f"(control period {args.period_ms} ms, {args.substep_ms:g} ms substeps, {result['distance_mm'] / 1000:.1f} m driven, "
          f"{result['collisions']:.0f} collisions)")
    if not math.isfinite(result["speedup"]):
        raise SystemExit("benchmark produced no figure")


if __name__ == "__main__":
    main()
