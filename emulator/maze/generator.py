"""Random contest mazes: a spanning tree (the goal area as one node) plus extra openings.

Contest rules kept: closed border; the start corner (0, 0) open only to the north; the goal
area (the 2x2 centre, one cell on odd sizes) open inside and entered by exactly one opening;
every cell reachable; every post but the goal's centre keeps at least one wall; loops, so that
neither wall follower finds the shortest path. Deterministic for a given size and seed.
"""
from __future__ import annotations

import random
from dataclasses import dataclass

from emulator.maze.model import Direction, Maze, STEP, centre_goal
from emulator.maze.validate import contest_problems

MIN_SIDE_CELLS = 4
LOOP_OPENINGS_PER_CELL = 0.08  # extra walls removed after the tree, as a share of the cells
MAX_ATTEMPTS = 50  # trees tried before giving up on the wall-follower rule (tiny mazes)


def generate_maze(size: int, seed: int, loop_share: float = LOOP_OPENINGS_PER_CELL,
                  straight_bias: float = 0.0, left_bias: float = 0.0) -> Maze:
    """A valid contest maze; tries a few trees until no wall follower finds the shortest path.

    Knobs (the defaults give the historical mazes, seed for seed): `loop_share` extra openings
    after the tree as a share of the cells (loop density); `straight_bias` the chance that the
    tree goes straight on when it can (long corridors); `left_bias` the chance that it turns
    left when it can (winding, spiral-ish passages)."""
    if not MIN_SIDE_CELLS <= size <= 32:
        raise ValueError(f"maze size {size} is outside {MIN_SIDE_CELLS}..32")
    for name, share in (("loop_share", loop_share), ("straight_bias", straight_bias),
                        ("left_bias", left_bias)):
        if not 0.0 <= share <= 1.0:
            raise ValueError(f"{name} {share} is outside 0..1")
    maze = None
    for attempt in range(MAX_ATTEMPTS):
        rng = random.Random(f"{size}-{seed}-{attempt}")
        maze = _generate_once(size, rng, loop_share, Bias(straight_bias, left_bias))
        if not contest_problems(maze):
            break
    maze.name = f"generated-{size}x{size}-seed{seed}"
    return maze


@dataclass(frozen=True)
class Bias:
    """How the tree picks its next step: straight on / left turn preferred with these chances."""
    straight: float = 0.0
    left: float = 0.0

    def pick(self, rng: random.Random, heading: Direction | None, options):
        """One of `options` ((direction, cell) pairs); no extra draw when both chances are 0,
        so the unbiased tree is the historical one."""
        for chance, wanted in ((self.straight, heading),
                               (self.left, None if heading is None else heading.left())):
            if chance and wanted is not None:
                preferred = [option for option in options if option[0] == wanted]
                if preferred and rng.random() < chance:
                    return preferred[0]
        return rng.choice(options)


def _generate_once(size: int, rng: random.Random, loop_share: float, bias: Bias) -> Maze:
    maze = _all_walls(size)
    _open_goal_interior(maze)
    _carve_tree(maze, rng, bias)
    maze.set_wall(0, 0, Direction.N, False)
    _open_loops(maze, rng, max(2, int(size * size * loop_share)))
    return maze


def _all_walls(size: int) -> Maze:
    maze = Maze(size, size)
    maze.horizontal = [[True] * size for _ in range(size + 1)]
    maze.vertical = [[True] * (size + 1) for _ in range(size)]
    maze.goal = centre_goal(size, size)
    return maze


def _open_goal_interior(maze: Maze) -> None:
    for x, y in maze.goal:
        for d in (Direction.N, Direction.E):
            if maze.neighbour(x, y, d) in maze.goal:
                maze.set_wall(x, y, d, False)


def _node(maze: Maze, cell):
    return "goal" if cell in maze.goal else cell


def _carve_tree(maze: Maze, rng: random.Random, bias: Bias) -> None:
    """Randomised depth-first spanning tree over every cell but the start; the goal area is a
    leaf, so the tree enters it exactly once."""
    first = (0, 1)
    visited = {first}
    stack = [first]
    came_in = {first: Direction.N}  # the heading each tree cell was entered with
    while stack:
        x, y = stack[-1]
        options = []
        for d in Direction:
            cell = maze.neighbour(x, y, d)
            if maze.in_bounds(*cell) and cell != (0, 0) and _node(maze, cell) not in visited:
                options.append((d, cell))
        if not options:
            stack.pop()
            continue
        d, cell = bias.pick(rng, came_in[(x, y)], options)
        came_in[cell] = d
        maze.set_wall(x, y, d, False)
        visited.add(_node(maze, cell))
        if cell not in maze.goal:
            stack.append(cell)


def _post_wall_count(maze: Maze, px: int, py: int) -> int:
    count = 0
    if px > 0 and maze.horizontal[py][px - 1]:
        count += 1
    if px < maze.width and maze.horizontal[py][px]:
        count += 1
    if py > 0 and maze.vertical[py - 1][px]:
        count += 1
    if py < maze.height and maze.vertical[py][px]:
        count += 1
    return count


def _removable_walls(maze: Maze):
    """Interior walls that may go: not touching the start or goal, each end post keeps a wall."""
    for y in range(maze.height):
        for x in range(maze.width):
            for d in (Direction.N, Direction.E):
                if _still_removable(maze, x, y, d):
                    yield x, y, d


def _still_removable(maze: Maze, x: int, y: int, d: Direction) -> bool:
    nx, ny = x + STEP[d][0], y + STEP[d][1]
    if not maze.in_bounds(nx, ny) or not maze.has_wall(x, y, d):
        return False
    if (x, y) in maze.goal or (nx, ny) in maze.goal or (0, 0) in ((x, y), (nx, ny)):
        return False
    posts = ((x, y + 1), (x + 1, y + 1)) if d == Direction.N else ((x + 1, y), (x + 1, y + 1))
    return all(_post_wall_count(maze, px, py) >= 2 for px, py in posts)


def _open_loops(maze: Maze, rng: random.Random, count: int) -> int:
    candidates = list(_removable_walls(maze))
    rng.shuffle(candidates)
    opened = 0
    for x, y, d in candidates:
        if opened == count:
            break
        if _still_removable(maze, x, y, d):
            maze.set_wall(x, y, d, False)
            opened += 1
    return opened


def random_walls_maze(width: int, height: int, seed: int, wall_share: float = 0.4,
                      goal: tuple[int, int] | None = None) -> Maze:
    """An arbitrary maze (not a contest one) for property tests and fuzzing: closed border,
    each interior wall present with probability `wall_share`; the goal may be unreachable."""
    rng = random.Random(f"walls-{width}x{height}-{seed}")
    maze = Maze.bordered(width, height)
    for y in range(height):
        for x in range(width):
            for d in (Direction.N, Direction.E):
                if maze.in_bounds(*maze.neighbour(x, y, d)) and rng.random() < wall_share:
                    maze.set_wall(x, y, d, True)
    if goal is not None:
        maze.goal = frozenset([goal])
    maze.name = f"random-{width}x{height}-seed{seed}"
    return maze
