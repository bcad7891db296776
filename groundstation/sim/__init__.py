"""Running the real firmware ELF in simavr: the harness build, the SimAvr process wrapper with its
lock-step co-simulation API, the pin map shared with the firmware, and the measurements."""
from groundstation.sim.build import (DEFAULT_FIRMWARE_ELF, SimBuildFailed, SimToolsMissing,
                                     ensure_harness, ensure_testsketch)
from groundstation.sim.harness import SimAvr, SimError
from groundstation.sim.outputs import PinOutputs
from groundstation.sim.stats import RegionStats, SimStats

__all__ = ["DEFAULT_FIRMWARE_ELF", "PinOutputs", "RegionStats", "SimAvr", "SimBuildFailed",
           "SimError", "SimStats", "SimToolsMissing", "ensure_harness", "ensure_testsketch"]
