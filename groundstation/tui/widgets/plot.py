"""A line plot of the last few seconds drawn in braille dots (2x4 dots per character).

Our own small renderer (no plotting dependency): the y range fits the data (or a fixed range),
the x axis runs from -window to 0 s, each series has a colour and a legend entry. Series in
different units get separate axes (left and right, each with its own range and unit label).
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


def _series_unit(series) -> str | None:
    return series[3] if len(series) > 3 else None


def _axis_range(values, fixed):
    if fixed is not None:
        low, high = fixed
    elif values:
        low, high = min(values), max(values)
    else:
        low, high = 0.0, 1.0
    if high - low < 1e-9:
        low, high = low - 1.0, high + 1.0
    return low, high


def _axis_label(row: int, rows: int, low: float, high: float, unit: str | None) -> str:
    """The axis's column at one row: its top and bottom values, its unit in the middle."""
    if row == 0:
        return f"{high:.0f}"
    if row == rows - 1:
        return f"{low:.0f}"
    if unit and row == rows // 2:
        return unit
    return ""


def render_plot(series_list, width: int, height: int, window_s: float, title: str = "",
                y_range: tuple[float, float] | None = None,
                x_range: tuple[float, float] | None = None, x_unit: str = "s",
                y_unit: str | None = None, x_label: str | None = None) -> Text:
    """series_list: [(name, points [(x, value)], colour or None[, unit])]. Without x_range the x
    axis is time: the last window_s seconds up to the newest point.

    Series of different units never share a scale: the first unit is the left axis, every
    series of another unit is drawn on the right axis with its own range (its labels on the
    right, `(right)` in the legend). `y_unit` names the left axis when the series carry no unit;
    `x_label` names the x axis (default: its unit)."""
    units = list(dict.fromkeys(_series_unit(s) for s in series_list if _series_unit(s)))
    left_unit = units[0] if units else y_unit
    right_unit = units[1] if len(units) > 1 else None
    on_right = [right_unit is not None and _series_unit(s) not in (None, left_unit)
                for s in series_list]
    right_columns = LABEL_COLUMNS if right_unit else 0
    plot_width = max(4, width - LABEL_COLUMNS - right_columns)
    plot_height = max(2, height - 2)
    dots_x, dots_y = plot_width * 2, plot_height * 4
    newest = max((points[-1][0] for _, points, *_ in series_list if points), default=0.0)
    if x_range is not None:
        newest, window_s = x_range[1], x_range[1] - x_range[0]
    ranges = [_axis_range([v for s, right in zip(series_list, on_right) if right is side
                           for _, v in s[1]], y_range if not side else None)
              for side in (False, True)]
    cells = [[0] * plot_width for _ in range(plot_height)]
    colours = [[None] * plot_width for _ in range(plot_height)]
    for index, (series, right) in enumerate(zip(series_list, on_right)):
        _, points, colour = series[:3]
        colour = colour or COLOURS[index % len(COLOURS)]
        low, high = ranges[right]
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
    for index, (series, right) in enumerate(zip(series_list, on_right)):
        text.append("━ ", series[2] or COLOURS[index % len(COLOURS)])
        unit = _series_unit(series)
        where = f" ({unit}, right)" if right else (f" ({unit})" if unit and right_unit else "")
        text.append(f"{series[0]}{where}  ", "grey70")
    text.append("\n")
    for row in range(plot_height):
        label = _axis_label(row, plot_height, *ranges[False], left_unit)
        text.append(f"{label:>{LABEL_COLUMNS - 1}.{LABEL_COLUMNS - 1}}┤", "grey50")
        for column in range(plot_width):
            bits = cells[row][column]
            text.append(chr(BRAILLE_BASE + bits) if bits else " ", colours[row][column] or "")
        if right_unit:
            label = _axis_label(row, plot_height, *ranges[True], right_unit)
            text.append(f"├{label:<{LABEL_COLUMNS - 1}.{LABEL_COLUMNS - 1}}", "grey50")
        text.append("\n")
    if x_range is None:
        axis = f"-{window_s:.0f} s".ljust(plot_width - 3) + "0 s"
    else:
        right = f"{x_range[1]:g} {x_unit}"
        axis = f"{x_range[0]:g} {x_unit}".ljust(plot_width - len(right)) + right
    if x_label:
        middle = max(0, (len(axis) - len(x_label)) // 2)
        if axis[middle:middle + len(x_label) + 2].strip() == "":
            axis = axis[:middle] + x_label + axis[middle + len(x_label):]
    text.append(" " * LABEL_COLUMNS + axis, "grey50")
    return text


class Plot(Widget):
    DEFAULT_CSS = """
    Plot { height: 8; border: round $primary; }
    """

    def __init__(self, title: str, series_source, window_s: float = 10.0,
                 y_range: tuple[float, float] | None = None, y_unit: str | None = None,
                 **kwargs) -> None:
        """series_source() -> [(name, points, colour or None[, unit])]"""
        super().__init__(**kwargs)
        self.border_title = title
        self.series_source = series_source
        self.window_s = window_s
        self.y_range = y_range
        self.y_unit = y_unit

    def render(self) -> Text:
        return render_plot(self.series_source(), self.size.width, self.size.height,
                           self.window_s, y_range=self.y_range, y_unit=self.y_unit,
                           x_label="time")
