"""Robot physics and sensor model of the emulator (docs/PHYSICS.md)."""
from emulator.physics.config import IrMount, RobotConfig
from emulator.physics.frames import ActuatorFrame, IrSensor, MotorMode, SensorFrame
from emulator.physics.robot import Collision, Pose, RobotPhysics

__all__ = [
    "ActuatorFrame", "Collision", "IrMount", "IrSensor", "MotorMode", "Pose", "RobotConfig",
    "RobotPhysics", "SensorFrame",
]
