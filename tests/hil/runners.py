"""Pin-level runs for the HIL fixtures (tests/hil/conftest.py and the modules that need other
parameters): each maze run once per runner, in its own harness process, ended before the run
returns."""
from __future__ import annotations

import pytest


def pin_runner(board_kind: str, firmware_elf, board_pool, params: dict[str, float] | None = None):
    """run(maze_name) -> the HilOutcome of a full pin-level co-simulation of the firmware with
    `params` set on the board first; only with --board sim. The session's free-running simulated
    board is ended first (it would spin a core meanwhile). `run.overruns_before[maze]`: the
    board's DIAGNOSTICS.ticks_overrun once the parameters are set (a shorter control period
    counts the tick already late by then)."""
    from emulator.maze import load_maze
    from groundstation.hil import HilOptions, PinCosim

    if board_kind != "sim":
        pytest.skip("pin-level co-simulation runs the firmware ELF in simavr: use --board sim")
    outcomes = {}

    def run(name: str):
        if name not in outcomes:
            board_pool.release_simulator()
            with PinCosim(firmware_elf, load_maze(name)) as cosim:
                for param, value in (params or {}).items():
                    cosim.client.params.set(param, value)
                run.overruns_before[name] = cosim.client.diagnostics().ticks_overrun
                outcomes[name] = cosim.run(HilOptions(), say=print)
        return outcomes[name]
    run.overruns_before = {}
    return run
