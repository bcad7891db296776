"""Errors raised while reading or checking mazes; each names where the problem is."""
from __future__ import annotations


class MazeError(Exception):
    """Any maze problem the user can fix (bad file, unknown name, unsolvable maze)."""


class MazeFormatError(MazeError):
    """A file that does not parse: `source:line:column: message` (line/column 1-based, 0 = n/a)."""

    def __init__(self, source: str, message: str, line: int = 0, column: int = 0) -> None:
        self.source = source
        self.line = line
        self.column = column
        self.message = message
        where = source
        if line:
            where += f":{line}"
            if column:
                where += f":{column}"
        super().__init__(f"{where}: {message}")


class MazeNotFoundError(MazeError):
    """Neither a known maze name (built-in, corpus, mazefiles:) nor an existing file."""
