"""Footprint collisions with walls and posts: detected, reported, never passed through."""
import math
import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from emulator.maze import Direction, Maze
from emulator.physics import ActuatorFrame, RobotConfig, RobotPhysics
from emulator.physics.walls import rectangle_overlaps_box
from tests.conftest import examples


def footprint_overlaps_any_wall(robot: RobotPhysics) -> bool:
    cfg = robot.config
    x, y, theta = robot.pose
    c, s = math.cos(theta), math.sin(theta)
    cx, cy = x + cfg.body_centre_ahead_of_axle_mm * c, y + cfg.body_centre_ahead_of_axle_mm * s
    return any(rectangle_overlaps_box(cx, cy, c, s, cfg.body_length_mm / 2, cfg.body_width_mm / 2, box)
               for box in robot.walls.boxes)  # every box of the maze, not just the nearby ones


def test_driving_into_a_wall_stops_at_it_and_reports_one_collision():
    maze = Maze.bordered(1, 3)
    maze.set_wall(0, 1, Direction.N)
    robot = RobotPhysics(maze)
    for _ in range(200):
        robot.step(ActuatorFrame(150, 150), 0.016)
        assert not footprint_overlaps_any_wall(robot)
    front_mm = robot.pose.y_mm + robot.config.body_length_mm / 2
    assert front_mm == pytest.approx(2 * 180 - 6, abs=0.5)  # touching the wall's south face
    assert robot.in_contact
    assert len(robot.collisions) == 1  # held against the wall: one event, not one per step
    hit = robot.last_collision
    assert hit.obstacle == "wall x=0 y=1 N"
    assert hit.speed_mm_s > 200
    assert 0 < hit.time_s < 3.2
    assert hit.obstacle_box_mm == (6.0, 354.0, 174.0, 366.0)


def test_backing_off_and_hitting_again_is_a_second_collision():
    maze = Maze.bordered(1, 2)
    robot = RobotPhysics(maze)
    for _ in range(100):
        robot.step(ActuatorFrame(120, 120), 0.016)
    for _ in range(10):
        robot.step(ActuatorFrame(-120, -120), 0.016)
    assert not robot.in_contact and robot.pose.y_mm < 300
    for _ in range(100):
        robot.step(ActuatorFrame(120, 120), 0.016)
    assert len(robot.collisions) == 2


def test_turning_in_place_next_to_a_post_collides_with_it():
    maze = Maze(2, 2)  # posts only
    robot = RobotPhysics(maze)
    # the footprint clears the post's box (174..186), but its front-right corner sweeps into it
    robot.reset_pose(126.0, 128.0, math.pi / 2)
    for _ in range(100):
        robot.step(ActuatorFrame(100, -100), 0.016)
        assert not footprint_overlaps_any_wall(robot)
    assert robot.collisions and robot.collisions[0].obstacle == "post x=1 y=1"


def test_reset_pose_into_a_wall_is_refused_with_the_obstacle_named():
    robot = RobotPhysics(Maze.bordered(2, 2))
    with pytest.raises(ValueError, match=r"overlaps wall x=0 y=0 W"):
        robot.reset_pose(30.0, 90.0, math.pi / 2)


def test_a_free_turn_in_the_cell_centre_does_not_collide():
    robot = RobotPhysics(Maze.bordered(1, 1))
    for _ in range(200):
        robot.step(ActuatorFrame(-90, 90), 0.016)
    assert robot.collisions == []
    assert abs(robot.yaw_rate_rad_s) > 1.0


@settings(max_examples=examples(25), deadline=None)
@given(seed=st.integers(0, 1_000_000))
def test_random_driving_never_passes_through_a_wall(seed):
    rng = random.Random(seed)
    maze = Maze.bordered(2, 2)
    maze.set_wall(0, 0, Direction.E)
    robot = RobotPhysics(maze, seed=seed)
    cell_x = 0 if robot.pose.x_mm < 180 else 1
    for _ in range(120):
        frame = ActuatorFrame(rng.randint(-255, 255), rng.randint(-255, 255), rng.choice((0, 0, 0, 1, 2)),
                              rng.choice((0, 0, 0, 1, 2)))
        robot.step(frame, rng.choice((0.002, 0.016, 0.05)))
        assert not footprint_overlaps_any_wall(robot)
        x, y, _ = robot.pose
        assert 0 < x < 360 and 0 < y < 360  # inside the border
    assert (0 if robot.pose.x_mm < 180 else 1) == cell_x or robot.pose.y_mm > 180  # not through the E wall


def test_high_speed_impact_with_a_thin_wall_is_caught():
    maze = Maze.bordered(1, 8)
    maze.set_wall(0, 6, Direction.N)
    robot = RobotPhysics(maze, RobotConfig(tyre_friction_coefficient=3.0))
    robot.step(ActuatorFrame(255, 255), 3.0)  # one long step, substepped
    assert robot.collisions and robot.pose.y_mm < 7 * 180 - 6 - 49
    assert not footprint_overlaps_any_wall(robot)
