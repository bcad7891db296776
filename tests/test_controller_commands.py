"""The controller's commands, states and observable state, driven tick by tick by the physics."""
from __future__ import annotations

import math

import pytest

from emulator.controller import Controller
from emulator.controller.closed_loop import ClosedLoop, robot_params
from emulator.maze import Direction, Maze, load_maze
from emulator.physics import MotorMode
from emulator.planners.known_map import KNOWN_BITS, WALL_BITS, KnownMap
from protocol import enum_value

IDLE, SENSE_UPDATE, EXECUTE_TURN, EXECUTE_FORWARD, ALIGN_FRONT, REACHED_GOAL = range(6)
EVENT = {name: enum_value("EventKind", name) for name in (
    "CELL_ENTERED", "GOAL_REACHED", "START_REACHED", "RUN_FINISHED", "PHASE_CHANGED", "ESTOP",
    "PATH_PROVEN", "RUN_FAILED", "DEAD_END", "BACKTRACK")}
PHASE = {name: enum_value("RunPhase", name) for name in (
    "NONE", "SEARCH", "EXPLORE", "RETURN", "SPEED_RUN", "FINISHED", "ESTOPPED")}


@pytest.fixture
def loop() -> ClosedLoop:
    return ClosedLoop(load_maze("paper-4x4"), seed=3)


def test_boots_idle_at_the_start_cell_facing_north_with_the_motors_braked(loop):
    c = loop.controller
    actuators = c.tick(loop.physics.sensor_frame())
    assert (c.state, c.phase, c.cell, c.heading) == (IDLE, PHASE["NONE"], (0, 0), 0)
    assert c.pose_mm == pytest.approx((90.0, 90.0, math.pi / 2))
    assert (actuators.mode_left, actuators.mode_right) == (MotorMode.SHORT_BRAKE, MotorMode.SHORT_BRAKE)
    assert c.wall_flags & 0b101 == 0b101  # the start cell: west border left, east wall right
    assert not c.motion_active and not c.estop_latched


def test_goal_defaults_to_the_params_goal_area_and_must_lie_in_the_maze():
    c = Controller(robot_params(), 16, 16)
    assert c.goal_cells == {(7, 7), (8, 7), (7, 8), (8, 8)}
    with pytest.raises(ValueError, match="goal_x=7 goal_y=7.*outside the 4x4 maze"):
        Controller(robot_params(), 4, 4)
    with pytest.raises(ValueError, match=r"goal cell \(5, 0\) is outside"):
        Controller(robot_params(), 4, 4, frozenset({(5, 0)}))


def test_a_speed_run_before_any_exploration_is_refused(loop):
    assert loop.controller.speed_run() == ("BAD_STATE", -1)
    assert loop.controller.state == IDLE


def test_bad_command_arguments_name_the_field(loop):
    c = loop.controller
    assert c.start_explore(2, None) == ("OUT_OF_RANGE", 1)
    assert c.start_explore(0, (4, 0)) == ("OUT_OF_RANGE", 2)
    assert c.start_explore(0, (0, 4)) == ("OUT_OF_RANGE", 3)
    assert c.set_pose(0, 0, 4) == ("OUT_OF_RANGE", 3)
    assert c.set_pose(-1, 0, 0) == ("OUT_OF_RANGE", 1)
    assert c.state == IDLE


def test_a_run_passes_through_all_six_states_and_a_second_start_is_busy(loop):
    c = loop.controller
    assert c.start_explore(0, None) == ("OK", -1)
    assert c.start_explore(0, None) == ("BUSY", -1)
    assert c.reset_maze() == ("BUSY", -1)
    seen = set()
    for _ in range(5000):
        loop.tick()
        seen.add(c.state)
        if c.state == IDLE:
            break
    assert seen == {IDLE, SENSE_UPDATE, EXECUTE_TURN, EXECUTE_FORWARD, ALIGN_FRONT, REACHED_GOAL}
    assert c.phase == PHASE["FINISHED"]


def test_estop_brakes_from_the_next_tick_and_stays_latched_until_stop(loop):
    c = loop.controller
    c.start_explore(0, None)
    while not (c.state == EXECUTE_FORWARD and c.profile_pwm > 40):
        loop.tick()
    assert c.estop() == ("OK", -1)
    frames = [c.tick(loop.physics.sensor_frame()) for _ in range(1)]
    for _ in range(60):
        loop.physics.step(frames[-1], 0.016)
        frames.append(c.tick(loop.physics.sensor_frame()))
    assert all((f.mode_left, f.mode_right, f.pwm_left, f.pwm_right)
               == (MotorMode.SHORT_BRAKE, MotorMode.SHORT_BRAKE, 0, 0) for f in frames)
    assert (c.state, c.phase, c.estop_latched) == (IDLE, PHASE["ESTOPPED"], True)
    assert abs(loop.physics.forward_speed_mm_s) < 1.0
    assert EVENT["ESTOP"] in [e.kind for e in c.drain_events()]
    assert c.return_to_start() == ("BAD_STATE", -1)
    assert c.speed_run() == ("BAD_STATE", -1)
    assert c.stop() == ("OK", -1)
    assert (c.estop_latched, c.phase) == (False, PHASE["NONE"])


def test_a_new_run_clears_the_estop(loop):
    c = loop.controller
    c.estop()
    assert c.start_explore(1, None) == ("OK", -1)
    assert not c.estop_latched and c.phase == PHASE["SEARCH"]
    loop.tick()
    loop.tick()
    assert c.motion_active


def test_set_pose_moves_the_belief_and_the_odometry(loop):
    c = loop.controller
    assert c.set_pose(2, 1, 1) == ("OK", -1)
    assert (c.cell, c.heading) == ((2, 1), 1)
    assert c.pose_mm == pytest.approx((450.0, 270.0, 0.0))
    assert c.visited[1 * 4 + 2] == 1


def test_a_run_reports_each_cell_the_goal_the_proof_and_the_finish(loop):
    c = loop.controller
    c.start_explore(0, None)
    assert loop.run_until_idle(120.0)
    kinds = [e.kind for e in loop.events]
    entered = [e for e in loop.events if e.kind == EVENT["CELL_ENTERED"]]
    assert [e.count for e in entered] == list(range(1, len(entered) + 1))
    for before, after in zip([(0, 0)] + [(e.cell_x, e.cell_y) for e in entered], entered):
        assert abs(before[0] - after.cell_x) + abs(before[1] - after.cell_y) == 1  # one step each
    goal = loop.events[kinds.index(EVENT["GOAL_REACHED"])]
    assert (goal.cell_x, goal.cell_y) == (1, 2) and goal.phase == PHASE["SEARCH"]
    proven = loop.events[kinds.index(EVENT["PATH_PROVEN"])]
    assert proven.count == 3  # paper-4x4's shortest path to (1, 2)
    finished = loop.events[kinds.index(EVENT["RUN_FINISHED"])]
    assert kinds.index(EVENT["START_REACHED"]) < kinds.index(EVENT["RUN_FINISHED"])
    assert (finished.cell_x, finished.cell_y) == (0, 0)
    assert finished.count == len(entered) and finished.turns > 0 and finished.floods > 0
    assert finished.duration_ms == pytest.approx(loop.sim_time_s * 1000, abs=40)
    phases = [e.phase for e in loop.events if e.kind == EVENT["PHASE_CHANGED"]]
    assert phases == [PHASE["SEARCH"], PHASE["EXPLORE"], PHASE["RETURN"], PHASE["FINISHED"]]
    assert EVENT["RUN_FAILED"] not in kinds


def test_walls_are_learned_from_the_ir_readings_and_match_the_maze(loop):
    maze = loop.physics.maze
    c = loop.controller
    c.start_explore(1, None)
    assert loop.run_until_idle(120.0)
    truth = KnownMap.from_maze(maze).cells
    known_sides = 0
    for index, byte in enumerate(c.known_map):
        for d in range(4):
            if byte & KNOWN_BITS[d]:
                known_sides += 1
                assert byte & WALL_BITS[d] == truth[index] & WALL_BITS[d], (index % 4, index // 4, d)
    assert known_sides > 30
    assert sum(c.visited) >= 6


def test_wall_updates_are_reported_for_the_sensed_cell_and_its_neighbours(loop):
    c = loop.controller
    c.start_explore(0, None)
    loop.tick()  # SENSE_UPDATE in the start cell
    updates = {(x, y): (walls, flood) for x, y, walls, flood in c.drain_wall_updates()}
    assert (0, 0) in updates
    walls, flood = updates[(0, 0)]
    assert walls & (KNOWN_BITS[0] | KNOWN_BITS[1] | KNOWN_BITS[3]) == KNOWN_BITS[0] | KNOWN_BITS[1] | KNOWN_BITS[3]
    assert walls & WALL_BITS[1] and not walls & WALL_BITS[0]  # east closed, north open
    assert flood == c.flood[0]
    assert (1, 0) in updates  # the east wall is also the west wall of (1, 0)
    assert c.drain_wall_updates() == []


def test_planned_path_leads_from_the_robot_to_the_goal(loop):
    c = loop.controller
    c.start_explore(0, None)
    for _ in range(3):
        loop.tick()
    path = c.planned_path()
    assert path[0] == c.cell and path[-1] == (1, 2)
    assert all(abs(a[0] - b[0]) + abs(a[1] - b[1]) == 1 for a, b in zip(path, path[1:]))


def test_reset_maze_forgets_the_walls_and_the_exploration(loop):
    c = loop.controller
    c.start_explore(0, None)
    assert loop.run_until_idle(120.0)
    assert c.reset_maze() == ("OK", -1)
    assert c.known_map == KnownMap(4, 4).cells
    assert c.speed_run() == ("BAD_STATE", -1)


def test_return_to_start_from_the_middle_of_a_run(loop):
    c = loop.controller
    c.start_explore(0, None)
    while c.cell == (0, 0) or c.state != SENSE_UPDATE:
        loop.tick()
    assert c.return_to_start() == ("OK", -1)
    assert loop.run_until_idle(60.0)
    kinds = [e.kind for e in loop.events]
    assert EVENT["START_REACHED"] in kinds and EVENT["GOAL_REACHED"] not in kinds
    assert c.cell == (0, 0) and not loop.physics.collisions


def test_telemetry_fields_follow_the_motion(loop):
    c = loop.controller
    c.start_explore(0, None)
    speeds, pwms = [], []
    while c.state != EXECUTE_FORWARD:
        loop.tick()
    while c.state == EXECUTE_FORWARD:
        loop.tick()
        speeds.append(c.speed_left_mm_s)
        pwms.append(c.profile_pwm)
    assert max(pwms) > 30 and max(speeds) > 100
    assert c.pose_mm[1] == pytest.approx(loop.physics.pose.y_mm, abs=3.0)
    assert isinstance(c.pd_error, int) and isinstance(c.loop_time_us, int)


@pytest.mark.parametrize("algorithm, reason", [(0, 1), (1, 2)], ids=["floodfill", "dfs"])
def test_a_walled_off_target_ends_the_run_with_run_failed(algorithm, reason):
    maze = Maze.bordered(3, 3)
    for d in range(4):  # close every side of the centre cell
        maze.set_wall(1, 1, Direction(d))
    loop = ClosedLoop(maze, seed=2, goal_cells=frozenset({(1, 1)}))
    c = loop.controller
    assert c.start_explore(algorithm, None) == ("OK", -1)
    assert loop.run_until_idle(300.0)
    failed = [e for e in loop.events if e.kind == EVENT["RUN_FAILED"]]
    assert [e.count for e in failed] == [reason]
    assert EVENT["GOAL_REACHED"] not in [e.kind for e in loop.events]
    assert c.phase == PHASE["FINISHED"] and c.state == IDLE
    assert loop.physics.collisions == []
    assert c.speed_run() == ("BAD_STATE", -1)


def test_after_a_speed_run_return_to_start_brings_the_robot_home(loop):
    c = loop.controller
    c.start_explore(0, None)
    assert loop.run_until_idle(120.0)
    assert c.speed_run() == ("OK", -1)
    assert c.speed_run() == ("BUSY", -1)
    assert loop.run_until_idle(60.0) and c.cell == (1, 2)
    loop.events.clear()
    assert c.return_to_start() == ("OK", -1)
    assert c.phase == PHASE["RETURN"]
    assert loop.run_until_idle(60.0)
    kinds = [e.kind for e in loop.events]
    assert EVENT["START_REACHED"] in kinds and EVENT["RUN_FINISHED"] in kinds
    assert c.cell == (0, 0) and loop.physics.collisions == []
    true = loop.physics.pose
    assert (int(true.x_mm // 180), int(true.y_mm // 180)) == (0, 0)
