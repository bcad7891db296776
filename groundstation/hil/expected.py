"""What a HIL run should do, from the cell-level simulator, and how a run's moves compare with it.

The cell-level simulator (emulator/cellsim.py) runs the same contest strategy in the true maze,
one move per cell. A board whose controller senses the walls right and drives one cell per move
enters exactly the cells it lists, in the same order, facing the same way: the exploration
(search, exploration until the path is proven, return) and then the speed run.
"""
from __future__ import annotations

from dataclasses import dataclass

from emulator.cellsim import optimal_cells, simulate
from protocol import enum_value

Move = tuple[int, int, int]     # (x, y, heading) of a CELL_ENTERED event
EXPLORATION_PHASES = ("search", "explore", "return")
CELL_ENTERED = enum_value("EventKind", "CELL_ENTERED")


@dataclass(frozen=True)
class ExpectedRun:
    exploration: list[Move]     # every cell entered from the start until back at the start
    speed_run: list[Move]
    shortest_cells: int | None  # the true shortest path from the start to the target


def expected_run(maze, algorithm: str, target: tuple[int, int] | None) -> ExpectedRun:
    result = simulate(maze, algorithm, target, explore=True, record_trail=True)
    exploration = [(x, y, h) for x, y, h, phase in result.trail if phase in EXPLORATION_PHASES]
    speed = [(x, y, h) for x, y, h, phase in result.trail if phase == "speed_run"]
    goal_cells = [target[1] * maze.width + target[0]] if target else maze.goal_indices()
    return ExpectedRun(exploration, speed, optimal_cells(maze, goal_cells))


def first_difference(actual: list[Move], expected: list[Move]) -> str | None:
    """None when the two move lists are equal, else a sentence naming the first difference."""
    for index, (got, want) in enumerate(zip(actual, expected)):
        if got != want:
            return (f"move {index + 1}: entered ({got[0]},{got[1]}) facing {'NESW'[got[2] & 3]}, "
                    f"expected ({want[0]},{want[1]}) facing {'NESW'[want[2] & 3]}")
    if len(actual) != len(expected):
        return f"{len(actual)} moves, expected {len(expected)}"
    return None


def emulator_run(maze, algorithm: str, target: tuple[int, int] | None, seed: int = 0,
                 max_sim_s: float = 1800.0) -> tuple[list[Move], list[Move]]:
    """The moves of the emulator's own full-physics run (its Python controller closing the loop
    through the physics in this process, no link): (exploration, speed run)."""
    from emulator.device.maze_run import ALGORITHMS, make_robot

    robot = make_robot(maze, seed=seed)
    runs: list[list[Move]] = []
    for start in (lambda: robot.controller.start_explore(ALGORITHMS[algorithm], target),
                  robot.controller.speed_run):
        moves: list[Move] = []
        runs.append(moves)
        result, _ = start()
        if result != "OK":
            break
        for _ in range(int(max_sim_s * 1000 / robot.period_ms)):
            for event in robot.tick().events:
                if event.kind == CELL_ENTERED:
                    moves.append((event.cell_x, event.cell_y, event.heading))
            if not robot.run_active:
                break
    while len(runs) < 2:
        runs.append([])
    return runs[0], runs[1]
