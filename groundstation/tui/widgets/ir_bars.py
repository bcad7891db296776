"""The four IR readings as bars, with the wall thresholds marked; on a short terminal two
sensors share a line (L and FL, FR and R), so that the Events panel below keeps its lines."""
from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from groundstation.tui.model import RobotView

NAMES = ("L ", "FL", "FR", "R ")
FULL_SCALE_ADC = 1023
BAR_LABELS_COLUMNS = 8        # "FL " before a bar, " 1023" after it


class IrBars(Widget):
    DEFAULT_CSS = """
    IrBars { height: auto; border: round $primary; padding: 0 1; }
    """

    def __init__(self, view: RobotView, thresholds_adc=lambda: (None,) * 4, **kwargs) -> None:
        super().__init__(**kwargs)
        self.view = view
        self.thresholds_adc = thresholds_adc
        self.border_title = "IR sensors (adc)"

    def paired(self) -> bool:
        """Two sensors a line on a short terminal (the screen's class -short, app.py)."""
        return self.screen.has_class("-short")

    def get_content_height(self, container, viewport, width) -> int:
        return 2 if self.paired() else 4

    def render(self) -> Text:
        readings = self.view.telemetry.ir_raw if self.view.telemetry else (0, 0, 0, 0)
        per_line = 2 if self.paired() else 1
        columns = max(1, self.content_size.width) // per_line
        width = max(4, columns - BAR_LABELS_COLUMNS - (1 if per_line > 1 else 0))
        text = Text(no_wrap=True)
        for i, (name, raw) in enumerate(zip(NAMES, readings)):
            if i % per_line:
                text.append(" ")
            text.append(f"{name} ")
            self._bar(text, width, raw, self.thresholds_adc()[i])
            text.append(f" {raw:>4}")
            if i % per_line == per_line - 1 and i < 3:
                text.append("\n")
        return text

    @staticmethod
    def _bar(text: Text, width: int, raw: int, threshold) -> None:
        filled = round(width * min(raw, FULL_SCALE_ADC) / FULL_SCALE_ADC)
        mark = None if threshold is None else round(width * threshold / FULL_SCALE_ADC)
        for column in range(width):
            if column == mark:
                text.append("┃", "bold red")
            elif column < filled:
                text.append("█", "green" if mark is None or column < mark else "yellow")
            else:
                text.append("░", "grey23")
