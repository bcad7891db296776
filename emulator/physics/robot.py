"""The emulated robot: differential-drive dynamics, motors, battery, encoders, IR and collisions.

`RobotPhysics.step(actuators, dt_s)` advances the world; `sensor_frame()` reads the sensors the
way the firmware sees them. SKELETON: the API is fixed, the bodies are being filled in.
"""
from __future__ import annotations

from dataclasses import dataclass

from emulator.physics.config import IrMount, RobotConfig
from emulator.physics.frames import ActuatorFrame, SensorFrame

__all__ = ["Collision", "IrMount", "Pose", "RobotConfig", "RobotPhysics"]


@dataclass(frozen=True, slots=True)
class Pose:
    """World frame of docs/CONVENTIONS.md: mm from the outer south-west corner, theta 0 = East."""

    x_mm: float
    y_mm: float
    theta_rad: float


@dataclass(frozen=True, slots=True)
class Collision:
    """The footprint touched a wall or post: when, where the robot was, and what it hit."""

    time_s: float
    pose: Pose
    speed_mm_s: float  # forward speed just before contact
    obstacle: str  # e.g. "wall x=3 y=4 E" or "post x=4 y=5"
    obstacle_box_mm: tuple[float, float, float, float]  # (x_min, y_min, x_max, y_max)


class RobotPhysics:
    """The robot in a maze (emulator.maze.Maze). Deterministic for a given seed."""

    def __init__(self, maze, config: RobotConfig = RobotConfig(), seed: int = 0) -> None:
        self.maze = maze
        self.config = config
        self.seed = seed
        self.collisions: list[Collision] = []
        raise NotImplementedError("RobotPhysics is being written (skeleton)")

    @property
    def pose(self) -> Pose:
        raise NotImplementedError

    @property
    def last_collision(self) -> Collision | None:
        return self.collisions[-1] if self.collisions else None

    def reset_pose(self, x_mm: float | None = None, y_mm: float | None = None,
                   theta_rad: float | None = None) -> None:
        """Put the robot at rest at a pose (default: centre of the start cell, facing North)."""
        raise NotImplementedError

    def step(self, actuators: ActuatorFrame, dt_s: float) -> None:
        """Hold `actuators` for `dt_s` seconds (any dt: substepped internally)."""
        raise NotImplementedError

    def sensor_frame(self) -> SensorFrame:
        """The sensors now, as the firmware reads them (IR with noise, encoders, battery)."""
        raise NotImplementedError
