"""The map the robot has learned (the TUI's view) as a maze, to edit or to save as a maze file.

A cell byte is `walls | known << 4` (N=1, E=2, S=4, W=8). A side is a wall in the maze when it
is known to be one; a side never seen is open, and counted, so the caller can say how much of
the maze is a guess. The outer border is always closed (no contest maze is open to the outside),
and the start and goal are the view's (the board's parameters).
"""
from __future__ import annotations

from emulator.maze.model import Direction, Maze

SIDES = (Direction.N, Direction.E, Direction.S, Direction.W)


def maze_from_view(view) -> tuple[Maze, int]:
    """(the learned maze, how many inner sides were never seen)."""
    maze = Maze.bordered(view.width, view.height, goal=frozenset(view.goal) or frozenset())
    unknown = 0
    for y in range(view.height):
        for x in range(view.width):
            byte = view.cell_byte(x, y)
            for side, direction in enumerate(SIDES):
                nx, ny = maze.neighbour(x, y, direction)
                if not maze.in_bounds(nx, ny):
                    continue                  # the border, closed above
                known = byte & (16 << side)
                if known and byte & (1 << side):
                    maze.set_wall(x, y, direction)
                elif not known and direction in (Direction.N, Direction.E):
                    # each inner side once: by its south-west cell; unknown if neither knows it
                    other = view.cell_byte(nx, ny)
                    if not other & (16 << ((side + 2) % 4)):
                        unknown += 1
    maze.name = "learned map"
    return maze, unknown
