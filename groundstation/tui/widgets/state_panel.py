"""The paper's six-state machine, the current state highlighted, and the run phase.

The states flow over as many lines as the panel's width needs (three at 40 columns), and the
phase is in the panel's title, so that the panels below keep their room on a small terminal."""
from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from groundstation.tui.model import STATE_NAMES, RobotView

GAP = 2


def state_lines(width: int) -> list[list[str]]:
    """STATE_NAMES in order, as many to a line as fit in `width` columns (each name + marker)."""
    lines: list[list[str]] = [[]]
    used = 0
    for name in STATE_NAMES:
        needed = len(name) + 2 + (GAP if lines[-1] else 0)
        if lines[-1] and used + needed > width:
            lines.append([])
            used, needed = 0, len(name) + 2
        lines[-1].append(name)
        used += needed
    return lines


class StatePanel(Widget):
    DEFAULT_CSS = """
    StatePanel { height: auto; border: round $primary; padding: 0 1; }
    """

    def __init__(self, view: RobotView, **kwargs) -> None:
        super().__init__(**kwargs)
        self.view = view
        self.border_title = "State machine"

    def render(self) -> Text:
        current = self.view.state_name()
        text = Text(no_wrap=True)
        for line in state_lines(max(1, self.content_size.width)):
            for i, name in enumerate(line):
                if i:
                    text.append(" " * GAP)
                if name == current:
                    text.append(f"▶ {name}", "bold black on bright_green")
                else:
                    text.append(f"  {name}", "grey58")
            text.append("\n")
        text.rstrip()
        self.border_title = f"State machine · phase {self.view.phase_name()}"
        return text

    def get_content_height(self, container, viewport, width) -> int:
        return len(state_lines(max(1, width)))
