"""Planners driven one cell at a time: flood fill, DFS backtracking and the contest strategy.

The API (mirrored by the firmware) is documented in docs/PLANNERS.md.
"""
from emulator.planners.dfs import DfsExplorer, DfsState
from emulator.planners.floodfill import FloodFill, choose_next_direction, unreachable_for
from emulator.planners.known_map import DIRECTION_NONE, KnownMap, sensed_sides_mask
from emulator.planners.strategy import (
    ALGORITHM_DFS, ALGORITHM_FLOODFILL, ALGORITHM_NAMES, ContestStrategy, Phase, speed_run_path,
)

__all__ = [
    "ALGORITHM_DFS", "ALGORITHM_FLOODFILL", "ALGORITHM_NAMES", "ContestStrategy", "DIRECTION_NONE",
    "DfsExplorer", "DfsState", "FloodFill", "KnownMap", "Phase", "choose_next_direction",
    "sensed_sides_mask", "speed_run_path", "unreachable_for",
]
