"""Cells typed by users: "X,Y" -> (x, y), checked against a maze size, with a clear error."""
from __future__ import annotations


def parse_cell(text: str, width: int | None = None, height: int | None = None) -> tuple[int, int]:
    """'3,2' -> (3, 2). ValueError says what is wrong: not two whole numbers, or (with a size)
    outside the width x height maze."""
    parts = text.replace(" ", "").split(",")
    if len(parts) != 2 or not all(part.isdigit() for part in parts):
        raise ValueError(f"{text!r} is not a cell: expected X,Y (two whole numbers, e.g. 3,2)")
    x, y = int(parts[0]), int(parts[1])
    if width is not None and height is not None and not (x < width and y < height):
        raise ValueError(f"({x},{y}) is outside the {width}x{height} maze")
    return x, y
