"""The controller driven by the robot physics, tick by tick, without the protocol in between.

`ClosedLoop(maze, params, config, seed)` couples `emulator.physics.RobotPhysics` and
`Controller`: each control tick reads a `SensorFrame`, runs `Controller.tick()` and holds the
returned `ActuatorFrame` for one control period. Used by the controller's closed-loop tests and
its benchmark (`python -m emulator.controller.closed_loop`), and available to experiments.
`robot_params(config)` gives a ParamStore whose geometry parameters match a RobotConfig.
"""
from __future__ import annotations

import argparse
import random
import time

from emulator.controller.controller import Controller
from emulator.params import ParamStore
from emulator.physics import RobotConfig, RobotPhysics
from emulator.physics.ir_model import IrReadingModel, calibration_samples, fit_calibration

CALIBRATION_DISTANCES_MM = tuple(range(10, 201, 10))  # the calibration screen's wall positions
CALIBRATION_READINGS_EACH = 10
FRONT_WALL_FACE_FROM_CENTRE_MM = 84.0  # half a cell minus half a wall


def robot_params(config: RobotConfig | None = None, calibrated: bool = False, seed: int = 0,
                 **overrides) -> ParamStore:
    """Board parameters a builder would enter for the robot `config`: its wheel and encoder
    geometry; with `calibrated`, also each IR sensor's conversion fitted to readings of a wall at
    10..200 mm (the calibration screen's procedure, on the emulated sensors) and the ALIGN_FRONT
    distance measured with the robot in a cell centre. `overrides` by parameter name."""
    config = config or RobotConfig()
    values = {
        "wheel_diameter_mm": config.wheel_diameter_mm,
        "wheel_base_mm": config.wheel_base_mm,
        "encoder_counts_per_rev": config.encoder_counts_per_wheel_rev,
    }
    if calibrated:
        rng = random.Random(seed)
        for sensor, gain in enumerate(config.ir_gain_factors):
            model = IrReadingModel(gain=gain, distance_jitter_mm=config.ir_distance_jitter_mm,
                                   adc_noise_counts=config.ir_adc_noise_counts,
                                   max_range_mm=config.ir_max_range_mm)
            raws, distances = calibration_samples(model, CALIBRATION_DISTANCES_MM,
                                                  CALIBRATION_READINGS_EACH, rng)
            fit = fit_calibration(raws, distances)
            values[f"ir{sensor}_cal_a"] = fit.a
            values[f"ir{sensor}_cal_b"] = fit.b
            values[f"ir{sensor}_cal_c"] = fit.c
        front = config.ir_mounts[1]
        values["align_front_target_mm"] = FRONT_WALL_FACE_FROM_CENTRE_MM - front.forward_mm
    values.update(overrides)
    return ParamStore(values)


class ClosedLoop:
    def __init__(self, maze, params: ParamStore | None = None, config: RobotConfig | None = None,
                 seed: int = 0, goal_cells=None) -> None:
        self.config = config or RobotConfig()
        self.params = params if params is not None else robot_params(self.config, calibrated=True)
        self.physics = RobotPhysics(maze, self.config, seed)
        if goal_cells is None and maze.goal:
            goal_cells = frozenset(maze.goal)
        self.controller = Controller(self.params, maze.width, maze.height, goal_cells)
        self.events: list = []
        self.ticks = 0
        self.controller_ns = 0  # wall time spent in Controller.tick (the benchmark's split)

    @property
    def sim_time_s(self) -> float:
        return self.physics.time_s

    def tick(self) -> None:
        frame = self.physics.sensor_frame()
        started_ns = time.perf_counter_ns()
        actuators = self.controller.tick(frame)
        self.controller_ns += time.perf_counter_ns() - started_ns
        self.events.extend(self.controller.drain_events())
        self.physics.step(actuators, self.params["control_period_ms"] / 1000.0)
        self.ticks += 1

    def run_until_idle(self, max_sim_s: float) -> bool:
        """Tick until the controller is IDLE again (a run ended); False on the time limit."""
        controller = self.controller
        limit_s = self.physics.time_s + max_sim_s
        self.tick()
        while controller.state != 0:
            if self.physics.time_s >= limit_s:
                return False
            self.tick()
        return True

    def events_of(self, kind: int) -> list:
        return [event for event in self.events if event.kind == kind]


def _benchmark(argv=None) -> None:
    from emulator.maze import load_maze  # noqa: PLC0415 (only the benchmark needs it)
    parser = argparse.ArgumentParser(description="Full-physics search + return + speed run with "
                                     "the controller; prints simulated seconds per wall second.")
    parser.add_argument("maze", nargs="?", default="paper-4x4")
    parser.add_argument("--algorithm", type=int, default=0, help="0 flood fill, 1 DFS")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    maze = load_maze(args.maze)
    loop = ClosedLoop(maze, seed=args.seed)
    controller = loop.controller
    started = time.perf_counter()
    controller.start_explore(args.algorithm, None)
    finished_search = loop.run_until_idle(3600.0)
    search_s = loop.sim_time_s
    result = controller.speed_run()
    finished_speed = loop.run_until_idle(600.0) if result[0] == "OK" else False
    wall_s = time.perf_counter() - started
    sim_s = loop.sim_time_s
    print(f"maze {args.maze}: search+return {search_s:.1f} s sim ({'done' if finished_search else 'TIMEOUT'}), "
          f"speed run {sim_s - search_s:.1f} s sim ({result[0]}, {'done' if finished_speed else 'not done'})")
    print(f"collisions {len(loop.physics.collisions)}, ticks {loop.ticks}, wall {wall_s:.2f} s, "
          f"{sim_s / wall_s:.1f} simulated s per wall s, "
          f"{wall_s / loop.ticks * 1e6:.0f} us per tick, of which the controller "
          f"{loop.controller_ns / loop.ticks / 1000:.0f} us ({sim_s / (loop.controller_ns / 1e9):.0f}x "
          "real time for the controller alone)")


if __name__ == "__main__":
    _benchmark()
