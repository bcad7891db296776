"""One line under the header: the run's phase, elapsed time and progress, or how it ended
(RunProgress, folded from the board's events), then the last command's reply."""
from __future__ import annotations

from rich.text import Text
from textual.widget import Widget


class RunStatus(Widget):
    DEFAULT_CSS = """
    RunStatus { height: 1; padding: 0 1; background: $boost; }
    """

    def __init__(self, view, **kwargs) -> None:
        super().__init__(**kwargs)
        self.view = view
        self.reply = ""

    def set_reply(self, text: str) -> None:
        self.reply = text
        self.refresh()

    def render(self) -> Text:
        text = Text(no_wrap=True, overflow="ellipsis")
        run = self.view.run
        style = "bold green" if run.running else ("bold red" if "FAIL" in run.outcome
                                                  or "STOP" in run.outcome else "bold")
        text.append(self.view.run_text(), style)
        if self.reply:
            text.append("  |  ", "grey50")
            text.append(self.reply, "grey70")
        return text
