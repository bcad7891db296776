"""Checks on a true maze: reachability, shortest path, wall following, the contest rules."""
from __future__ import annotations

from collections import deque

from emulator.maze.errors import MazeError
from emulator.maze.model import Direction, Maze


class MazeUnsolvableError(MazeError):
    """The goal cannot be reached from the start."""


def distances_from(maze: Maze, sources) -> dict[tuple[int, int], int]:
    """BFS distance (in moves) of every cell reachable from any of `sources`."""
    dist = {cell: 0 for cell in sources}
    queue = deque(dist)
    while queue:
        x, y = queue.popleft()
        for _, cell in maze.open_neighbours(x, y):
            if cell not in dist:
                dist[cell] = dist[(x, y)] + 1
                queue.append(cell)
    return dist


def shortest_path_cells(maze: Maze) -> int | None:
    """Moves on the shortest path from the start to the nearest goal cell, None if unreachable."""
    return distances_from(maze, maze.goal).get(tuple(maze.start))


def describe_goal(maze: Maze) -> str:
    cells = sorted(maze.goal)
    if len(cells) == 1:
        return f"({cells[0][0]},{cells[0][1]})"
    return f"{len(cells)} cells ({cells[0][0]},{cells[0][1]})..({cells[-1][0]},{cells[-1][1]})"


def structure_problems(maze: Maze) -> list[str]:
    """What makes a maze unusable for a run, whatever the contest rules: an open outer wall
    (each place named) or a start inside the goal (nothing to solve: a maze without a marked
    goal whose default centre goal covers the start, such as a wall-less 2x2)."""
    problems = []
    openings = [f"({x},{maze.height - 1}) N" for x in range(maze.width)
                if not maze.horizontal[maze.height][x]]
    openings += [f"({x},0) S" for x in range(maze.width) if not maze.horizontal[0][x]]
    openings += [f"(0,{y}) W" for y in range(maze.height) if not maze.vertical[y][0]]
    openings += [f"({maze.width - 1},{y}) E" for y in range(maze.height)
                 if not maze.vertical[y][maze.width]]
    if openings:
        shown = ", ".join(openings[:6]) + (f" and {len(openings) - 6} more"
                                           if len(openings) > 6 else "")
        problems.append(f"the outer wall is open at {len(openings)} places: {shown}")
    sx, sy = maze.start
    if (sx, sy) in maze.goal:
        why = "" if maze.goal_marked else (" (no cell is marked 'G', so the goal is the "
                                           "default centre, which covers the start)")
        problems.append(f"the start ({sx},{sy}) is inside the goal {describe_goal(maze)}{why}: "
                        "there is nothing to solve")
    return problems


def check_solvable(maze: Maze) -> int:
    """The shortest path length; raise MazeUnsolvableError saying so when there is none."""
    moves = shortest_path_cells(maze)
    if moves is None:
        raise MazeUnsolvableError(
            f"{maze.name or 'maze'}: the goal {describe_goal(maze)} cannot be reached from the "
            f"start ({maze.start[0]},{maze.start[1]})")
    return moves


def wall_follower_cells(maze: Maze, hand: str = "left") -> int | None:
    """Moves a left- (or right-) hand wall follower needs from the start to a goal cell,
    None when it circles forever without getting there."""
    x, y = maze.start
    heading = maze.start_heading
    seen = set()
    moves = 0
    while (x, y) not in maze.goal:
        if (x, y, heading) in seen:
            return None
        seen.add((x, y, heading))
        first = heading.left() if hand == "left" else heading.right()
        order = [first, heading, first.opposite(), heading.opposite()]
        for d in order:
            if not maze.has_wall(x, y, d):
                heading = d
                break
        x, y = maze.neighbour(x, y, heading)
        moves += 1
    return moves


def goal_entrances(maze: Maze) -> int:
    """Open sides leading from a goal cell to a cell outside the goal."""
    count = 0
    for x, y in maze.goal:
        for _, cell in maze.open_neighbours(x, y):
            if cell not in maze.goal:
                count += 1
    return count


def contest_problems(maze: Maze) -> list[str]:
    """What keeps the maze from being a valid contest maze (empty when it is one)."""
    problems = []
    sx, sy = maze.start
    open_start = [d.name for d in Direction if not maze.has_wall(sx, sy, d)]
    if len(open_start) != 1:
        problems.append(f"the start cell ({sx},{sy}) is open on {len(open_start)} sides "
                        f"({', '.join(open_start) or 'none'}); a contest start has one")
    entrances = goal_entrances(maze)
    if entrances != 1:
        problems.append(f"the goal area has {entrances} entrances, expected exactly 1")
    reachable = distances_from(maze, [tuple(maze.start)])
    unreachable = maze.width * maze.height - len(reachable)
    if unreachable:
        problems.append(f"{unreachable} cells cannot be reached from the start")
    shortest = shortest_path_cells(maze)
    if shortest is None:
        problems.append(f"the goal {describe_goal(maze)} cannot be reached from the start")
    else:
        for hand in ("left", "right"):
            follower = wall_follower_cells(maze, hand)
            if follower is not None and follower <= shortest:
                problems.append(f"a {hand}-hand wall follower finds the shortest path "
                                f"({follower} moves): the maze needs loops")
    return problems
