"""One hardware-in-the-loop maze run: configure the board, explore, return, speed run, collect.

`run_maze(client, maze, plant, thread, options)` drives a board that a plant closes the loop of
(groundstation/hil/plant.py: the HIL messages; groundstation/hil/pins.py: the pins under
simavr). It tells the board the maze's size and goal, puts it in HIL mode (protocol plants
only), forgets the old map and places the robot at the start, then starts the exploration and
follows the board's EVENTs (cells entered, goal reached, start reached, run finished or failed)
until the exploration's final ACK; then the speed run the same way; then it asks for the
board's DIAGNOSTICS. Simulated time only runs while the plant runs, so the limits are in
simulated seconds (and a wall-clock limit on top). The moves it saw are compared with the
cell-level simulator's (groundstation/hil/expected.py).
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass
from typing import Callable

from protocol import Event
from protocol.schema import ENUM_BY_NAME
from emulator.device.simulated_robot import apply_maze_to_params
from emulator.params import ParamStore
from groundstation.hil.expected import expected_run, first_difference
from groundstation.hil.outcome import HilOutcome
from groundstation.hil.plant import HilError

EVENT = {name: value for name, value, _ in ENUM_BY_NAME["EventKind"].members}
PHASE_NAME = {1: "search", 2: "explore", 3: "return", 4: "speed_run"}
BOARD_KIND = ENUM_BY_NAME["BoardKind"]
MAZE_PARAMS = ("maze_width", "maze_height", "goal_x", "goal_y", "goal_width", "goal_height")
SIM_S_PER_MOVE_LIMIT = 5.0       # a run slower than this per expected move has gone wrong
SIM_S_SLACK = 30.0
COLLISION_LIMIT = 10             # more wall contacts than this in one run: the robot is lost
POLL_S = 0.02
PROGRESS_EVERY_MOVES = 25
FINAL_ACK_WAIT_S = 2.0
OK = ENUM_BY_NAME["Result"].value("OK")


@dataclass
class HilOptions:
    algorithm: str = "floodfill"
    target: tuple[int, int] | None = None
    hil_timeout_ms: int = 2000           # the board's failsafe during the run (protocol HIL)
    wall_timeout_s: float = 1800.0       # per phase
    max_sim_s_per_move: float = SIM_S_PER_MOVE_LIMIT
    max_collisions: int = COLLISION_LIMIT
    speed_run: bool = True


def maze_param_values(maze) -> dict[str, int]:
    """maze_width/height and the goal rectangle the board needs for `maze`."""
    store = ParamStore()
    problems = apply_maze_to_params(store, maze)
    if problems:
        raise HilError(f"the maze {maze.name} cannot be given to the board: {'; '.join(problems)}")
    return {name: int(store[name]) for name in MAZE_PARAMS}


class _EventLog:
    """The board's EVENTs, kept with the simulated time they arrived at, and progress lines."""

    def __init__(self, plant, say: Callable[[str], None]) -> None:
        self.plant = plant
        self.say = say
        self.lock = threading.Lock()
        self.events: list[tuple[float, object]] = []
        self.last_line = ""

    def __call__(self, event) -> None:
        sim_s = self.plant.sim_s
        with self.lock:
            self.events.append((sim_s, event))
            moves = sum(1 for _, e in self.events if e.kind == EVENT["CELL_ENTERED"])
        kind = event.kind
        where = f"({event.cell_x},{event.cell_y})"
        if kind == EVENT["CELL_ENTERED"] and moves % PROGRESS_EVERY_MOVES == 0:
            self.say(f"  {moves} cells entered, now {where} [{PHASE_NAME.get(event.phase, '?')}], "
                     f"{sim_s:.1f} s simulated")
        elif kind in (EVENT["GOAL_REACHED"], EVENT["START_REACHED"], EVENT["PATH_PROVEN"],
                      EVENT["RUN_FINISHED"], EVENT["RUN_FAILED"], EVENT["FAILSAFE"],
                      EVENT["ESTOP"], EVENT["COLLISION"]):
            name = ENUM_BY_NAME["EventKind"].name_of(kind)
            line = f"  {name} at {where}, count {event.count}"
            if line != self.last_line:             # a board repeating itself says it once
                self.last_line = line
                self.say(f"{line}, {sim_s:.1f} s simulated")

    def run_end(self, index: int) -> str | None:
        """'RUN_FINISHED' or 'RUN_FAILED' when such an event came after event `index`."""
        with self.lock:
            for _, event in self.events[index:]:
                if event.kind == EVENT["RUN_FINISHED"]:
                    return "RUN_FINISHED"
                if event.kind == EVENT["RUN_FAILED"]:
                    return "RUN_FAILED"
        return None

    def since(self, index: int) -> list[tuple[float, object]]:
        with self.lock:
            return self.events[index:]

    def __len__(self) -> int:
        with self.lock:
            return len(self.events)


def _wait(operation, log, first_event: int, thread, plant, client, limit_sim_s: float,
          options: HilOptions, what: str) -> tuple[str, str | None]:
    """Keep the plant running until the run ends; (result name, failure).

    The run ends with its RUN_FINISHED or RUN_FAILED event, or with a final ACK other than OK.
    A board that answers the long command with OK at once (instead of IN_PROGRESS, then the
    final ACK) is followed by its events alone."""
    start_sim_s, start_wall = plant.sim_s, time.monotonic()
    wall_timeout_s, max_collisions = options.wall_timeout_s, options.max_collisions
    collisions_before = len(plant.physics.collisions)
    while True:
        ended = log.run_end(first_event)
        if ended is not None:
            break
        if operation.done and operation.ack.result != OK:
            ended = "FAILED"
            break
        if thread.error is not None:
            return "ERROR", f"{what}: {thread.error}"
        if len(plant.physics.collisions) - collisions_before > max_collisions:
            _stop_quietly(client)
            return "STUCK", f"{what} stopped after {max_collisions} collisions with the walls"
        if plant.sim_s - start_sim_s > limit_sim_s:
            _stop_quietly(client)
            return "TIMEOUT", f"{what} still running after {limit_sim_s:.0f} s simulated"
        if time.monotonic() - start_wall > wall_timeout_s:
            _stop_quietly(client)
            return "TIMEOUT", f"{what} still running after {wall_timeout_s:.0f} s wall clock"
        time.sleep(POLL_S)
    deadline = time.monotonic() + FINAL_ACK_WAIT_S   # the final ACK follows the last event
    while not operation.done and time.monotonic() < deadline:
        time.sleep(POLL_S)
    if not operation.done:
        return "NO_FINAL_ACK", (f"{what}: the board sent {ended} but no final ACK within "
                                f"{FINAL_ACK_WAIT_S} s")
    result = ENUM_BY_NAME["Result"].name_of(operation.ack.result)
    if result == "OK" and ended != "RUN_FINISHED":
        return "FAILED", f"{what} ended with {ended} although the board's ACK says OK"
    return result, None if result == "OK" else f"{what} ended with {result} ({ended})"


def _stop_quietly(client) -> None:
    try:
        client.stop()
    except Exception:
        pass


def _check_emulator_maze(client, wanted: dict[str, int], maze) -> None:
    """The emulator's controller plans in the maze it was started with, whatever the params say:
    refuse to run another one (it would plan for the wrong goal)."""
    hello = client.hello
    if hello is None or hello.board_kind != BOARD_KIND.value("EMULATOR"):
        return
    have = {name: int(client.params.get(name)) for name in MAZE_PARAMS}
    if have != wanted:
        raise HilError(
            f"the emulator on {client.link.port} runs a {have['maze_width']}x{have['maze_height']} "
            f"maze with the goal at ({have['goal_x']},{have['goal_y']}), not {maze.name} "
            f"({wanted['maze_width']}x{wanted['maze_height']}, goal at ({wanted['goal_x']},"
            f"{wanted['goal_y']})): start it with the same maze, gs emulate --headless --maze "
            f"{maze.name}")


def prepare_board(client, maze, plant, options: HilOptions) -> dict[str, float]:
    """Maze parameters, HIL mode (protocol plants), an empty map and the robot at the start.
    Returns the parameters changed for the run only, with their old values."""
    wanted = maze_param_values(maze)
    _check_emulator_maze(client, wanted, maze)
    for name, value in wanted.items():
        client.params.set(name, value)
    client.params.set("explore_until_proven", 1)
    restore = {}
    if plant.mode_name == "protocol":
        restore["hil_timeout_ms"] = client.params.get("hil_timeout_ms")
        client.params.set("hil_timeout_ms", options.hil_timeout_ms)
        heartbeat = client.link.last_heartbeat
        if (heartbeat is not None and heartbeat.mode == 1) or \
                (client.hello is not None and client.hello.mode == 1):
            client.set_mode("NORMAL")        # a fresh controller: the HIL run starts from scratch
        client.set_mode("HIL")
    client.stop()
    client.reset_maze()
    start_x, start_y = maze.start
    client.set_pose(start_x, start_y, int(maze.start_heading))
    return restore


def run_maze(client, maze, plant, thread, options: HilOptions | None = None,
             say: Callable[[str], None] = lambda line: None) -> HilOutcome:
    """The whole run; see the module docstring. The plant thread is left paused."""
    options = options or HilOptions()
    expected = expected_run(maze, options.algorithm, options.target)
    outcome = HilOutcome(maze=maze.name, width=maze.width, height=maze.height,
                         algorithm=options.algorithm, target=options.target,
                         mode=plant.mode_name, board=_board_name(client),
                         shortest_cells=expected.shortest_cells,
                         expected_exploration_moves=len(expected.exploration))
    log = _EventLog(plant, say)
    subscription = client.subscribe(Event, log)
    wall_start = time.monotonic()
    sim_start = plant.sim_s
    collisions_before = len(plant.physics.collisions)
    restore: dict[str, float] = {}
    try:
        if plant.board_runs_with_plant:
            thread.resume()
        restore = prepare_board(client, maze, plant, options)
        thread.resume()
        say(f"exploring {maze.name} ({maze.width}x{maze.height}) with {options.algorithm}"
            f"{' towards ' + str(options.target) if options.target else ''}, "
            f"{plant.mode_name} HIL")
        first = len(log)
        explore = client.explore(options.algorithm, options.target)
        limit = SIM_S_SLACK + options.max_sim_s_per_move * max(1, len(expected.exploration))
        outcome.exploration_result, failure = _wait(
            explore, log, first, thread, plant, client, limit, options,
            "the exploration")
        _fold_exploration(outcome, log.since(first), sim_start)
        outcome.exploration_sim_s = plant.sim_s - sim_start
        if failure:
            _fail(outcome, failure)
        if options.speed_run and outcome.exploration_result == "OK":
            first = len(log)
            speed_start = plant.sim_s
            say("speed run")
            speed = client.speed_run()
            limit = SIM_S_SLACK + options.max_sim_s_per_move * max(1, expected.shortest_cells or 1)
            outcome.speed_run_result, failure = _wait(
                speed, log, first, thread, plant, client, limit, options,
                "the speed run")
            _fold_speed_run(outcome, log.since(first))
            outcome.speed_run_sim_s = plant.sim_s - speed_start
            if failure:
                _fail(outcome, failure)
        try:
            outcome.diagnostics = _diagnostics(client)
        except Exception as error:          # the run is what matters; say what was missing
            _fail(outcome, f"no DIAGNOSTICS: {error}")
    except (HilError, OSError) as error:
        _fail(outcome, str(error))
    except Exception as error:
        _fail(outcome, f"{type(error).__name__}: {error}")
    finally:
        subscription.cancel()
        if plant.board_runs_with_plant:      # the MCU answers only while it runs
            _restore(client, plant, restore, outcome)
        try:
            thread.pause()
        except HilError as error:
            _fail(outcome, str(error))
        if thread.error is not None and not any(str(thread.error) in f for f in outcome.failures):
            _fail(outcome, str(thread.error))
        outcome.sim_s = plant.sim_s - sim_start
        outcome.wall_s = time.monotonic() - wall_start
        outcome.resent_frames = plant.resent_frames
        if not plant.board_runs_with_plant:  # no HIL_SENSOR may follow SET_MODE NORMAL
            _restore(client, plant, restore, outcome)
        outcome.collisions = [f"{c.obstacle} at {c.time_s:.1f} s, {c.speed_mm_s:.0f} mm/s"
                              for c in plant.physics.collisions[collisions_before:]]
    outcome.exploration_difference = first_difference(outcome.exploration_moves,
                                                      expected.exploration)
    outcome.speed_run_difference = first_difference(outcome.speed_run_moves, expected.speed_run) \
        if outcome.speed_run_result else None
    return outcome


def _fail(outcome: HilOutcome, text: str) -> None:
    """Note a failure once (a board repeating the same bad event would flood the report)."""
    if text not in outcome.failures:
        outcome.failures.append(text)


def _board_name(client) -> str:
    hello = client.hello
    return BOARD_KIND.name_of(hello.board_kind) if hello is not None else "unknown"


def _fold_exploration(outcome: HilOutcome, events, sim_start: float) -> None:
    for sim_s, event in events:
        kind = event.kind
        if kind == EVENT["CELL_ENTERED"]:
            _check_cell(outcome, event)
            outcome.exploration_moves.append((event.cell_x, event.cell_y, event.heading))
            phase = PHASE_NAME.get(event.phase, "other")
            outcome.exploration_cells_by_phase[phase] = \
                outcome.exploration_cells_by_phase.get(phase, 0) + 1
        elif kind == EVENT["GOAL_REACHED"] and outcome.goal_reached_sim_s is None:
            outcome.goal_reached_sim_s = sim_s - sim_start
        elif kind == EVENT["START_REACHED"] and outcome.goal_reached_sim_s is not None:
            outcome.returned_sim_s = sim_s - sim_start
        elif kind == EVENT["PATH_PROVEN"]:
            outcome.proven_cells = event.count
        elif kind == EVENT["RUN_FAILED"]:
            _fail(outcome, f"RUN_FAILED at ({event.cell_x},{event.cell_y}), reason "
                                    f"{event.count}")
        elif kind == EVENT["FAILSAFE"]:
            _fail(outcome, f"the board's HIL failsafe stopped the motors at "
                                    f"({event.cell_x},{event.cell_y})")


def _check_cell(outcome: HilOutcome, event) -> None:
    """A CELL_ENTERED outside the maze is a broken board state: said once, with the first."""
    if event.cell_x < outcome.width and event.cell_y < outcome.height and event.heading <= 3:
        return
    prefix = "the board reported CELL_ENTERED outside the maze"
    if not any(failure.startswith(prefix) for failure in outcome.failures):
        _fail(outcome, f"{prefix} ({outcome.width}x{outcome.height}) or with no heading, first "
                       f"at ({event.cell_x},{event.cell_y}) heading {event.heading}")


def _fold_speed_run(outcome: HilOutcome, events) -> None:
    for _, event in events:
        if event.kind == EVENT["CELL_ENTERED"]:
            _check_cell(outcome, event)
            outcome.speed_run_moves.append((event.cell_x, event.cell_y, event.heading))
        elif event.kind == EVENT["GOAL_REACHED"]:
            outcome.speed_run_reached_goal = True
        elif event.kind == EVENT["RUN_FAILED"]:
            _fail(outcome, f"speed run RUN_FAILED at ({event.cell_x},{event.cell_y}), "
                                    f"reason {event.count}")


def _diagnostics(client) -> dict[str, int]:
    diagnostics = client.diagnostics()
    return {name: getattr(diagnostics, name) for name in (
        "flood_cycles", "tick_cycles_max", "tick_cycles_last", "stack_free_bytes",
        "rx_frames_ok", "rx_frames_bad", "rx_bytes_dropped", "tx_frames_dropped",
        "ticks_overrun")}


def _restore(client, plant, restore: dict[str, float], outcome: HilOutcome) -> None:
    """Back to NORMAL mode (protocol plants) and the run-only parameters to their old values."""
    if not client.link.connected:
        return
    try:
        if plant.mode_name == "protocol":
            client.set_mode("NORMAL")
        for name, value in restore.items():
            client.params.set(name, value)
    except Exception as error:
        _fail(outcome, f"could not restore the board after the run: {error}")
