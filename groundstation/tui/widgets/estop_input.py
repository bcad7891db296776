"""A text box in which space stays the emergency stop.

Textual lets a focused Input take every printable key before the app's priority bindings, so in a
plain Input the space bar typed a space instead of stopping the robot. No value, distance list,
target or file name the TUI asks for needs a space, so this box gives the key back to the app.
"""
from __future__ import annotations

from textual.widgets import Input

ESTOP_KEY = "space"


class EstopInput(Input):
    def check_consume_key(self, key: str, character: str | None) -> bool:
        return key != ESTOP_KEY and super().check_consume_key(key, character)
