"""Ray casting of the IR beams against wall and post faces in known configurations."""
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from emulator.maze import Direction, Maze
from emulator.physics import RobotConfig, RobotPhysics
from emulator.physics.walls import WallGeometry
from tests.conftest import examples

MAX_MM = 300.0


def geometry(maze: Maze) -> WallGeometry:
    return WallGeometry(maze, reach_mm=90.0)


def test_rays_from_a_cell_centre_hit_the_wall_faces_84_mm_away():
    maze = Maze.bordered(1, 1)
    g = geometry(maze)
    for angle in (0.0, math.pi / 2, math.pi, -math.pi / 2):
        assert g.ray_distance_mm(90.0, 90.0, angle, MAX_MM) == pytest.approx(84.0)


def test_a_missing_wall_lets_the_ray_through_to_the_next_wall_or_max_range():
    maze = Maze.bordered(3, 1)
    g = geometry(maze)
    assert g.ray_distance_mm(90.0, 90.0, 0.0, 1000.0) == pytest.approx(540.0 - 6.0 - 90.0)
    assert g.ray_distance_mm(90.0, 90.0, 0.0, MAX_MM) == MAX_MM
    maze.set_wall(0, 0, Direction.E)
    g.rebuild()
    assert g.ray_distance_mm(90.0, 90.0, 0.0, MAX_MM) == pytest.approx(84.0)


def test_diagonal_ray_hits_the_corner_post():
    g = geometry(Maze(2, 2))  # no walls at all: only the posts stand
    distance = g.ray_distance_mm(90.0, 90.0, math.pi / 4, MAX_MM)
    assert distance == pytest.approx(84.0 * math.sqrt(2))


def test_ray_grazing_past_a_post_face():
    g = geometry(Maze(2, 2))
    # along y = 185 (inside the post band at y = 180 +- 6) from x = 90, heading East: the post at
    # (180, 180) has its west face at x = 174
    assert g.ray_distance_mm(90.0, 185.0, 0.0, MAX_MM) == pytest.approx(84.0)
    # along y = 187, just outside the band, nothing in the way within range
    assert g.ray_distance_mm(90.0, 187.0, 0.0, MAX_MM) == MAX_MM


def test_ray_starting_inside_a_wall_reads_zero():
    g = geometry(Maze.bordered(1, 1))
    assert g.ray_distance_mm(2.0, 90.0, 0.0, MAX_MM) == 0.0


def brute_force_distance(g: WallGeometry, x, y, angle, max_mm, step=0.05):
    dx, dy = math.cos(angle), math.sin(angle)
    t = 0.0
    while t < max_mm:
        if g.is_solid(x + t * dx, y + t * dy):
            return t
        t += step
    return max_mm


@settings(max_examples=examples(60), deadline=None)
@given(seed=st.integers(0, 10_000), x=st.floats(10, 530), y=st.floats(10, 530),
       angle=st.floats(-math.pi, math.pi))
def test_ray_distance_matches_marching_along_the_ray(seed, x, y, angle):
    import random
    rng = random.Random(seed)
    maze = Maze.bordered(3, 3)
    for cx in range(3):
        for cy in range(3):
            for d in (Direction.N, Direction.E):
                if rng.random() < 0.4:
                    nx, ny = maze.neighbour(cx, cy, d)
                    if maze.in_bounds(nx, ny):
                        maze.set_wall(cx, cy, d)
    g = geometry(maze)
    if g.is_solid(x, y):
        assert g.ray_distance_mm(x, y, angle, MAX_MM) == 0.0
        return
    expected = brute_force_distance(g, x, y, angle, 250.0)
    assert g.ray_distance_mm(x, y, angle, 250.0) == pytest.approx(expected, abs=0.06)


def test_robot_sensors_see_the_walls_of_its_cell():
    maze = Maze.bordered(3, 3)
    maze.set_wall(0, 0, Direction.N)
    config = RobotConfig()
    robot = RobotPhysics(maze, config)  # start cell centre, facing North
    left, front_left, front_right, right = robot.ir_distances_mm()
    mounts = config.ir_mounts
    assert left == pytest.approx(84.0 - mounts[0].left_mm)  # west outer wall
    assert front_left == pytest.approx(84.0 - mounts[1].forward_mm)  # the wall to the North
    assert front_right == pytest.approx(84.0 - mounts[2].forward_mm)
    assert right == pytest.approx(MAX_MM)  # no wall to the East: the outer one is beyond range
    frame = robot.sensor_frame()
    assert frame.ir_raw[1] > 200 and frame.ir_raw[0] > 100 and frame.ir_raw[3] < 10


def test_sensor_readings_follow_the_robots_heading():
    maze = Maze.bordered(2, 2)
    maze.set_wall(0, 0, Direction.N)
    robot = RobotPhysics(maze)
    robot.reset_pose(90.0, 90.0, 0.0)  # facing East: the North wall is now on the left
    left, _, _, right = robot.ir_distances_mm()
    assert left == pytest.approx(84.0 - RobotConfig().ir_mounts[0].left_mm)
    assert right == pytest.approx(84.0 - abs(RobotConfig().ir_mounts[3].left_mm))  # south wall
