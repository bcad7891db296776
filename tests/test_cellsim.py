"""Cell-level simulation of the contest strategy on the corpus, real (when the real tier is
there, tests/maze_tiers.py), built-in and random mazes."""
from __future__ import annotations

import pytest
from hypothesis import given, settings, strategies as st

from emulator.cellsim import MoveThroughWallError, simulate
from emulator.maze import Direction, builtin_names, load_maze
from emulator.maze.generator import random_walls_maze
from emulator.maze.validate import shortest_path_cells
from emulator.planners import FloodFill
from emulator.planners import strategy as strategy_module
from maze_tiers import maze_cases, real_cases
from test_planners_floodfill import reference_distances


@pytest.mark.parametrize("name", builtin_names())
@pytest.mark.parametrize("algorithm", ["floodfill", "dfs"])
def test_builtin_mazes_are_solved_proven_and_speed_run_is_optimal(name, algorithm):
    maze = load_maze(name)
    result = simulate(maze, algorithm)
    assert result.reached_goal and result.returned_to_start and result.proven
    assert result.phases["speed_run"].cells == result.optimal_cells == shortest_path_cells(maze)


@pytest.mark.parametrize("maze_spec", maze_cases())
def test_every_corpus_and_classic_maze_both_algorithms(maze_spec):
    maze = load_maze(maze_spec)
    for algorithm in ("floodfill", "dfs"):
        result = simulate(maze, algorithm)
        assert result.reached_goal and result.returned_to_start and result.proven, algorithm
        assert result.phases["speed_run"].cells == result.optimal_cells, algorithm
        assert result.phases["search"].cells >= result.optimal_cells


@pytest.mark.parametrize("path", real_cases("halfsize") + real_cases("training"))
def test_half_size_and_training_mazes_reach_their_goals_and_return(path):
    maze = load_maze(path)
    solvable = shortest_path_cells(maze) is not None
    result = simulate(maze, "floodfill")
    assert result.reached_goal == solvable and result.returned_to_start, path.name
    if solvable:
        assert result.phases["speed_run"].cells == result.optimal_cells, path.name


def test_target_override_and_no_explore_paper_runs():
    maze = load_maze("paper-4x4")
    result = simulate(maze, "dfs", target=(3, 0), explore=False)
    assert result.phases["explore"].cells == 0 and result.reached_goal
    assert result.optimal_cells == 5 and result.phases["search"].cells > 5


def test_a_move_through_a_wall_is_caught(monkeypatch):
    maze = load_maze("paper-4x4")
    monkeypatch.setattr(strategy_module, "choose_next_direction", lambda *args, **kw: 1)
    with pytest.raises(MoveThroughWallError, match=r"moved E from \(0,0\)"):
        simulate(maze, "floodfill")


class CheckedFlood(FloodFill):
    """FloodFill whose every result is compared with an independent BFS of the known map."""

    checked = 0

    def flood(self, known_map, goal_cells, unknown_is_wall=False):
        super().flood(known_map, goal_cells, unknown_is_wall)
        assert self.dist == reference_distances(known_map, goal_cells, unknown_is_wall)
        CheckedFlood.checked += 1


@settings(max_examples=60, deadline=None)
@given(width=st.integers(2, 10), height=st.integers(2, 10), seed=st.integers(0, 10**6),
       share=st.floats(0, 0.6), algorithm=st.sampled_from(["floodfill", "dfs"]))
def test_random_mazes_never_break_an_invariant(monkeypatch_session, width, height, seed, share,
                                                algorithm):
    maze = random_walls_maze(width, height, seed, share,
                             goal=(seed % width, (seed // width) % height))
    maze.start = ((seed // 7) % width, (seed // 11) % height)  # any start cell, any heading
    maze.start_heading = Direction((seed // 13) % 4)
    floods_checked = CheckedFlood.checked
    result = simulate(maze, algorithm)  # raises on a move through a wall
    floods = sum(stats.floods for stats in result.phases.values())
    assert CheckedFlood.checked - floods_checked == floods  # every flood was verified and counted
    optimal = shortest_path_cells(maze)
    assert result.reached_goal == (optimal is not None)
    assert result.returned_to_start
    if result.reached_goal and result.proven:
        assert result.phases["speed_run"].cells == optimal


@pytest.fixture(scope="module")
def monkeypatch_session():
    patcher = pytest.MonkeyPatch()
    patcher.setattr(strategy_module, "FloodFill", CheckedFlood)
    yield patcher
    patcher.undo()
