"""One campaign cell: a whole contest (search, exploration until the shortest path is proven,
return to the start, speed run) on the cell's board, as one result row.

`run_cell(task)` is what every executor calls (local worker processes and Dask workers alike);
it never raises for a run that went wrong: the row says `success = False` and why in `failures`.
The boards:

- `emulator`: the emulator's Python controller closing its loop through the full physics, in
  this process (emulator/device/simulated_robot.py), ticked back to back;
- `cells`: the cell-level simulator (emulator/cellsim.py): the same strategy, one move per cell,
  no physics, no noise and no times (for planner campaigns and quick orchestration checks);
- `firmware-protocol`: the firmware ELF free-running in simavr, closed through the HIL messages
  (groundstation/hil: run_protocol);
- `firmware-pins`: the firmware ELF in simavr lock-stepped to the physics pin by pin
  (groundstation/hil: PinCosim); these two add the board's cycle counts and budgets.
"""
from __future__ import annotations

import os
import socket
import tempfile
import time
import traceback
from collections import Counter
from pathlib import Path

from groundstation.campaign.results import empty_row

PHASE_NAMES = {1: "search", 2: "explore", 3: "return", 4: "speed_run"}
CYCLES_PER_MS = 16_000                  # the Nano's 16 MHz clock
WALL_CHECK_EVERY_TICKS = 256


def run_cell(task: dict) -> dict:
    """The result row of one cell (see results.COLUMNS)."""
    row = empty_row(task)
    row["worker"] = f"{socket.gethostname()}:{os.getpid()}"
    started = time.perf_counter()
    try:
        maze = _maze(task)
        runner = {"emulator": _run_emulator, "cells": _run_cells,
                  "firmware-protocol": _run_firmware, "firmware-pins": _run_firmware}[task["board"]]
        runner(task, maze, row)
    except Exception as error:        # a broken run is a row that says so, not a lost cell
        row["failures"] = _join(row["failures"], f"{type(error).__name__}: {error}")
        row["traceback_tail"] = traceback.format_exc().strip().splitlines()[-1][:300]
    row["wall_s"] = round(time.perf_counter() - started, 3)
    row["success"] = bool(row["success"]) and not row["failures"]
    return row


def _maze(task: dict):
    from emulator.maze.text_format import parse_text

    maze = parse_text(task["maze_text"], task["maze"])
    maze.name = task["maze"]
    return maze


def _join(failures: str, text: str) -> str:
    return f"{failures}; {text}" if failures else text


def _shortest_cells(maze) -> int | None:
    from emulator.cellsim import optimal_cells
    return optimal_cells(maze, maze.goal_indices())


def _finish(row: dict, shortest: int | None) -> None:
    """success and the failure texts from what the row says happened."""
    row["shortest_cells"] = shortest
    checks = [(row["reached_goal"], "goal not reached"),
              (row["returned"], "not back at the start"),
              (row["proven"], "shortest path not proven"),
              (row["speed_run_reached_goal"], "speed run did not reach the goal"),
              (row["cells_speed_run"] == shortest, f"speed run {row['cells_speed_run']} cells, "
                                                   f"shortest path {shortest}"),
              (not row["collisions"], f"{row['collisions']} wall collisions"),
              (not row["timed_out"], "timed out")]
    for ok, text in checks:
        if not ok:
            row["failures"] = _join(row["failures"], text)
    row["success"] = not row["failures"]
    times = [row[f"time_{name}_s"] for name in ("search", "explore", "return", "speed_run")]
    if row["exploration_s"] is None and all(t is not None for t in times[:3]):
        row["exploration_s"] = round(sum(times[:3]), 3)
    if row["exploration_s"] is not None and row["time_speed_run_s"] is not None:
        row["contest_s"] = round(row["exploration_s"] + row["time_speed_run_s"], 3)


# -- the emulator: controller + full physics in this process ---------------------------------------
def _run_emulator(task: dict, maze, row: dict) -> None:
    from emulator.device.maze_run import ALGORITHMS, EVENT, make_robot
    from emulator.params import ParamStore

    params = ParamStore(task["params"])
    robot = make_robot(maze, seed=task["seed"], explore_until_proven=True, params=params)
    period_s = robot.period_ms / 1000.0
    limit_ticks = int(task["timeouts"]["sim_s"] / period_s)
    wall_deadline = time.monotonic() + task["timeouts"]["wall_s"]
    phase_ticks: Counter = Counter()
    cells: Counter = Counter()
    state = {"heading": int(maze.start_heading), "turns": 0, "ticks": 0}

    def run(start, label: str) -> bool:
        result, _ = start()
        if result != "OK":
            row["failures"] = _join(row["failures"], f"{label} refused: {result}")
            return False
        while True:
            tick = robot.tick()
            state["ticks"] += 1
            phase_ticks[robot.controller.phase] += 1
            row["collisions"] += len(tick.collisions)
            for event in tick.events:
                kind = event.kind
                if kind == EVENT["CELL_ENTERED"]:
                    cells[PHASE_NAMES.get(event.phase, "other")] += 1
                    state["turns"] += event.heading != state["heading"]
                    state["heading"] = event.heading
                elif kind == EVENT["GOAL_REACHED"]:
                    if label == "speed run":
                        row["speed_run_reached_goal"] = True
                    else:
                        row["reached_goal"] = True
                elif kind == EVENT["START_REACHED"] and row["reached_goal"] and label != "speed run":
                    row["returned"] = True
                elif kind == EVENT["PATH_PROVEN"]:
                    row["proven"] = True
                elif kind == EVENT["RUN_FAILED"]:
                    row["failures"] = _join(row["failures"], f"{label} RUN_FAILED at "
                                            f"({event.cell_x},{event.cell_y}) reason {event.count}")
            if not robot.run_active:
                return True
            if state["ticks"] >= limit_ticks:
                row["timed_out"] = True
                return False
            if state["ticks"] % WALL_CHECK_EVERY_TICKS == 0 and time.monotonic() > wall_deadline:
                row["timed_out"] = True
                row["failures"] = _join(row["failures"], f"wall-clock limit "
                                        f"{task['timeouts']['wall_s']:g} s")
                return False

    explored = run(lambda: robot.controller.start_explore(ALGORITHMS[task["algorithm"]], None),
                   "exploration")
    if explored and row["returned"]:
        run(robot.controller.speed_run, "speed run")
    speed_run_started = explored and row["returned"]
    for value, name in PHASE_NAMES.items():
        started = speed_run_started if name == "speed_run" else True
        row[f"time_{name}_s"] = round(phase_ticks[value] * period_s, 3) if started else None
        row[f"cells_{name}"] = cells[name]
    row["turns"] = state["turns"]
    row["sim_s"] = round(state["ticks"] * period_s, 3)
    _finish(row, _shortest_cells(maze))


# -- the cell-level simulator ------------------------------------------------------------------------
def _run_cells(task: dict, maze, row: dict) -> None:
    from emulator.cellsim import PHASE_NAMES as CELL_PHASES, simulate

    result = simulate(maze, task["algorithm"], None, explore=True)
    for name in CELL_PHASES:
        row[f"cells_{name}"] = result.phases[name].cells
    row["turns"] = result.turns
    row["reached_goal"] = result.reached_goal
    row["returned"] = result.returned_to_start
    row["proven"] = result.proven
    row["speed_run_reached_goal"] = result.phases["speed_run"].cells > 0 and result.reached_goal
    _finish(row, result.optimal_cells)


# -- the firmware under simavr ----------------------------------------------------------------------
def simavr_problem() -> str | None:
    """Why this machine cannot run the firmware under simavr (None: it can)."""
    from groundstation.sim.build import missing_harness_tools

    missing = missing_harness_tools()
    if missing:
        return (f"{socket.gethostname()} cannot run the firmware under simavr: missing "
                f"{', '.join(missing)} (Debian: apt-get install simavr libsimavr-dev gcc make)")
    return None


def _run_firmware(task: dict, maze, row: dict) -> None:
    problem = simavr_problem()
    if problem:
        row["failures"] = problem
        return
    with tempfile.TemporaryDirectory(prefix="gs-campaign-") as folder:
        elf = Path(folder) / "firmware.elf"
        elf.write_bytes(task["firmware"])
        if task["board"] == "firmware-pins":
            outcome = _pins_outcome(task, maze, elf, Path(folder))
        else:
            outcome = _protocol_outcome(task, maze, elf, Path(folder))
    _fold_outcome(task, outcome, row)


def _hil_options(task: dict):
    from groundstation.hil import HilOptions

    return HilOptions(algorithm=task["algorithm"], wall_timeout_s=task["timeouts"]["wall_s"])


def _set_params(client, params: dict) -> None:
    for name, value in params.items():
        client.params.set(name, value)


def _protocol_outcome(task: dict, maze, elf: Path, folder: Path):
    from groundstation.hil import run_protocol
    from groundstation.link import BoardClient, Link
    from groundstation.sim import SimAvr

    sim = SimAvr(elf, reset_on_open=True, eeprom_path=folder / "eeprom.bin").start()
    link = client = None
    try:
        link = Link(sim.pty_path)
        link.open()
        client = BoardClient(link)
        _set_params(client, task["params"])
        client.params.set("explore_until_proven", 1)
        return run_protocol(client, maze, _hil_options(task), seed=task["seed"])
    finally:
        if client is not None:
            client.close()
        if link is not None:
            link.close()
        sim.stop()


def _pins_outcome(task: dict, maze, elf: Path, folder: Path):
    from groundstation.hil import PinCosim

    with PinCosim(elf, maze, seed=task["seed"], step_ms=task["step_ms"],
                  eeprom_path=folder / "eeprom.bin") as cosim:
        _set_params(cosim.client, task["params"])
        cosim.client.params.set("explore_until_proven", 1)
        return cosim.run(_hil_options(task))


def _fold_outcome(task: dict, outcome, row: dict) -> None:
    from emulator.params import ParamStore

    for name in ("search", "explore", "return"):
        row[f"cells_{name}"] = outcome.exploration_cells_by_phase.get(name, 0)
    row["cells_speed_run"] = outcome.speed_run_cells
    heading, turns = 0, 0
    for _, _, new_heading in list(outcome.exploration_moves) + list(outcome.speed_run_moves):
        turns += new_heading != heading
        heading = new_heading
    row["turns"] = turns
    row["reached_goal"] = outcome.reached_goal
    row["returned"] = outcome.returned
    row["proven"] = outcome.proven_cells is not None
    row["speed_run_reached_goal"] = outcome.speed_run_reached_goal
    row["collisions"] = len(outcome.collisions)
    row["time_search_s"] = round(outcome.goal_reached_sim_s, 3) \
        if outcome.goal_reached_sim_s is not None else None
    if outcome.returned:
        row["exploration_s"] = round(outcome.returned_sim_s, 3)
    if outcome.speed_run_reached_goal:
        row["time_speed_run_s"] = round(outcome.speed_run_sim_s, 3)
    row["sim_s"] = round(outcome.sim_s, 3)
    for failure in outcome.failures:
        row["failures"] = _join(row["failures"], failure)
    if outcome.diagnostics:
        period_ms = ParamStore(task["params"])["control_period_ms"]
        row["tick_cycles_max"] = outcome.diagnostics["tick_cycles_max"]
        row["flood_cycles"] = outcome.diagnostics["flood_cycles"]
        row["tick_budget_cycles"] = int(period_ms * CYCLES_PER_MS)
        row["tick_budget_used"] = round(row["tick_cycles_max"] / row["tick_budget_cycles"], 4)
        row["ticks_overrun"] = outcome.diagnostics["ticks_overrun"]
        row["stack_free_bytes"] = outcome.diagnostics["stack_free_bytes"]
    _finish(row, outcome.shortest_cells)
