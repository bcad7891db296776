"""A line plot of the last few seconds drawn in braille dots (2x4 dots per character).

Our own small renderer (no plotting dependency): the y range fits the data (or a fixed range),
the x axis runs from -window to 0 s, each series has a colour and a legend entry.
"""
from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

BRAILLE_BASE = 0x2800
# dot bit for (column 0..1, row 0..3) inside a braille cell
DOT_BITS = ((0x01, 0x02, 0x04, 0x40), (0x08, 0x10, 0x20, 0x80))
COLOURS = ("bright_cyan", "bright_magenta", "bright_yellow", "bright_green", "bright_red")
LABEL_COLUMNS = 7


def _segment(x0: int, y0: int, x1: int, y1: int):
    """Integer points on the line from (x0, y0) to (x1, y1)."""
    dx, dy = abs(x1 - x0), -abs(y1 - y0)
    sx, sy = (1 if x0 < x1 else -1), (1 if y0 < y1 else -1)
    error = dx + dy
    while True:
        yield x0, y0
        if x0 == x1 and y0 == y1:
            return
        twice = 2 * error
        if twice >= dy:
            error += dy
            x0 += sx
        if twice <= dx:
            error += dx
            y0 += sy


def render_plot(series_list, width: int, height: int, window_s: float, title: str = "",
                y_range: tuple[float, float] | None = None,
                x_range: tuple[float, float] | None = None, x_unit: str = "s") -> Text:
    """series_list: [(name, points [(x, value)], colour or None)]. Without x_range the x axis
    is time: the last window_s seconds up to the newest point."""
    plot_width = max(4, width - LABEL_COLUMNS)
    plot_height = max(2, height - 2)
    dots_x, dots_y = plot_width * 2, plot_height * 4
    newest = max((points[-1][0] for _, points, _ in series_list if points), default=0.0)
    if x_range is not None:
        newest, window_s = x_range[1], x_range[1] - x_range[0]
    values = [v for _, points, _ in series_list for _, v in points]
    if y_range is not None:
        low, high = y_range
    elif values:
        low, high = min(values), max(values)
    else:
        low, high = 0.0, 1.0
    if high - low < 1e-9:
        low, high = low - 1.0, high + 1.0
    cells = [[0] * plot_width for _ in range(plot_height)]
    colours = [[None] * plot_width for _ in range(plot_height)]
    for index, (_, points, colour) in enumerate(series_list):
        colour = colour or COLOURS[index % len(COLOURS)]
        previous = None
        for t_s, value in points:
            px = round((t_s - (newest - window_s)) / window_s * (dots_x - 1))
            py = round((high - min(max(value, low), high)) / (high - low) * (dots_y - 1))
            if px < 0:
                previous = None
                continue
            for qx, qy in (_segment(*previous, px, py) if previous else ((px, py),)):
                if 0 <= qx < dots_x and 0 <= qy < dots_y:
                    cells[qy // 4][qx // 2] |= DOT_BITS[qx % 2][qy % 4]
                    colours[qy // 4][qx // 2] = colour
            previous = (px, py)
    text = Text(no_wrap=True, overflow="crop")
    text.append(f"{title} " if title else "", "bold")
    for index, (name, _, colour) in enumerate(series_list):
        text.append("━ ", colour or COLOURS[index % len(COLOURS)])
        text.append(f"{name}  ", "grey70")
    text.append("\n")
    for row in range(plot_height):
        if row == 0:
            label = f"{high:>{LABEL_COLUMNS - 1}.0f}"
        elif row == plot_height - 1:
            label = f"{low:>{LABEL_COLUMNS - 1}.0f}"
        else:
            label = " " * (LABEL_COLUMNS - 1)
        text.append(label + "┤", "grey50")
        for column in range(plot_width):
            bits = cells[row][column]
            text.append(chr(BRAILLE_BASE + bits) if bits else " ", colours[row][column] or "")
        text.append("\n")
    if x_range is None:
        axis = f"-{window_s:.0f} s".ljust(plot_width - 3) + "0 s"
    else:
        right = f"{x_range[1]:g} {x_unit}"
        axis = f"{x_range[0]:g} {x_unit}".ljust(plot_width - len(right)) + right
    text.append(" " * LABEL_COLUMNS + axis, "grey50")
    return text


class Plot(Widget):
    DEFAULT_CSS = """
    Plot { height: 8; border: round $primary; }
    """

    def __init__(self, title: str, series_source, window_s: float = 10.0,
                 y_range: tuple[float, float] | None = None, **kwargs) -> None:
        """series_source() -> [(name, points, colour or None)]"""
        super().__init__(**kwargs)
        self.border_title = title
        self.series_source = series_source
        self.window_s = window_s
        self.y_range = y_range

    def render(self) -> Text:
        return render_plot(self.series_source(), self.size.width, self.size.height,
                           self.window_s, y_range=self.y_range)
