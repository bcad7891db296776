"""A small dialog asking for the target cell of an exploration ("X,Y", empty = the goal area)."""
from __future__ import annotations

from emulator.maze.cells import parse_cell
from textual.app import ComposeResult
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Input, Label

from groundstation.tui.widgets.estop_input import EstopInput


def parse_target(text: str, width: int, height: int) -> tuple[int, int] | None:
    """'3,2' -> (3, 2); '' -> None (the maze goal); raises ValueError saying what is wrong."""
    text = text.strip()
    return parse_cell(text, width, height) if text else None


class TargetDialog(ModalScreen):
    DEFAULT_CSS = """
    TargetDialog { align: center middle; }
    TargetDialog > Vertical { width: 50; height: auto; border: thick $primary; padding: 1 2;
                              background: $surface; }
    """
    BINDINGS = [("escape", "dismiss_unchanged", "Cancel")]

    def __init__(self, width: int, height: int) -> None:
        super().__init__()
        self.maze_width, self.maze_height = width, height

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label("Target cell X,Y (empty: the maze goal)")
            yield EstopInput(placeholder="e.g. 3,2", id="target-input")
            yield Label("", id="target-error")

    def on_input_submitted(self, event: Input.Submitted) -> None:
        try:
            target = parse_target(event.value, self.maze_width, self.maze_height)
        except ValueError as error:
            self.query_one("#target-error", Label).update(str(error))
            return
        self.dismiss(target)

    def action_dismiss_unchanged(self) -> None:
        self.dismiss(None)
