"""The four IR readings as bars, with the wall thresholds marked."""
from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from groundstation.tui.model import RobotView

NAMES = ("L ", "FL", "FR", "R ")
FULL_SCALE_ADC = 1023


class IrBars(Widget):
    DEFAULT_CSS = """
    IrBars { height: auto; border: round $primary; padding: 0 1; }
    """

    def __init__(self, view: RobotView, thresholds_adc=lambda: (None,) * 4, **kwargs) -> None:
        super().__init__(**kwargs)
        self.view = view
        self.thresholds_adc = thresholds_adc
        self.border_title = "IR sensors (adc)"

    def get_content_height(self, container, viewport, width) -> int:
        return 4

    def render(self) -> Text:
        width = max(10, self.size.width - 12)
        text = Text(no_wrap=True)
        readings = self.view.telemetry.ir_raw if self.view.telemetry else (0, 0, 0, 0)
        for i, (name, raw) in enumerate(zip(NAMES, readings)):
            filled = round(width * min(raw, FULL_SCALE_ADC) / FULL_SCALE_ADC)
            threshold = self.thresholds_adc()[i]
            mark = None if threshold is None else round(width * threshold / FULL_SCALE_ADC)
            text.append(f"{name} ")
            for column in range(width):
                if column == mark:
                    text.append("┃", "bold red")
                elif column < filled:
                    text.append("█", "green" if mark is None or column < mark else "yellow")
                else:
                    text.append("░", "grey23")
            text.append(f" {raw:>4}\n" if i < 3 else f" {raw:>4}")
        return text
