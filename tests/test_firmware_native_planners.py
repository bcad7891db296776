"""Differential tests: the firmware's C++ planners (native build) against the Python planners.

Flood distances on hypothesis-generated wall maps and for every goal area size on the maps with
the largest BFS frontiers, and move-by-move equality of the contest strategy (flood fill and DFS,
with and without exploration) on generated mazes, on the corpus and, when the real maze tier is
there (tests/maze_tiers.py), on contest mazes."""
from __future__ import annotations

import random
import shutil

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from emulator.maze import generate_maze, load_maze
from emulator.planners.dfs import DfsExplorer
from emulator.planners.floodfill import FloodFill, choose_next_direction
from emulator.planners.known_map import DIRECTION_NONE, DX, DY, KnownMap, sensed_sides_mask
from emulator.planners.strategy import ContestStrategy

from maze_tiers import maze_cases
from tests.conftest import require_tools

REAL_SAMPLE = 12  # the first classic mazes of the real tier

pytestmark = pytest.mark.timeout(300)


@pytest.fixture(scope="module")
def fw():
    require_tools("g++", "make")
    from tests import firmware_native
    return firmware_native.load()


def random_known_map(rng: random.Random, width: int, height: int, wall_density: float,
                     known_density: float) -> KnownMap:
    known = KnownMap(width, height)
    for y in range(height):
        for x in range(width):
            for d in (1, 2):  # E and N sides; set_wall writes the twin
                nx, ny = x + DX[d], y + DY[d]
                if known.in_bounds(nx, ny) and rng.random() < known_density:
                    known.set_wall(x, y, d, rng.random() < wall_density)
    return known


def goal_rect_of(cells: list[int], width: int):
    xs = [c % width for c in cells]
    ys = [c // width for c in cells]
    rect = (min(xs), min(ys), max(xs) - min(xs) + 1, max(ys) - min(ys) + 1)
    assert rect[2] * rect[3] == len(set(cells)), "goal cells are not a rectangle"
    return rect


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 2**32 - 1), width=st.integers(1, 16), height=st.integers(1, 16),
       wall_density=st.floats(0.0, 0.6), known_density=st.floats(0.0, 1.0),
       unknown_is_wall=st.booleans(), goal=st.data())
def test_flood_distances_equal_python(fw, seed, width, height, wall_density, known_density,
                                      unknown_is_wall, goal):
    rng = random.Random(seed)
    known = random_known_map(rng, width, height, wall_density, known_density)
    gx = goal.draw(st.integers(0, width - 1))
    gy = goal.draw(st.integers(0, height - 1))
    gw = goal.draw(st.integers(1, width - gx))
    gh = goal.draw(st.integers(1, height - gy))
    goal_cells = [y * width + x for y in range(gy, gy + gh) for x in range(gx, gx + gw)]
    python = FloodFill(width, height)
    python.flood(known, goal_cells, unknown_is_wall)
    native_dist = fw.flood(bytes(known.cells), width, height, (gx, gy, gw, gh), unknown_is_wall)
    assert native_dist == python.dist
    for _ in range(8):
        x, y, heading = rng.randrange(width), rng.randrange(height), rng.randrange(4)
        assert fw.choose_next_direction(bytes(known.cells), width, height, native_dist, x, y, heading,
                                        unknown_is_wall) == \
            choose_next_direction(known, python.dist, x, y, heading, unknown_is_wall)


def comb_map(width: int, height: int) -> KnownMap:
    """Vertical corridors joined only along the south row, every side known: long, wide BFS
    frontiers (the old 64-slot queue overflowed here)."""
    known = KnownMap(width, height)
    for y in range(height):
        for x in range(width):
            for d in (0, 1):  # N and E; set_wall writes the twin
                if known.in_bounds(x + DX[d], y + DY[d]):
                    known.set_wall(x, y, d, d == 1 and y >= 1)
    return known


@pytest.mark.parametrize("unknown_is_wall", [False, True])
def test_flood_of_every_goal_area_equals_python(fw, unknown_is_wall):
    """Every goal rectangle the parameters allow on a 16x16 maze (1x1 to 16x16, at the corners
    and in the middle), on the unknown maze and on the comb: the firmware queues each cell once
    (256 slots, the goal rectangle's edge cells as sources) and must give exactly Python's
    distances."""
    width = height = 16
    maps = {"unknown": KnownMap(width, height), "comb": comb_map(width, height)}
    areas = [(x, y, w, h) for w in (1, 2, 3, 8, 15, 16) for h in (1, 2, 7, 16)
             for x, y in ((0, 0), (width - w, height - h), ((width - w) // 2, (height - h) // 2))]
    longest = 0
    for name, known in maps.items():
        for gx, gy, gw, gh in areas:
            goal = [y * width + x for y in range(gy, gy + gh) for x in range(gx, gx + gw)]
            python = FloodFill(width, height)
            python.flood(known, goal, unknown_is_wall)
            native = fw.flood(bytes(known.cells), width, height, (gx, gy, gw, gh), unknown_is_wall)
            assert native == python.dist, f"{name} maze, goal {(gx, gy, gw, gh)}"
            longest = max(longest, max(value for value in python.dist if value != python.unreachable))
    assert longest >= 30, "the comb's floods must reach far beyond the goal (else this tests little)"
    # an empty goal (the parameters' goal outside a smaller maze) reaches nothing, as in Python
    python = FloodFill(width, height)
    python.flood(maps["unknown"], [], unknown_is_wall)
    assert fw.flood(bytes(maps["unknown"].cells), width, height, (3, 0, 0, 0), unknown_is_wall) == python.dist


def run_both(fw, maze, algorithm: int, explore: bool, target=None, start_heading=None):
    """Drive the Python and the C++ strategy with the same sensed walls; compare each move."""
    width, height = maze.width, maze.height
    goal_cells = [target[1] * width + target[0]] if target else maze.goal_indices()
    x, y = maze.start
    heading = int(maze.start_heading) if start_heading is None else start_heading
    python = ContestStrategy(width, height, x, y, goal_cells, algorithm, explore, heading)
    fw.strategy_init(width, height, (x, y), goal_rect_of(goal_cells, width), algorithm, explore, heading)
    seen = 0x0F
    moves = []
    for step in range(40 * width * height):
        seen |= sensed_sides_mask(heading)
        walls = maze.cell_walls(x, y) & seen
        expected = python.step(x, y, heading, seen, walls)
        got = fw.strategy_step(x, y, heading, seen, walls)
        info = fw.strategy_info()
        assert got == expected, f"move {step} at ({x},{y}) heading {heading}: C++ {got}, Python {expected}"
        assert info["phase"] == int(python.phase)
        assert info["reached_goal"] == python.reached_goal and info["proven"] == python.proven
        if expected == DIRECTION_NONE:
            break
        assert not maze.has_wall(x, y, expected)
        moves.append(expected)
        heading = expected
        x, y = x + DX[heading], y + DY[heading]
        seen = 0
    cells = width * height
    assert fw.strategy_cells(cells) == bytes(python.known_map.cells)
    assert fw.strategy_dist(cells) == list(python.flood.dist)
    assert fw.strategy_info()["flood_counts"] == python.flood_counts
    assert fw.strategy_info()["speed_run_length"] == len(python.speed_run_directions)
    return moves


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(size=st.integers(4, 16), seed=st.integers(0, 10_000), algorithm=st.sampled_from([0, 1]),
       explore=st.booleans())
def test_strategy_moves_equal_python_on_generated_mazes(fw, size, seed, algorithm, explore):
    maze = generate_maze(size, seed)
    moves = run_both(fw, maze, algorithm, explore)
    assert moves


@pytest.mark.parametrize("target", [(0, 3), (3, 0), (1, 2), (2, 0), (3, 3)])
@pytest.mark.parametrize("algorithm", [0, 1])
def test_strategy_moves_equal_python_on_paper_targets(fw, target, algorithm):
    maze = load_maze("paper-4x4")
    run_both(fw, maze, algorithm, explore=False, target=target)
    run_both(fw, maze, algorithm, explore=True, target=target)


@pytest.mark.parametrize("algorithm", [0, 1])
def test_strategy_moves_equal_python_when_the_start_faces_a_dead_end(fw, algorithm):
    """paper-4x4's start cell is open only to the north: facing south, the DFS's only way out is
    back, which it may take only while its stack is empty (Python's select_direction)."""
    maze = load_maze("paper-4x4")
    moves = run_both(fw, maze, algorithm, explore=True, start_heading=2)
    assert moves and moves[0] == 0, "the first move leaves the dead end northwards"


@pytest.mark.parametrize("maze_spec", maze_cases(real_limit=REAL_SAMPLE))
@pytest.mark.parametrize("algorithm", [0, 1])
def test_strategy_moves_equal_python_on_corpus_and_real_mazes(fw, maze_spec, algorithm):
    maze = load_maze(maze_spec)
    if maze.width > 16 or maze.height > 16:
        pytest.skip("the firmware holds mazes up to 16x16")
    run_both(fw, maze, algorithm, explore=True)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(size=st.integers(2, 16), seed=st.integers(0, 10_000))
def test_dfs_explorer_states_equal_python(fw, size, seed):
    maze = generate_maze(max(size, 4), seed)
    width, height = maze.width, maze.height
    goal_cells = maze.goal_indices()
    known = KnownMap(width, height)
    python = DfsExplorer(known, goal_cells)
    fw.dfs_init(width, height, goal_rect_of(goal_cells, width))
    x, y = maze.start
    heading = int(maze.start_heading)
    for _ in range(8 * width * height):
        seen = sensed_sides_mask(heading)
        walls = maze.cell_walls(x, y) & seen
        expected = python.step(x, y, heading, seen, walls)
        assert fw.dfs_step(x, y, heading, seen, walls) == expected
        assert fw.dfs_state() == int(python.state)
        if expected == DIRECTION_NONE:
            break
        heading = expected
        x, y = x + DX[heading], y + DY[heading]
