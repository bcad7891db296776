"""The paper's six-state machine, the current state highlighted, and the run phase."""
from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from groundstation.tui.model import STATE_NAMES, RobotView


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
        for name in STATE_NAMES:
            if name == current:
                text.append(f"▶ {name}\n", "bold black on bright_green")
            else:
                text.append(f"  {name}\n", "grey58")
        text.append(f"phase {self.view.phase_name()}", "bold")
        return text

    def get_content_height(self, container, viewport, width) -> int:
        return len(STATE_NAMES) + 1
