"""Maze model, file formats, built-in mazes and generators."""
from emulator.maze.model import Direction, Maze, WALL_BIT, STEP

__all__ = ["Direction", "Maze", "WALL_BIT", "STEP"]
