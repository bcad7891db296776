"""DFS backtracking: Left-Forward-Right priority, stack return, no finished branch revisited."""
from __future__ import annotations

from hypothesis import given, settings, strategies as st

from emulator.maze import Maze
from emulator.maze.generator import random_walls_maze
from emulator.maze.validate import distances_from
from emulator.planners import DIRECTION_NONE, DfsExplorer, DfsState, KnownMap, sensed_sides_mask
from emulator.planners.known_map import DX, DY
from tests.conftest import examples


def run_dfs(maze: Maze, goal: tuple[int, int]):
    """Drive a DfsExplorer cell by cell; return (moves, explorer, finished-branch violations)."""
    known = KnownMap(maze.width, maze.height)
    dfs = DfsExplorer(known, [goal[1] * maze.width + goal[0]])
    x, y, heading = 0, 0, 0
    moves, finished, violations = [], set(), []
    for _ in range(8 * maze.width * maze.height):
        seen = sensed_sides_mask(heading)
        direction = dfs.step(x, y, heading, seen, maze.cell_walls(x, y) & seen)
        if direction == DIRECTION_NONE:
            break
        assert not maze.has_wall(x, y, direction), "moved through a wall"
        if dfs.state == DfsState.DFS_BACKTRACK_TURN:
            finished.add((x, y))
        x, y, heading = x + DX[direction], y + DY[direction], direction
        if (x, y) in finished:
            violations.append((x, y))
        moves.append((direction, dfs.state))
    return moves, dfs, violations, (x, y)


def test_priority_is_left_then_forward_then_right():
    maze = Maze.bordered(3, 3)
    known = KnownMap(3, 3)
    dfs = DfsExplorer(known, [8])
    seen = sensed_sides_mask(0)
    # standing in the centre facing N, every side open and unvisited: left (W) first
    assert dfs.step(1, 1, 0, seen, maze.cell_walls(1, 1) & seen) == 3
    assert (dfs.depth, dfs.stack_x[0], dfs.stack_y[0], dfs.stack_heading[0]) == (1, 1, 1, 3)
    dfs2 = DfsExplorer(KnownMap(3, 3), [8])
    assert dfs2.step(1, 1, 0, seen, 0b1000) == 0  # left closed: forward
    dfs3 = DfsExplorer(KnownMap(3, 3), [8])
    assert dfs3.step(1, 1, 0, seen, 0b1001) == 1  # left and forward closed: right


def test_return_pops_the_stack_back_to_start():
    maze = load_paper()
    moves, dfs, violations, end = run_dfs(maze, (3, 0))
    states = [state for _, state in moves]
    assert DfsState.DFS_BACKTRACK_TURN in states  # (3,0) needs backing out of dead ends
    assert states[-1] == DfsState.DFS_RETURN_TURN and dfs.state == DfsState.DFS_DONE
    assert end == (0, 0) and dfs.depth == 0 and not violations
    pushes, pops = states.count(DfsState.DFS_TURN), states.count(DfsState.DFS_BACKTRACK_TURN)
    assert states.count(DfsState.DFS_RETURN_TURN) == pushes - pops  # the stack at the target


def load_paper() -> Maze:
    from emulator.maze import load_maze
    return load_maze("paper-4x4")


def test_unreachable_target_exhausts_the_maze_and_fails_at_start():
    maze = Maze.bordered(3, 3)
    maze.set_wall(2, 2, 2)
    maze.set_wall(2, 2, 3)  # (2,2) sealed off
    moves, dfs, violations, end = run_dfs(maze, (2, 2))
    assert dfs.state == DfsState.DFS_FAILED and end == (0, 0) and not violations
    for x in range(3):
        for y in range(3):
            assert dfs.is_visited(x, y) == ((x, y) != (2, 2))


@settings(max_examples=examples(80), deadline=None)
@given(width=st.integers(2, 12), height=st.integers(2, 12), seed=st.integers(0, 10**6),
       share=st.floats(0, 0.6))
def test_dfs_never_revisits_a_finished_branch_and_finds_reachable_targets(width, height, seed,
                                                                           share):
    maze = random_walls_maze(width, height, seed, share)
    goal = (seed % width, (seed // width) % height)
    moves, dfs, violations, end = run_dfs(maze, goal)
    assert not violations
    assert end == (0, 0)
    reachable = goal in distances_from(maze, [(0, 0)])
    assert dfs.state == (DfsState.DFS_DONE if reachable else DfsState.DFS_FAILED)
    assert dfs.max_depth <= width * height
