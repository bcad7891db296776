"""Tick-by-tick replay of a recorded Python run into a firmware build, shared by the native
(tests/test_firmware_native_replay.py) and the AVR (tests/test_firmware_sim_replay.py) tests.

- `draw_params(seed)`: a randomized parameter set from a seeded RNG: every parameter the
  controller reads gets a value of its own, apart from its default and from every other one
  (SEPARATION), within a sub-range around its default where the robot still drives and senses
  sensibly (so swapping two parameters, dropping a term or scaling a constant changes the
  outputs).
- `record_python_run(maze, max_ticks, params, ...)`: the Python controller closing its loop
  through the physics (exploration, then the speed run): each tick's sensor frame and the
  controller's answer.
- `HilBoard`: a firmware build as a HIL board (parameters and commands over its serial line, one
  HIL_SENSOR per tick, its HIL_ACTUATOR and EVENTs back); `NativeHil` and `SimHil` (the AVR ELF
  under simavr in lock-step) supply the transport.
- `replay(board, maze, ticks, params, label)`: feeds the board the recorded frames and asserts,
  tick by tick, exactly the same state, motor modes, PWM and events: both controllers compute in
  the same integers (docs/CONTROLLER.md), so there is no tolerance and no tie; `check_coverage`
  asks for every tick and cell of the run.
"""
from __future__ import annotations

import math
import os
import random
from dataclasses import dataclass, field

import protocol
from protocol import enum_value
from protocol.schema import ENUM_BY_NAME, PARAMS
from emulator.params import fixed_from_value

PARAM_INDEX = {param.name: index for index, param in enumerate(PARAMS)}
PARAM_DEFAULTS = {param.name: param.default for param in PARAMS}
CELL_ENTERED = enum_value("EventKind", "CELL_ENTERED")
RUN_ENDS = {enum_value("EventKind", "RUN_FINISHED"): "OK",       # the Result of the final ACK
            enum_value("EventKind", "RUN_FAILED"): "FAILED"}
RESULT_OK = enum_value("Result", "OK")
RESULT_IN_PROGRESS = enum_value("Result", "IN_PROGRESS")
ROBOT_STATE = ENUM_BY_NAME["RobotState"]
# the event fields both sides compute the same way (time_ms is the sensor frame's time)
EVENT_FIELDS = ("kind", "phase", "cell_x", "cell_y", "heading", "time_ms", "count", "turns",
                "floods", "duration_ms")

# The sub-range of each parameter the controller reads, as factors of its default: gains and
# the profile's rates widely, what ties the controller to the robot's real build (geometry, IR
# calibration) narrowly, as a robot's calibration would be off. side_kp (default 0: off) gets an
# absolute range; explore_until_proven a coin toss. Not drawn: the maze size and goal (from the
# maze), and what only the link reads (telemetry_rate_hz, hil_timeout_ms, battery_low_mv).
PARAM_FACTORS = {
    "control_period_ms": (0.8, 1.2),
    "kp_straight": (0.6, 1.6),
    "kd_straight": (0.5, 4.0),
    "kp_rotation": (0.6, 1.4),
    "kd_rotation": (0.5, 4.0),
    "profile_start_pwm": (0.85, 1.15),
    "profile_max_pwm": (0.8, 1.2),
    "profile_accel_pwm": (0.7, 1.6),
    "profile_decel_pwm": (0.7, 1.6),
    "profile_decel_counts": (0.6, 1.8),
    "turn_max_pwm": (0.8, 1.2),
    "speedrun_max_pwm": (0.85, 1.15),
    "encoder_counts_per_rev": (0.985, 1.015),
    "wheel_diameter_mm": (0.9985, 1.0015),       # of the diameter that keeps mm per count
    "wheel_base_mm": (0.9985, 1.0015),
    "wall_side_threshold_mm": (0.9, 1.1),
    "wall_front_threshold_mm": (0.9, 1.1),
    "align_front_target_mm": (0.9, 1.1),
    "align_kp": (0.6, 1.6),
    **{f"ir{sensor}_cal_{term}": spread for sensor in range(4)
       for term, spread in (("a", (0.99, 1.01)), ("b", (0.996, 1.004)), ("c", (0.965, 1.035)))},
}
SIDE_KP_RANGE = (0.05, 0.3)
SEPARATION = 0.15


def replay_seeds(default: tuple[int, ...]) -> tuple[int, ...]:
    """The parameter seeds to replay: `GS_REPLAY_SEED` (one seed or a comma-separated list)
    when set, else `default`."""
    chosen = os.environ.get("GS_REPLAY_SEED", "").strip()
    if not chosen:
        return default
    return tuple(int(seed) for seed in chosen.split(","))


def _range(name: str, values: dict[str, float]) -> tuple[float, float]:
    """The sub-range `name` is drawn from (PARAM_FACTORS), within the schema's range."""
    param = PARAMS[PARAM_INDEX[name]]
    centre = param.default
    if name == "wheel_diameter_mm":          # the encoder's counts are whole: mm per count kept
        centre *= values["encoder_counts_per_rev"] / PARAM_DEFAULTS["encoder_counts_per_rev"]
    if name == "side_kp":
        low, high = SIDE_KP_RANGE
    else:
        low, high = sorted(factor * centre for factor in PARAM_FACTORS[name])  # c < 0: swapped
    return max(low, param.min), min(high, param.max)


def _draw(rng: random.Random, name: str, low: float, high: float) -> float:
    """A value the board can hold (a whole number of its fixed-point steps)."""
    param = PARAMS[PARAM_INDEX[name]]
    if param.type == "F32":
        return fixed_from_value(param, rng.uniform(low, high)) / 2 ** param.frac_bits
    return float(rng.randint(math.ceil(low), math.floor(high)))


def draw_params(seed: int) -> dict[str, float]:
    """A parameter set for `seed`: each value apart from its default and from every other value
    by at least SEPARATION of the narrower sub-range of the two (so that a swap of any two, or a
    default used in place of a parameter, moves the outputs)."""
    rng = random.Random(seed)
    while True:                          # a set with no room left for a value: draw another
        values = _draw_apart(rng)
        if values is not None:
            values["explore_until_proven"] = float(rng.randint(0, 1))
            return values


def _draw_apart(rng: random.Random) -> dict[str, float] | None:
    values: dict[str, float] = {}
    widths: dict[str, float] = {}
    for name in (*PARAM_FACTORS, "side_kp"):
        low, high = _range(name, values)
        width = high - low
        others = [(PARAM_DEFAULTS[name], width)] + [(values[other], min(width, widths[other]))
                                                   for other in values]
        for _ in range(100):
            value = _draw(rng, name, low, high)
            if all(abs(value - other) >= SEPARATION * apart for other, apart in others):
                break
        else:
            return None
        values[name], widths[name] = value, width
    return values


def default_params() -> dict[str, float]:
    """The defaults, with the contest strategy (explore until the shortest path is proven)."""
    return {"explore_until_proven": 1.0}


@dataclass
class Start:
    """A run command the Python side gave before the next tick, the events it emitted and how
    the run ended (the Result name of its final ACK; None: still running at the last tick)."""
    command: str
    events: list
    args: tuple = ()
    result: str | None = None
    immediate: bool = False              # STOP / ESTOP: ACK OK at once, no run of its own


@dataclass
class Tick:
    sensors: object                      # emulator.physics.frames.SensorFrame
    pwm: tuple[int, int]
    modes: tuple[int, int]
    state: int
    cell: tuple[int, int, int]           # x, y, heading after the tick
    events: list = field(default_factory=list)


def event_tuples(events) -> list:
    return [tuple(getattr(e, f) for f in EVENT_FIELDS) for e in events]


def cells_entered(ticks: list) -> int:
    return sum(1 for t in ticks if isinstance(t, Tick) for e in t.events if e[0] == CELL_ENTERED)


def reference_physics(maze, seed):
    from emulator.physics import RobotPhysics
    from emulator.physics.config import RobotConfig
    return RobotPhysics(maze, config=RobotConfig(), seed=seed)


def recorded_tick(robot) -> Tick:
    """One tick of the robot (controller and physics) as the replay feeds and compares it."""
    controller = robot.controller
    tick = robot.tick()
    out = tick.actuators
    return Tick(tick.sensors, (out.pwm_left, out.pwm_right),
                (int(out.mode_left), int(out.mode_right)), controller.state,
                (controller.cell_x, controller.cell_y, controller.heading),
                event_tuples(tick.events))


def record_python_run(maze, max_ticks: int, params: dict[str, float] | None = None,
                      speed_run: bool = True, algorithm: int = 0,
                      target: tuple[int, int] | None = None) -> list:
    """The Python controller in the physics with `params` (name -> value; the rest default):
    exploration (search, explore, return) with the algorithm (0 flood fill, 1 DFS) to the target
    (None: the maze's goal), then the speed run; every tick's sensor frame and answer."""
    from emulator.device.maze_run import make_robot
    from emulator.params import ParamStore

    params = dict(params or default_params())
    explore = bool(params.pop("explore_until_proven", 1))
    # the reference physics (1 ms substeps, as the HIL plants), not the emulator's faster 4 ms
    # step: this compares the controllers, and extreme random parameters are where the
    # larger step's error shows (seed 13 on corpus-03 failed after 9 cells with it, 47 without)
    robot = make_robot(maze, seed=0, explore_until_proven=explore, params=ParamStore(params),
                       physics_factory=reference_physics)
    controller = robot.controller
    ticks: list = []
    starts = [("START_EXPLORE", lambda: controller.start_explore(algorithm, target))]
    if speed_run:
        starts.append(("SPEED_RUN", controller.speed_run))
    for name, start in starts:
        result, _ = start()
        assert result == "OK", f"Python's {name}: {result}"
        args = (algorithm, *(target or (255, 255))) if name == "START_EXPLORE" else ()
        run = Start(name, event_tuples(controller.drain_events()), args)
        ticks.append(run)
        ends: list[str] = []
        while len(ticks) < max_ticks:
            ticks.append(recorded_tick(robot))
            ends += [RUN_ENDS[e[0]] for e in ticks[-1].events if e[0] in RUN_ENDS]
            if not robot.run_active:
                run.result = ends[-1] if ends else None
                break
        if run.result != "OK":           # no speed run after a failed exploration
            break
    return ticks


# record_interrupted_run's interruptions: (the robot state the move is in, the share of the
# move's target done when the command comes); a forward before its cell boundary drives back to
# the centre it left, past it on to the next centre; a turn before half is undone, past it
# finished (docs/CONTROLLER.md, "A stop in the middle of a move")
INTERRUPT_POINTS = {"forward-behind": ("EXECUTE_FORWARD", 0.3),
                    "forward-past": ("EXECUTE_FORWARD", 0.75),
                    "turn-undone": ("EXECUTE_TURN", 0.25),
                    "turn-finished": ("EXECUTE_TURN", 0.75)}
SETTLE_TICKS = 30                        # after the interruption: the braked robot stands still


def record_interrupted_run(maze, max_ticks: int, params: dict[str, float] | None,
                           interrupt: str, point: str) -> list:
    """The Python controller in the physics (as record_python_run): a whole exploration with
    flood fill, then a second one with DFS, cut short by `interrupt` ("STOP" or "ESTOP") in the
    middle of the first move of the kind `point` names (INTERRUPT_POINTS) that begins after two
    cells were entered; the robot
    stands SETTLE_TICKS ticks, then STOP, RETURN_TO_START and the speed run. Every tick's sensor
    frame and answer, the commands as Start entries."""
    from emulator.controller import controller as controller_module
    from emulator.device.maze_run import make_robot
    from emulator.params import ParamStore

    state_name, fraction = INTERRUPT_POINTS[point]
    in_state = ROBOT_STATE.value(state_name)
    params = dict(params or default_params())
    explore = bool(params.pop("explore_until_proven", 1))
    robot = make_robot(maze, seed=0, explore_until_proven=explore, params=ParamStore(params),
                       physics_factory=reference_physics)
    controller = robot.controller
    motion = controller.motion
    ticks: list = []

    def command(name: str, call, args=(), immediate=False) -> Start:
        result, _ = call()
        assert result == "OK", f"Python's {name}: {result}"
        start = Start(name, event_tuples(controller.drain_events()), args, "OK" if immediate
                      else None, immediate)
        ticks.append(start)
        return start

    def run_ticks(run: Start | None, count: int | None = None, until=None) -> None:
        ends: list[str] = []
        for _ in range(max_ticks if count is None else count):
            assert len(ticks) < max_ticks, f"more than {max_ticks} ticks"
            ticks.append(recorded_tick(robot))
            ends += [RUN_ENDS[e[0]] for e in ticks[-1].events if e[0] in RUN_ENDS]
            if until is not None and until():
                return
            if count is None and not robot.run_active:
                assert until is None, f"the run ended before the {point} point: {ends}"
                run.result = ends[-1] if ends else None
                return

    run = command("START_EXPLORE", lambda: controller.start_explore(0, None), (0, 255, 255))
    run_ticks(run)
    assert run.result == "OK", f"the first exploration ended {run.result}"
    run = command("START_EXPLORE", lambda: controller.start_explore(1, None), (1, 255, 255))
    armed = []                           # two cells done, then a move of that kind begins

    def at_point() -> bool:
        if controller.state != in_state:
            if controller.run_moves >= 2:
                armed.append(True)
            return False
        return bool(armed) and 0 < motion.target_q4 and \
            motion.progress_q4 > fraction * motion.target_q4

    run_ticks(run, until=at_point)
    run.result = "FAILED"                # the link's final ACK of a run a stop cut short
    command(interrupt, controller.estop if interrupt == "ESTOP" else controller.stop,
            immediate=True)
    expected = "RECENTRE_FORWARD" if state_name == "EXECUTE_FORWARD" else "RECENTRE_TURN"
    assert controller.recentre == getattr(controller_module, expected), \
        f"the {interrupt} at {point} left no move to recentre"
    run_ticks(None, count=SETTLE_TICKS)
    command("STOP", controller.stop, immediate=True)
    for name, call in (("RETURN_TO_START", controller.return_to_start),
                       ("SPEED_RUN", controller.speed_run)):
        run = command(name, call)
        run_ticks(run)
        assert run.result == "OK", f"Python's {name} after the {interrupt} ended {run.result}"
    return ticks


class HilBoard:
    """A firmware build as a HIL board; subclasses give `_write(bytes)` and `_advance(ms) ->
    bytes` (run the board `ms` milliseconds and return what it sent meanwhile)."""

    REPLY_MS = 50                         # the longest wait for an ACK or a HIL_ACTUATOR
    LINK_PARAMS: dict[str, float] = {}    # parameters of the link only (the controller's alike)

    def __init__(self) -> None:
        self.decoder = protocol.StreamDecoder()
        self.seq = 0
        self.inbox: list = []

    def _write(self, data: bytes) -> None:
        raise NotImplementedError

    def _advance(self, ms: int) -> bytes:
        raise NotImplementedError

    def transit_ms(self, frame_bytes: int) -> int:
        """How long the board may run before a frame of `frame_bytes` it was sent can have been
        answered (the line's time for it)."""
        return 1

    def send(self, message) -> tuple[int, int]:
        """Sends `message`; returns its sequence number and its length on the line."""
        seq = self.seq
        self.seq = (self.seq + 1) & 0xFF
        frame = protocol.encode(message, seq)
        self._write(frame)
        return seq, len(frame)

    def pump(self, ms: int = 1) -> int:
        """Runs the board; returns the number of bytes it sent meanwhile."""
        data = self._advance(ms)
        self.inbox += [packet.message for packet in self.decoder.feed(data)]
        return len(data)

    def wait_for(self, cls, timeout_ms: int = 5000):
        """Runs the board until a message of type `cls` arrives; returns it."""
        for _ in range(timeout_ms):
            self.pump(1)
            found = self.take(cls)
            if found:
                return found[0]
        raise AssertionError(f"no {cls.__name__} within {timeout_ms} ms")

    def take(self, cls) -> list:
        found = [m for m in self.inbox if isinstance(m, cls)]
        self.inbox = [m for m in self.inbox if not isinstance(m, cls)]
        return found

    def drain(self, max_ms: int = 100) -> None:
        """Runs the board until its line has been quiet for a millisecond (every frame out)."""
        for _ in range(max_ms):
            if self.pump(1) == 0:
                return

    def request(self, message) -> protocol.Ack:
        seq, length = self.send(message)
        self.pump(self.transit_ms(length))
        for _ in range(self.REPLY_MS):
            acks = [a for a in self.inbox if isinstance(a, protocol.Ack) and a.acked_seq == seq]
            if acks:
                self.inbox.remove(acks[0])
                return acks[0]
            self.pump(1)
        raise AssertionError(f"no ACK for {message}")

    def final_ack(self, ack: protocol.Ack) -> protocol.Ack | None:
        """The final ACK (not IN_PROGRESS) for the long command `ack` answered, waited for
        REPLY_MS at most (None when none came)."""
        for _ in range(self.REPLY_MS):
            finals = [a for a in self.take(protocol.Ack) if a.acked_seq == ack.acked_seq
                      and a.acked_type == ack.acked_type and a.result != RESULT_IN_PROGRESS]
            if finals:
                return finals[-1]
            self.pump(1)
        return None

    def set_param(self, name: str, value: float) -> None:
        ack = self.request(protocol.ParamSet(index=PARAM_INDEX[name], value=float(value)))
        assert ack.result == RESULT_OK, f"{name} = {value}: {ack}"

    def command(self, name: str, a=0, b=0, c=0) -> protocol.Ack:
        return self.request(protocol.Command(command=enum_value("Command", name), arg_a=a, arg_b=b,
                                             arg_c=c, arg_value=0))

    def tick(self, number: int, sensors, expected_events: int = 0) -> tuple[object, list]:
        """One HIL_SENSOR; returns the HIL_ACTUATOR and the EVENTs that followed it, once the
        answer and `expected_events` events are in (more would show in the next tick's)."""
        _, length = self.send(protocol.HilSensor(tick=number, time_ms=sensors.time_ms,
                                                 ir_raw=tuple(sensors.ir_raw),
                                                 encoder_left=sensors.encoder_left,
                                                 encoder_right=sensors.encoder_right,
                                                 battery_mv=sensors.battery_mv))
        self.pump(self.transit_ms(length))
        answer = None
        for _ in range(self.REPLY_MS):
            if answer is None:
                answers = self.take(protocol.HilActuator)
                assert [a.tick for a in answers] in ([], [number]), \
                    f"HIL_ACTUATOR for ticks {[a.tick for a in answers]}, expected {number}"
                answer = answers[0] if answers else None
            if answer is not None and \
                    sum(isinstance(m, protocol.Event) for m in self.inbox) >= expected_events:
                break
            self.pump(1)
        if answer is None:
            raise AssertionError(f"no HIL_ACTUATOR for tick {number}")
        return answer, event_tuples(self.take(protocol.Event))


class NativeHil(HilBoard):
    """The native build (tests/firmware_native.py), powered on with its defaults."""

    def __init__(self, fw) -> None:
        super().__init__()
        self.fw = fw
        fw.set_tx_bytes_per_ms(100)      # a fast line: nothing waits for TX space
        fw.power_on(keep_eeprom=False)
        self.pump(5)

    def _write(self, data: bytes) -> None:
        self.fw.send(data)

    def _advance(self, ms: int) -> bytes:
        self.fw.advance_ms(ms)
        return self.fw.receive()


class SimHil(HilBoard):
    """The AVR ELF in simavr, lock-stepped (groundstation.sim.SimAvr(..., lockstep=True)):
    the host's bytes go into its pty (`port`, a pyserial port opened with timeout 0) and enter
    the USART at 115200 baud while it runs; what it sent is in the pty when a step returns."""

    LINE_BYTES_PER_MS = 6                 # what simavr's USART moves at 115200 baud with U2X
    ANSWER_BYTES = 16                     # an ACK or HIL_ACTUATOR frame, about
    # no TELEMETRY (it is not compared): it would take some 40 % of the line's time
    LINK_PARAMS = {"telemetry_rate_hz": 0}

    def __init__(self, sim, port) -> None:
        super().__init__()
        self.sim = sim
        self.port = port
        self.wait_for(protocol.Hello)    # the boot's HELLO: its receiver is on

    def transit_ms(self, frame_bytes: int) -> int:
        return max(1, (frame_bytes + self.ANSWER_BYTES) // self.LINE_BYTES_PER_MS)

    def _write(self, data: bytes) -> None:
        self.port.write(data)
        self.port.flush()

    def _advance(self, ms: int) -> bytes:
        self.sim.step_ms(ms)
        return self.port.read(65536)


def describe(label: str, number: int, python: Tick) -> str:
    x, y, h = python.cell
    return (f"{label}tick {number} (t = {python.sensors.time_ms} ms, Python in "
            f"{ROBOT_STATE.name_of(python.state)} at ({x},{y}) facing {'NESW'[h]})")


def check_tick(where: str, python: Tick, answer, events: list) -> None:
    """The board's answer to one tick against Python's."""
    assert answer.state == python.state, f"{where}: the firmware is in {ROBOT_STATE.name_of(answer.state)}"
    assert (answer.mode_left, answer.mode_right) == python.modes, \
        f"{where}: motor modes {answer.mode_left, answer.mode_right}, Python {python.modes}"
    assert (answer.pwm_left, answer.pwm_right) == python.pwm, \
        f"{where}: PWM {answer.pwm_left, answer.pwm_right}, Python {python.pwm}"
    assert events == python.events, f"{where}: events {events}, Python {python.events}"


def configure(board: HilBoard, maze, params: dict[str, float]) -> None:
    """The maze, its goal rectangle and `params` on the board, then HIL mode."""
    xs = [x for x, _ in maze.goal]
    ys = [y for _, y in maze.goal]
    values = {"maze_width": maze.width, "maze_height": maze.height,
              "goal_x": min(xs), "goal_y": min(ys), "goal_width": max(xs) - min(xs) + 1,
              "goal_height": max(ys) - min(ys) + 1, **board.LINK_PARAMS, **params}
    for name, value in values.items():
        board.set_param(name, value)
    assert board.command("SET_MODE", 1).result == RESULT_OK
    board.drain()
    board.take(protocol.Event)


def _check_final_ack(board: HilBoard, running: tuple, label: str) -> None:
    """The run `running` (its Start and first ACK) ended on the board as it did in Python."""
    start, ack = running
    final = board.final_ack(ack)
    assert final is not None and final.result == enum_value("Result", start.result), \
        f"{label}{start.command} ended with {final}, Python's with {start.result}"


@dataclass
class Replayed:
    """What a replay compared: ticks and the cells the board entered meanwhile."""
    ticks: int
    cells: int


def check_coverage(replayed: Replayed, python_ticks: list, min_cells: int) -> None:
    """The replay compared every tick of the run, and more than `min_cells` cells (all of the
    run's)."""
    assert replayed.ticks == len(python_ticks) and replayed.cells > min_cells, \
        (f"compared {replayed.ticks} of {len(python_ticks)} ticks and {replayed.cells} cells "
         f"(all and more than {min_cells} expected)")
    assert replayed.cells == cells_entered(python_ticks)


def replay(board: HilBoard, maze, python_ticks: list, params: dict[str, float] | None = None,
           label: str = "") -> Replayed:
    """Feed the board the Python run's frames (recorded with the same `params`); assert equality
    tick by tick, failures prefixed with `label`."""
    configure(board, maze, params or default_params())
    cells = 0
    running = None                       # the long command running and its first ACK
    for number, python in enumerate(python_ticks, start=1):
        if isinstance(python, Start) and python.immediate:   # STOP / ESTOP before this tick
            ack = board.command(python.command)
            assert ack.result == RESULT_OK, f"{label}{python.command}: {ack}"
            if running is not None:      # the run it ended: its final ACK
                _check_final_ack(board, running, label)
                running = None
            board.drain()
            events = event_tuples(board.take(protocol.Event))
            assert events == python.events, \
                f"{label}{python.command}: events {events}, Python {python.events}"
            continue
        if isinstance(python, Start):    # the Python side started a run before this tick
            if running is not None:
                _check_final_ack(board, running, label)
            ack = board.command(python.command, *python.args)
            assert ack.result == RESULT_IN_PROGRESS, f"{label}{python.command}: {ack}"
            running = (python, ack)
            board.drain()
            events = event_tuples(board.take(protocol.Event))
            assert events == python.events, \
                f"{label}{python.command}: events {events}, Python {python.events}"
            continue
        answer, events = board.tick(number, python.sensors, len(python.events))
        check_tick(describe(label, number, python), python, answer, events)
        cells += sum(1 for e in events if e[0] == CELL_ENTERED)
    board.drain()
    events = event_tuples(board.take(protocol.Event))
    assert not events, f"{label}events after the last tick: {events}"
    if running is not None and running[0].result is not None:
        _check_final_ack(board, running, label)
    return Replayed(len(python_ticks), cells)
