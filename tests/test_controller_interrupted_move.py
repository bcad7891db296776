"""A stop in the middle of a move, then a new run (issue 20, defect 5), with the Python controller
in the physics, tick by tick (deterministic): the robot was off the centre of the cell the
controller held, or between two headings, and the return or speed run that followed started as
if it stood square in that centre, so it drove into walls and failed. The next run now first
moves back to that centre (emulator/controller/controller.py: _note_interrupted_move,
_start_recentre; the firmware's mirror is compared tick by tick in
tests/test_firmware_native_replay.py::test_a_stop_mid_move_then_return_and_speed_run_tick_by_tick)."""
from __future__ import annotations

import math

import pytest

from emulator.controller.controller import (
    STATE_EXECUTE_FORWARD, STATE_EXECUTE_TURN, STATE_IDLE,
)
from emulator.device.maze_run import make_robot
from emulator.maze import load_maze
from protocol.schema import ENUM_BY_NAME

pytestmark = pytest.mark.timeout(120)
EVENT = ENUM_BY_NAME["EventKind"]
CELL_MM = 180.0
HEADING_UNIT = ((0, 1), (1, 0), (0, -1), (-1, 0))
HEADING_THETA_RAD = (math.pi / 2, 0.0, -math.pi / 2, math.pi)
MAX_TICKS = 20_000


def run_until(robot, done, what: str) -> list:
    """Tick until `done()`; the names of the events on the way, and the collisions."""
    kinds, collisions = [], 0
    for _ in range(MAX_TICKS):
        result = robot.tick()
        kinds += [EVENT.name_of(e.kind) for e in result.events]
        collisions += len(result.collisions)
        if done():
            return kinds + ["COLLISION"] * collisions
    raise AssertionError(f"{what} did not happen in {MAX_TICKS} ticks; events {kinds[-10:]}")


def off_centre_mm(robot) -> float:
    c = robot.controller
    x, y, _ = c.pose_mm
    dx, dy = HEADING_UNIT[c.heading]
    return (x - (c.cell_x + 0.5) * CELL_MM) * dx + (y - (c.cell_y + 0.5) * CELL_MM) * dy


def angle_off_rad(robot) -> float:
    c = robot.controller
    error = c.pose_mm[2] - HEADING_THETA_RAD[c.heading]
    return abs(math.atan2(math.sin(error), math.cos(error)))


def explored_robot():
    robot = make_robot(load_maze("paper-4x4"), seed=3)
    controller = robot.controller
    assert controller.start_explore(0, None)[0] == "OK"
    run_until(robot, lambda: not robot.run_active, "the exploration")
    return robot


def stop_then_run(robot, interrupt, start) -> list:
    """`interrupt` (estop or stop), let the robot stand still, `stop()`, then `start()`: the
    events of the run it starts, to its end."""
    controller = robot.controller
    assert interrupt()[0] == "OK"
    for _ in range(30):                     # braked: the slide ends, the robot stands still
        robot.tick()
    assert controller.stop()[0] == "OK"
    assert start()[0] == "OK"
    return run_until(robot, lambda: controller.state == STATE_IDLE and not robot.run_active,
                     "the run's end")


@pytest.mark.parametrize("interrupt", ["estop", "stop"])
@pytest.mark.parametrize("offset_mm", [-45.0, 45.0])     # behind / past the centre held
def test_a_stop_mid_forward_then_return_and_speed_run(interrupt, offset_mm):
    robot = explored_robot()
    controller = robot.controller
    assert controller.start_explore(1, None)[0] == "OK"     # DFS: drive again
    run_until(robot, lambda: controller.state == STATE_EXECUTE_FORWARD and
              (off_centre_mm(robot) < offset_mm if offset_mm < 0 else
               off_centre_mm(robot) > offset_mm), f"{offset_mm} mm off a centre")
    kinds = stop_then_run(robot, getattr(controller, interrupt), controller.return_to_start)
    assert "RUN_FAILED" not in kinds and "COLLISION" not in kinds, kinds
    assert "START_REACHED" in kinds, kinds
    assert controller.cell == (0, 0)
    assert abs(off_centre_mm(robot)) < 15 and angle_off_rad(robot) < 0.1
    assert controller.speed_run()[0] == "OK"
    kinds = run_until(robot, lambda: not robot.run_active, "the speed run")
    assert "RUN_FAILED" not in kinds and "COLLISION" not in kinds, kinds
    assert "GOAL_REACHED" in kinds, kinds


@pytest.mark.parametrize("fraction", [0.25, 0.75])   # undone / finished
def test_a_stop_mid_turn_then_return(fraction):
    robot = explored_robot()
    controller = robot.controller
    assert controller.start_explore(1, None)[0] == "OK"
    motion = controller.motion
    run_until(robot, lambda: controller.state == STATE_EXECUTE_TURN and
              motion.progress_q4 > fraction * motion.target_q4, f"{fraction} of a turn")
    kinds = stop_then_run(robot, controller.estop, controller.return_to_start)
    assert "RUN_FAILED" not in kinds and "COLLISION" not in kinds, kinds
    assert "START_REACHED" in kinds, kinds
    assert abs(off_centre_mm(robot)) < 15 and angle_off_rad(robot) < 0.1
