"""Hardware in the loop: the emulator's robot physics on this host, the controller on a board.

`ProtocolPlant` (plant.py) closes the loop through the HIL messages, one control tick per
HIL_SENSOR / HIL_ACTUATOR exchange; `PinPlant` (pins.py) drives the firmware's own pins under
simavr. `run_maze` (session.py) runs a whole maze (exploration, return, speed run) through either
and returns a `HilOutcome` (outcome.py), compared with the cell-level simulator (expected.py).
`run_protocol` and `PinCosim` (runs.py) put the pieces together; `gs hil` is the command.
docs/HIL.md describes it all.
"""
from groundstation.hil.expected import ExpectedRun, expected_run, first_difference
from groundstation.hil.outcome import HilOutcome
from groundstation.hil.pins import PinPlant
from groundstation.hil.plant import HilError, PlantThread, ProtocolPlant
from groundstation.hil.runs import PinCosim, run_protocol
from groundstation.hil.session import HilOptions, prepare_board, run_maze

__all__ = ["ExpectedRun", "HilError", "HilOptions", "HilOutcome", "PinCosim", "PinPlant",
           "PlantThread", "ProtocolPlant", "expected_run", "first_difference", "prepare_board",
           "run_maze", "run_protocol"]
