"""The help screen (`?`, F1): every key of the app and every command of the palette."""
from __future__ import annotations

from rich.table import Table
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Static

KEY_NAMES = {"space": "space", "plus": "+", "minus": "-", "question_mark": "?",
             "right_square_bracket": "]", "left_square_bracket": "[", "escape": "Esc"}
PALETTE_KEY = "ctrl+p"


def key_text(key: str) -> str:
    return KEY_NAMES.get(key, key)


def textual_keys() -> list:
    """Textual's own keys (quit, focus, copy), those with a description."""
    from textual.app import App
    from textual.screen import Screen
    return [binding for binding in (*App.BINDINGS, *Screen.BINDINGS)
            if getattr(binding, "description", "")]


def help_table(bindings, commands) -> Table:
    """Keys (what they do, where they work) and the palette's commands, one table."""
    table = Table(box=None, padding=(0, 2), show_header=True, header_style="bold")
    table.add_column("key", style="bold bright_yellow", no_wrap=True)
    table.add_column("does")
    for binding in bindings:
        table.add_row(key_text(binding.key), binding.description)
    for binding in textual_keys():
        table.add_row(binding.key, binding.description)
    table.add_row(PALETTE_KEY, "the command palette: every command below, by name")
    table.add_row("Esc", "close this help; on the Params tab, leave the editor")
    table.add_row("click", "on a cell of the Run tab's maze: the next exploration's target "
                  "(marked T; e or d explores to it, a second click goes back to the goal)")
    table.add_row("", "")
    table.add_row("[bold]palette command[/]", "[bold]does[/]")
    for text, help_text, _action in commands:
        table.add_row(text, help_text, style="")
    return table


class HelpScreen(ModalScreen):
    DEFAULT_CSS = """
    HelpScreen { align: center middle; }
    HelpScreen > VerticalScroll { width: 90%; max-width: 100; height: 90%;
                                  border: round $primary; background: $surface; padding: 0 1; }
    """
    BINDINGS = [Binding("escape,question_mark,f1,q", "dismiss", "Close help")]

    def __init__(self, bindings, commands) -> None:
        super().__init__()
        self.table = help_table(bindings, commands)

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="help") as scroll:
            scroll.border_title = "Keys and commands (Esc closes)"
            yield Static(self.table, id="help-table")

    def action_dismiss(self) -> None:
        self.dismiss()
