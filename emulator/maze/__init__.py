"""Maze model, file formats (text, mms num, binary .MAZ), built-in mazes, generator, checks.

Everything that takes a maze calls `load_maze(name_or_path)`.
"""
from emulator.maze.errors import MazeError, MazeFormatError, MazeNotFoundError
from emulator.maze.generator import generate_maze
from emulator.maze.library import FORMATS, builtin_names, load_maze, maze_bytes, read_maze_file
from emulator.maze.model import STEP, WALL_BIT, Direction, Maze, centre_goal
from emulator.maze.text_format import format_text, parse_text
from emulator.maze.validate import MazeUnsolvableError, check_solvable, contest_problems

__all__ = [
    "FORMATS", "Direction", "Maze", "MazeError", "MazeFormatError", "MazeNotFoundError",
    "MazeUnsolvableError", "STEP", "WALL_BIT", "builtin_names", "centre_goal", "check_solvable",
    "contest_problems", "format_text", "generate_maze", "load_maze", "maze_bytes", "parse_text",
    "read_maze_file",
]
