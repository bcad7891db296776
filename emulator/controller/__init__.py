"""The robot controller as the paper's firmware does it (docs/CONTROLLER.md): the six-state
machine, non-blocking motion with the trapezoidal profile and PD, wall sensing from the IR
readings, and the planners of emulator/planners. `Controller.tick(SensorFrame) -> ActuatorFrame`.
"""
from emulator.controller.controller import Controller, goal_cells_from_params

__all__ = ["Controller", "goal_cells_from_params"]
