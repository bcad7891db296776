"""The maze as the robot has learned it, drawn with box characters.

Known walls are bold, walls known to be absent are blank, unknown walls are dotted; with the
true maze shown (emulator and HIL runs) its walls the robot has not seen yet are drawn faintly.
Cells show the robot (an arrow for its heading), the goal, the planned path, visited cells and,
when toggled, the flood values. Each cell is 4 columns by 2 rows: 16x16 takes 65x33.
"""
from __future__ import annotations

from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from groundstation.tui.model import RobotView

ARROWS = "▲▶▼◀"
KNOWN_STYLE = "bold bright_white"
TRUTH_STYLE = "grey35"
UNKNOWN_STYLE = "grey23"
POST_STYLE = "grey50"


class MazeView(Widget):
    DEFAULT_CSS = """
    MazeView { width: auto; height: auto; padding: 0 1; }
    """
    show_flood: reactive[bool] = reactive(False)
    show_truth: reactive[bool] = reactive(True)

    def __init__(self, view: RobotView, **kwargs) -> None:
        super().__init__(**kwargs)
        self.view = view

    def get_content_width(self, container, viewport) -> int:
        return self.view.width * 4 + 1

    def get_content_height(self, container, viewport, width) -> int:
        return self.view.height * 2 + 1

    def render(self) -> Text:
        return render_maze(self.view, self.show_flood, self.show_truth)


def _wall(view: RobotView, x: int, y: int, side: int, show_truth: bool) -> str:
    """'known', 'open', 'truth' (unknown, but the true maze has it) or 'unknown'."""
    if not view.in_maze(x, y):
        return "unknown"
    cell = view.cell_byte(x, y)
    if cell & (16 << side):
        return "known" if cell & (1 << side) else "open"
    if show_truth and view.true_walls is not None and view.true_walls[y * view.width + x] & (1 << side):
        return "truth"
    return "unknown"


HORIZONTAL_GLYPHS = {"known": ("━━━", KNOWN_STYLE), "open": ("   ", ""),
                     "truth": ("───", TRUTH_STYLE), "unknown": ("┄┄┄", UNKNOWN_STYLE)}
VERTICAL_GLYPHS = {"known": ("┃", KNOWN_STYLE), "open": (" ", ""),
                   "truth": ("│", TRUTH_STYLE), "unknown": ("┆", UNKNOWN_STYLE)}
WALL_PRECEDENCE = ("known", "open", "truth", "unknown")


def _shared_wall(view, cell_a, side_a, cell_b, side_b, show_truth, glyphs) -> tuple[str, str]:
    """The wall between two cells as either of them knows it (the best-known view wins)."""
    kinds = {_wall(view, *cell_a, side_a, show_truth), _wall(view, *cell_b, side_b, show_truth)}
    return glyphs[next(kind for kind in WALL_PRECEDENCE if kind in kinds)]


def _horizontal(view, x, y_below, y_above, show_truth) -> tuple[str, str]:
    """The wall between (x, y_below) and (x, y_above)."""
    return _shared_wall(view, (x, y_below), 0, (x, y_above), 2, show_truth, HORIZONTAL_GLYPHS)


def _vertical(view, x_left, x_right, y, show_truth) -> tuple[str, str]:
    """The wall between (x_left, y) and (x_right, y)."""
    return _shared_wall(view, (x_left, y), 1, (x_right, y), 3, show_truth, VERTICAL_GLYPHS)


def _cell(view: RobotView, x: int, y: int, robot, path: set, show_flood: bool) -> tuple[str, str]:
    index = y * view.width + x
    if robot is not None and (x, y) == robot[:2]:
        return f" {ARROWS[robot[2] % 4]} ", "bold black on bright_yellow"
    background = ""
    if (x, y) in view.goal:
        background = "on dark_green"
    elif view.visited[index]:
        background = "on grey15"
    if show_flood:
        value = view.flood[index]
        text = "  ·" if value >= 255 else f"{value:>3}"
        return text, f"cyan {background}".strip()
    if (x, y) in path:
        return " • ", f"bright_magenta {background}".strip()
    if (x, y) in view.goal:
        return " G ", f"bold bright_white {background}"
    return "   ", background


def render_maze(view: RobotView, show_flood: bool = False, show_truth: bool = True) -> Text:
    text = Text(no_wrap=True, overflow="crop")
    robot = None
    telemetry = view.telemetry
    if telemetry is not None and view.in_maze(telemetry.cell_x, telemetry.cell_y):
        robot = (telemetry.cell_x, telemetry.cell_y, telemetry.heading)
    path = set(view.path)
    for y in range(view.height - 1, -2, -1):
        # the horizontal walls on the north side of row y (y = -1: the south border)
        for x in range(view.width):
            text.append("·", POST_STYLE)
            text.append(*_horizontal(view, x, y, y + 1, show_truth))
        text.append("·\n", POST_STYLE)
        if y < 0:
            break
        for x in range(view.width + 1):
            text.append(*_vertical(view, x - 1, x, y, show_truth))
            if x < view.width:
                text.append(*_cell(view, x, y, robot, path, show_flood))
        text.append("\n")
    text.rstrip()
    return text
