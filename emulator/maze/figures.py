"""Measured figures of a true maze (for choosing and documenting test mazes): optimal path, dead
ends, loops, straight runs, the number of equal shortest paths, how the shortest path winds, how
far round the goal's neighbours must go, and how long flood fill needs to leave the start area."""
from __future__ import annotations

from dataclasses import asdict, dataclass

from emulator.cellsim import simulate
from emulator.maze.model import Direction, Maze
from emulator.maze.validate import distances_from

ESCAPE_RADIUS = 6  # Manhattan distance from the start that counts as out of the start area
NOT_RUN = -1  # the run figures of measure(run=False)


@dataclass(frozen=True)
class MazeFigures:
    optimal: int  # moves on the shortest path from the start to the goal
    dead_ends: int  # cells (not start, not goal) open on one side only
    loops: int  # independent cycles of the cell graph, the goal area counted as one node
    longest_straight: int  # moves of the longest straight open run anywhere
    shortest_paths: int  # distinct shortest paths from the start to the goal
    winding: int  # the most the shortest path turns one way in total, in degrees
    ring_detour: float  # mean moves into the goal from the cells touching it (1 = direct)
    escape_waste: int  # flood-fill search moves beyond ESCAPE_RADIUS before leaving the start area
    explore_moves: int  # flood-fill search + exploration moves (a contest run before the return)
    # (the last two come from a cell-level flood-fill run; NOT_RUN when measure(run=False))

    def as_dict(self) -> dict:
        return asdict(self)


def measure(maze: Maze, run: bool = True) -> MazeFigures:
    """Every figure (without the flood-fill run's two when `run` is false, which is quicker);
    a solvable maze is assumed (contest_problems() first)."""
    from_goal = distances_from(maze, maze.goal)
    escape = explore = NOT_RUN
    if run:
        result = simulate(maze, "floodfill", record_trail=True)
        escape = escape_waste(result.trail)
        explore = result.phases["search"].cells + result.phases["explore"].cells
    return MazeFigures(
        optimal=from_goal[tuple(maze.start)],
        dead_ends=dead_end_count(maze),
        loops=loop_count(maze),
        longest_straight=longest_straight_run(maze),
        shortest_paths=shortest_path_count(maze),
        winding=winding_degrees(maze, from_goal),
        ring_detour=ring_detour(maze, from_goal),
        escape_waste=escape, explore_moves=explore)


def _open_sides(maze: Maze, x: int, y: int) -> int:
    return sum(1 for _ in maze.open_neighbours(x, y))


def _cells(maze: Maze):
    return ((x, y) for y in range(maze.height) for x in range(maze.width))


def dead_end_count(maze: Maze) -> int:
    special = set(maze.goal) | {tuple(maze.start)}
    return sum(1 for cell in _cells(maze) if cell not in special and _open_sides(maze, *cell) == 1)


def loop_count(maze: Maze) -> int:
    """Edges - nodes + components of the open-wall graph, the goal area contracted to one node."""
    def node(cell):
        return "goal" if cell in maze.goal else cell
    edges = set()
    for cell in _cells(maze):
        for _, other in maze.open_neighbours(*cell):
            a, b = node(cell), node(other)
            if a != b:
                edges.add(frozenset((a, b)))
    nodes = maze.width * maze.height - len(maze.goal) + 1
    return len(edges) - nodes + _component_count(maze)


def _component_count(maze: Maze) -> int:
    seen: set = set()
    count = 0
    for cell in _cells(maze):
        if cell not in seen:
            count += 1
            seen.update(distances_from(maze, [cell]))
    return count


def longest_straight_run(maze: Maze) -> int:
    best = 0
    for d in (Direction.N, Direction.E):
        for cell in _cells(maze):
            x, y = cell
            back = maze.neighbour(x, y, d.opposite())
            if maze.in_bounds(*back) and not maze.has_wall(x, y, d.opposite()):
                continue  # not the start of a run
            length = 0
            while not maze.has_wall(x, y, d):
                x, y = maze.neighbour(x, y, d)
                length += 1
            best = max(best, length)
    return best


def shortest_path_count(maze: Maze) -> int:
    """Distinct shortest start-to-goal paths (counted over the BFS layers from the start)."""
    from_start = distances_from(maze, [tuple(maze.start)])
    optimal = min(from_start[cell] for cell in maze.goal)
    count = {tuple(maze.start): 1}
    for cell in sorted(from_start, key=from_start.get):
        if from_start[cell] == 0 or from_start[cell] > optimal:
            continue
        count[cell] = sum(count.get(other, 0) for _, other in maze.open_neighbours(*cell)
                          if from_start.get(other) == from_start[cell] - 1
                          and other not in maze.goal)
    return sum(count.get(cell, 0) for cell in maze.goal if from_start[cell] == optimal)


def winding_degrees(maze: Maze, from_goal) -> int:
    """Along one shortest path (steepest descent, ties N, E, S, W), the largest absolute total
    of turns one way from any point to any later one, in degrees: 360 and more is a spiral."""
    x, y = maze.start
    heading = maze.start_heading
    total = low = high = 0
    best = 0
    while (x, y) not in maze.goal:
        d, cell = next((d, cell) for d, cell in maze.open_neighbours(x, y)
                       if from_goal[cell] == from_goal[(x, y)] - 1)
        turn = (d - heading) % 4
        total += {0: 0, 1: 1, 3: -1, 2: 0}[turn]
        low, high = min(low, total), max(high, total)
        best = max(best, total - low, high - total)
        heading, (x, y) = d, cell
    return 90 * best


def ring_detour(maze: Maze, from_goal) -> float:
    ring = {other for cell in maze.goal for d in Direction
            for other in [maze.neighbour(*cell, d)]
            if maze.in_bounds(*other) and other not in maze.goal}
    return round(sum(from_goal[cell] for cell in ring) / len(ring), 2)


def escape_waste(trail) -> int:
    """Moves of the flood-fill search until it first stands ESCAPE_RADIUS from the start,
    beyond the ESCAPE_RADIUS it needs at least (a trap near the start costs moves here)."""
    for moves, (x, y, _, _) in enumerate(trail, 1):
        if x + y >= ESCAPE_RADIUS:
            return moves - ESCAPE_RADIUS
    return len(trail)
