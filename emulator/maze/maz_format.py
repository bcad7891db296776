"""The 256-byte binary .MAZ format: 16x16 cells, x-major (byte = x * 16 + y), bit0 N, bit1 E,
bit2 S, bit3 W."""
from __future__ import annotations

from emulator.maze.cell_walls_check import maze_from_cell_walls
from emulator.maze.errors import MazeFormatError
from emulator.maze.model import Maze

MAZ_SIDE_CELLS = 16
MAZ_SIZE_BYTES = MAZ_SIDE_CELLS * MAZ_SIDE_CELLS


def parse_maz(data: bytes, source: str = "<maz>") -> Maze:
    if len(data) != MAZ_SIZE_BYTES:
        raise MazeFormatError(source, f"a .MAZ file has {MAZ_SIZE_BYTES} bytes, this one has "
                              f"{len(data)}")
    walls = {}
    for offset, byte in enumerate(data):
        if byte & 0xF0:
            raise MazeFormatError(source, f"byte {offset} (cell ({offset // 16}, {offset % 16})) "
                                  f"is 0x{byte:02x}: only the low 4 bits are walls")
        walls[(offset // MAZ_SIDE_CELLS, offset % MAZ_SIDE_CELLS)] = byte

    def where(cell):
        if cell is None:
            return 0, 0, ""
        return 0, 0, f"byte {cell[0] * MAZ_SIDE_CELLS + cell[1]} (cell {cell})"

    maze = maze_from_cell_walls(MAZ_SIDE_CELLS, MAZ_SIDE_CELLS, walls, where, source)
    maze.start_marked = maze.goal_marked = False
    return maze


def format_maz(maze: Maze) -> bytes:
    if (maze.width, maze.height) != (MAZ_SIDE_CELLS, MAZ_SIDE_CELLS):
        raise ValueError(f".MAZ holds only 16x16 mazes, this one is {maze.width}x{maze.height}")
    return bytes(maze.cell_walls(x, y) for x in range(16) for y in range(16))
