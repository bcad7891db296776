"""Full maze runs through the HIL loop (the host's physics, the board's controller): reach the
goal, return to the start, and a speed run along the true shortest path, with no collision,
entering exactly the cells the cell-level simulator enters, on paper-4x4 and three classic 16x16
mazes; and `gs hil` itself, run as a user runs it."""
from __future__ import annotations

import json
import subprocess

import pytest

from emulator.maze import load_maze
from groundstation.hil import HilOptions, run_protocol
from hil.boards import GS, REPO
from hil.mazes import HIL_MAZES

pytestmark = pytest.mark.timeout(900)


def assert_solved(outcome) -> None:
    report = "\n".join(outcome.lines())
    assert outcome.reached_goal, report
    assert outcome.returned, report
    assert outcome.exploration_difference is None, report
    assert outcome.speed_run_is_shortest, report
    assert outcome.speed_run_difference is None, report
    assert not outcome.collisions, report
    assert not outcome.failures, report
    assert outcome.success, report


@pytest.mark.parametrize("name", HIL_MAZES)
def test_protocol_hil_solves_the_maze(protocol_runs, name, record_property):
    outcome = protocol_runs(name)
    print("\n".join(outcome.lines()))
    record_property("sim_s_per_wall_s", round(outcome.sim_s_per_wall_s, 2))
    assert_solved(outcome)
    assert outcome.diagnostics is not None


def test_protocol_hil_with_dfs_to_a_target(board_for):
    board = board_for("paper-4x4")
    outcome = run_protocol(board.client, load_maze("paper-4x4"),
                           HilOptions(algorithm="dfs", target=(3, 0)))
    assert_solved(outcome)


def test_gs_hil_command_runs_a_maze_and_prints_json(board_for):
    board = board_for("paper-4x4")
    with board.released() as port:
        result = subprocess.run(
            GS + ["hil", port, "--maze", "paper-4x4",
             "--json"], cwd=REPO, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr
    record = json.loads(result.stdout.strip().splitlines()[-1])
    assert record["success"] and record["reached_goal"] and record["returned"]
    assert record["speed_run_cells"] == record["shortest_cells"] == 3
    assert "GOAL_REACHED" in result.stderr          # progress lines go to stderr with --json


def test_gs_hil_refuses_bad_arguments_in_one_line():
    def gs_hil(*args):
        return subprocess.run(GS + ["hil", *args],
                              cwd=REPO, capture_output=True, text=True, timeout=60)
    result = gs_hil("/dev/null", "--maze", "paper-4x4", "--target", "9,9", "--headless")
    assert result.returncode == 2 and "outside the 4x4 maze" in result.stderr
    result = gs_hil("--maze", "no-such-maze", "--headless")
    assert result.returncode == 2 and "no-such-maze" in result.stderr
    result = gs_hil("--maze", "paper-4x4", "--headless")
    assert result.returncode == 2 and "--pins" in result.stderr
    assert "Traceback" not in result.stderr
