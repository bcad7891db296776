"""Generated and built-in mazes: valid contest mazes, reproducible, the paper's 4x4 targets."""
from __future__ import annotations

import pytest
from hypothesis import given, settings, strategies as st

from emulator.cellsim import simulate
from emulator.maze import Direction, contest_problems, generate_maze, load_maze
from emulator.maze.validate import distances_from, shortest_path_cells, wall_follower_cells
from tests.conftest import examples

PAPER_TARGETS = [(0, 3), (3, 0), (1, 2), (2, 0), (3, 3)]


@settings(max_examples=examples(40), deadline=None)
@given(size=st.integers(5, 32), seed=st.integers(0, 10**6))
def test_generated_mazes_keep_every_contest_rule(size, seed):
    maze = generate_maze(size, seed)
    assert contest_problems(maze) == []
    # the same rules, spelled out
    assert [d for d in Direction if not maze.has_wall(0, 0, d)] == [Direction.N]
    assert len(distances_from(maze, [(0, 0)])) == size * size
    expected_goal = 4 if size % 2 == 0 else 1
    assert len(maze.goal) == expected_goal
    shortest = shortest_path_cells(maze)
    for hand in ("left", "right"):
        follower = wall_follower_cells(maze, hand)
        assert follower is None or follower > shortest


def test_generation_is_deterministic_and_seed_dependent():
    assert generate_maze(16, 7) == generate_maze(16, 7)
    assert generate_maze(16, 7) != generate_maze(16, 8)


def test_builtin_generated_mazes_are_what_the_generator_makes():
    for seed in (1, 2, 3):
        assert load_maze(f"generated-16x16-{seed}") == generate_maze(16, seed)


def test_generator_rejects_sizes_outside_the_range():
    for size in (3, 33):
        with pytest.raises(ValueError, match="outside"):
            generate_maze(size, 0)


def test_paper_maze_reaches_all_five_targets_and_makes_dfs_backtrack():
    maze = load_maze("paper-4x4")
    assert (maze.width, maze.height, maze.start) == (4, 4, (0, 0))
    assert maze.has_wall(0, 0, Direction.E)
    backtracked = 0
    for target in PAPER_TARGETS:
        assert (0, 0) in distances_from(maze, [target])
        for algorithm in ("floodfill", "dfs"):
            result = simulate(maze, algorithm, target, explore=False)
            assert result.reached_goal and result.returned_to_start
        dfs = simulate(maze, "dfs", target, explore=False)
        backtracked += dfs.phases["search"].cells > dfs.optimal_cells
    assert backtracked >= 2  # dead ends that DFS has to back out of
