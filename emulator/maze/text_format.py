"""The mazefiles text format: posts `o` (or `+`), `---` and `|` walls, `S`/`G` cell marks.

The north edge comes first; the size follows from the text (4 characters per cell across, two
lines per cell down, plus the closing post column and line). Lines may carry trailing spaces or
a `\\r`; trailing blank lines are ignored. Without any `S` or `G` mark the start is (0, 0) and
the goal the 2x2 centre (training mazes); `G` marks without an `S` are an error.
"""
from __future__ import annotations

from emulator.maze.errors import MazeFormatError
from emulator.maze.model import MAX_SIDE_CELLS, Direction, Maze

POST_CHARS = "o+"
HORIZONTAL_WALL = "---"
OPEN_SEGMENT = "   "
CELL_MARKS = " SG"


def parse_text(text: str, source: str = "<text>") -> Maze:
    """Parse a text maze; raise MazeFormatError naming the line and column of the first problem."""
    lines = [line.rstrip("\r") for line in text.split("\n")]
    while lines and not lines[-1].strip():
        lines.pop()
    if len(lines) < 3 or len(lines) % 2 == 0:
        raise MazeFormatError(source, f"expected an odd number (at least 3) of lines, found "
                              f"{len(lines)}", line=max(len(lines), 1))
    first = lines[0].rstrip()
    if len(first) < 5 or (len(first) - 1) % 4:
        raise MazeFormatError(source, f"the first line has {len(first)} characters; a maze line "
                              "has 4 per cell plus 1", line=1)
    width, height = (len(first) - 1) // 4, (len(lines) - 1) // 2
    if width > MAX_SIDE_CELLS or height > MAX_SIDE_CELLS:
        raise MazeFormatError(source, f"maze is {width}x{height}; at most {MAX_SIDE_CELLS}x"
                              f"{MAX_SIDE_CELLS} is supported", line=1)
    maze = Maze(width, height, name=source)
    maze.post_char = first[0]
    starts: list[tuple[int, int]] = []
    goals: list[tuple[int, int]] = []
    for line_index, raw in enumerate(lines):
        line = _fit_line(raw, 4 * width + 1, source, line_index + 1)
        if line_index % 2 == 0:
            _read_post_line(line, maze, height - line_index // 2, source, line_index + 1)
        else:
            row = height - 1 - line_index // 2
            _read_cell_line(line, maze, row, source, line_index + 1, starts, goals)
    _check_border(maze, source)
    _apply_marks(maze, starts, goals, source)
    return maze


def _fit_line(raw: str, expected: int, source: str, line_number: int) -> str:
    if len(raw) < expected:
        raise MazeFormatError(source, f"ragged line: {len(raw)} characters, expected {expected}",
                              line=line_number, column=len(raw) + 1)
    if raw[expected:].strip():
        raise MazeFormatError(source, f"ragged line: unexpected text after column {expected}",
                              line=line_number, column=expected + 1)
    return raw[:expected]


def _read_post_line(line: str, maze: Maze, boundary: int, source: str, line_number: int) -> None:
    """A line of posts and horizontal walls: the south side of row `boundary`."""
    for x in range(maze.width + 1):
        if line[4 * x] not in POST_CHARS:
            raise MazeFormatError(source, f"expected a post 'o' or '+', found {line[4 * x]!r}",
                                  line=line_number, column=4 * x + 1)
    for x in range(maze.width):
        segment = line[4 * x + 1:4 * x + 4]
        if segment not in (HORIZONTAL_WALL, OPEN_SEGMENT):
            raise MazeFormatError(source, f"bad wall segment {segment!r}: expected '---' or "
                                  "three spaces", line=line_number, column=4 * x + 2)
        maze.horizontal[boundary][x] = segment == HORIZONTAL_WALL


def _read_cell_line(line: str, maze: Maze, row: int, source: str, line_number: int,
                    starts: list, goals: list) -> None:
    for x in range(maze.width + 1):
        char = line[4 * x]
        if char not in "| ":
            raise MazeFormatError(source, f"expected '|' or a space for a wall, found {char!r}",
                                  line=line_number, column=4 * x + 1)
        maze.vertical[row][x] = char == "|"
    for x in range(maze.width):
        inside = line[4 * x + 1:4 * x + 4]
        mark = inside[1]
        if inside[0] != " " or inside[2] != " " or mark not in CELL_MARKS:
            raise MazeFormatError(source, f"unexpected text {inside!r} inside cell ({x}, {row}); "
                                  "a cell holds ' ', 'S' or 'G' in its middle",
                                  line=line_number, column=4 * x + 2)
        if mark == "S":
            starts.append((x, row))
        elif mark == "G":
            goals.append((x, row))


def _check_border(maze: Maze, source: str) -> None:
    h = maze.height
    for x in range(maze.width):
        for boundary, line_number in ((h, 1), (0, 2 * h + 1)):
            if not maze.horizontal[boundary][x]:
                edge, side = ("north", "above") if boundary == h else ("south", "below")
                raise MazeFormatError(source, f"open border: the {edge} edge has no wall {side} "
                                      f"cell ({x}, {min(boundary, h - 1)})",
                                      line=line_number, column=4 * x + 2)
    for y in range(h):
        for column, edge in ((0, "west"), (maze.width, "east")):
            if not maze.vertical[y][column]:
                raise MazeFormatError(source, f"open border: the {edge} edge has no wall at row "
                                      f"{y}", line=2 * (h - 1 - y) + 2, column=4 * column + 1)


def _apply_marks(maze: Maze, starts: list, goals: list, source: str) -> None:
    if len(starts) > 1:
        x, y = starts[1]                  # point at the second S in the text
        raise MazeFormatError(source, f"more than one start 'S': cells {starts}",
                              line=2 * (maze.height - 1 - y) + 2, column=4 * x + 3)
    if goals and not starts:
        raise MazeFormatError(source, "no start: goal cells are marked 'G' but no cell is "
                              "marked 'S'")
    maze.start_marked = bool(starts)
    maze.goal_marked = bool(goals)
    if starts:
        maze.start = starts[0]
    if goals:
        maze.goal = frozenset(goals)
    maze.start_heading = start_heading_of(maze)


def start_heading_of(maze: Maze) -> Direction:
    """The start cell's only open side, or North (the classic rule) when it has several."""
    x, y = maze.start
    open_sides = [d for d in Direction if not maze.has_wall(x, y, d)]
    return open_sides[0] if len(open_sides) == 1 else Direction.N


def format_text(maze: Maze) -> str:
    """The text form of a maze, north edge first, ending with a newline."""
    post = maze.post_char if maze.post_char in POST_CHARS else "o"
    out: list[str] = []
    for boundary in range(maze.height, -1, -1):
        out.append(post + post.join(HORIZONTAL_WALL if maze.horizontal[boundary][x]
                                    else OPEN_SEGMENT for x in range(maze.width)) + post)
        if boundary == 0:
            break
        row = boundary - 1
        parts = []
        for x in range(maze.width):
            parts.append("|" if maze.vertical[row][x] else " ")
            parts.append(f" {_mark(maze, x, row)} ")
        parts.append("|" if maze.vertical[row][maze.width] else " ")
        out.append("".join(parts))
    return "\n".join(out) + "\n"


def _mark(maze: Maze, x: int, y: int) -> str:
    if maze.start_marked and (x, y) == tuple(maze.start):
        return "S"
    if maze.goal_marked and (x, y) in maze.goal:
        return "G"
    return " "
