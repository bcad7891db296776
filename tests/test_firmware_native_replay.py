"""Differential test of the whole controller: the firmware (native build, in HIL mode, through its
protocol handler) and the Python controller (emulator/controller/) fed the same recorded sensor
frames, compared tick by tick: motor outputs, state, cell, heading and events.

The frames come from the Python controller closing its loop through the physics (the emulator's
full-physics run, `emulator.device.maze_run.make_robot`), so they are exactly what the HIL loop
would feed a board that behaves like the reference; the first tick where the firmware answers
differently is the first divergence, named with its time, state and cell.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import pytest

import protocol
from protocol import enum_value
from protocol.schema import PARAMS
from emulator.maze import load_maze

from tests.conftest import require_tools

pytestmark = pytest.mark.timeout(300)

CLASSIC = Path(__file__).resolve().parent.parent.parent / "shared" / "mazefiles" / "classic"
PARAM_INDEX = {param.name: index for index, param in enumerate(PARAMS)}
CELL_ENTERED = enum_value("EventKind", "CELL_ENTERED")
STATE_NAMES = ("IDLE", "SENSE_UPDATE", "EXECUTE_TURN", "EXECUTE_FORWARD", "ALIGN_FRONT",
               "REACHED_GOAL")
PWM_TOLERANCE = 1          # f32 (AVR) against f64 (Python): a rounding step at most
# the event fields both sides compute the same way (time_ms is the sensor frame's time)
EVENT_FIELDS = ("kind", "phase", "cell_x", "cell_y", "heading", "time_ms", "count", "turns",
                "floods", "duration_ms")


@dataclass
class Start:
    """A run command the Python side gave before the next tick, and the events it emitted."""
    command: str
    events: list
    args: tuple = ()


@dataclass
class Tick:
    sensors: object                      # emulator.physics.frames.SensorFrame
    pwm: tuple[int, int]
    modes: tuple[int, int]
    state: int
    cell: tuple[int, int, int]           # x, y, heading after the tick
    events: list = field(default_factory=list)


def _events(events) -> list:
    return [tuple(getattr(e, f) for f in EVENT_FIELDS) for e in events]


def record_python_run(maze, max_ticks: int, speed_run: bool = True, algorithm: int = 0,
                      target: tuple[int, int] | None = None) -> list:
    """The Python controller in the physics: exploration (search, explore, return) with the
    algorithm (0 flood fill, 1 DFS) to the target (None: the maze's goal), then the speed run;
    every tick's sensor frame and the controller's answer."""
    from emulator.device.maze_run import make_robot

    robot = make_robot(maze, seed=0)
    controller = robot.controller
    ticks: list = []
    starts = [("START_EXPLORE", lambda: controller.start_explore(algorithm, target))]
    if speed_run:
        starts.append(("SPEED_RUN", controller.speed_run))
    for name, start in starts:
        result, _ = start()
        assert result == "OK"
        args = (algorithm, *(target or (255, 255))) if name == "START_EXPLORE" else ()
        ticks.append(Start(name, _events(controller.drain_events()), args))
        while len(ticks) < max_ticks:
            tick = robot.tick()
            out = tick.actuators
            ticks.append(Tick(tick.sensors, (out.pwm_left, out.pwm_right),
                              (int(out.mode_left), int(out.mode_right)), controller.state,
                              (controller.cell_x, controller.cell_y, controller.heading),
                              _events(tick.events)))
            if not robot.run_active:
                break
    return ticks


class NativeHil:
    """The native firmware as a HIL board: parameters and commands over its serial line, one
    HIL_SENSOR per tick, its HIL_ACTUATOR and EVENTs back."""

    def __init__(self, fw) -> None:
        self.fw = fw
        self.decoder = protocol.StreamDecoder()
        self.seq = 0
        self.inbox: list = []
        fw.set_tx_bytes_per_ms(100)      # a fast line: nothing waits for TX space
        fw.power_on(keep_eeprom=False)
        self.pump(5)

    def send(self, message) -> int:
        seq = self.seq
        self.seq = (self.seq + 1) & 0xFF
        self.fw.send(protocol.encode(message, seq))
        return seq

    def pump(self, ms: int = 1) -> None:
        self.fw.advance_ms(ms)
        self.inbox += [packet.message for packet in self.decoder.feed(self.fw.receive())]

    def take(self, cls) -> list:
        found = [m for m in self.inbox if isinstance(m, cls)]
        self.inbox = [m for m in self.inbox if not isinstance(m, cls)]
        return found

    def request(self, message) -> protocol.Ack:
        seq = self.send(message)
        for _ in range(50):
            self.pump(1)
            acks = [a for a in self.inbox if isinstance(a, protocol.Ack) and a.acked_seq == seq]
            if acks:
                self.inbox.remove(acks[0])
                return acks[0]
        raise AssertionError(f"no ACK for {message}")

    def final_ack(self, ack: protocol.Ack) -> protocol.Ack | None:
        """The final ACK (not IN_PROGRESS) received so far for the long command `ack` answered."""
        finals = [a for a in self.take(protocol.Ack) if a.acked_seq == ack.acked_seq
                  and a.acked_type == ack.acked_type and a.result != enum_value("Result", "IN_PROGRESS")]
        return finals[-1] if finals else None

    def set_param(self, name: str, value: float) -> None:
        ack = self.request(protocol.ParamSet(index=PARAM_INDEX[name], value=float(value)))
        assert ack.result == enum_value("Result", "OK"), f"{name} = {value}: {ack}"

    def command(self, name: str, a=0, b=0, c=0) -> protocol.Ack:
        return self.request(protocol.Command(command=enum_value("Command", name), arg_a=a, arg_b=b,
                                             arg_c=c, arg_value=0))

    def tick(self, number: int, sensors) -> tuple[protocol.HilActuator, list]:
        self.send(protocol.HilSensor(tick=number, time_ms=sensors.time_ms,
                                     ir_raw=tuple(sensors.ir_raw),
                                     encoder_left=sensors.encoder_left,
                                     encoder_right=sensors.encoder_right,
                                     battery_mv=sensors.battery_mv))
        for _ in range(20):
            self.pump(1)
            answers = self.take(protocol.HilActuator)
            if answers:
                assert [a.tick for a in answers] == [number]
                # the tick's events follow its answer, as fast as the TX buffer lets them
                for _ in range(10):
                    before = len(self.inbox)
                    self.pump(1)
                    if len(self.inbox) == before:
                        break
                return answers[0], _events(self.take(protocol.Event))
        raise AssertionError(f"no HIL_ACTUATOR for tick {number}")


def describe(number: int, python: Tick) -> str:
    x, y, h = python.cell
    return (f"tick {number} (t = {python.sensors.time_ms} ms, Python in {STATE_NAMES[python.state]} "
            f"at ({x},{y}) facing {'NESW'[h]})")


def replay(fw, maze, python_ticks: list[Tick]) -> int:
    """Feed the firmware the Python run's frames; assert equality tick by tick. Returns the
    number of cells the firmware entered."""
    board = NativeHil(fw)
    for name, value in (("maze_width", maze.width), ("maze_height", maze.height),
                        ("explore_until_proven", 1)):
        board.set_param(name, value)
    xs = [x for x, _ in maze.goal]
    ys = [y for _, y in maze.goal]
    for name, value in (("goal_x", min(xs)), ("goal_y", min(ys)),
                        ("goal_width", max(xs) - min(xs) + 1),
                        ("goal_height", max(ys) - min(ys) + 1)):
        board.set_param(name, value)
    assert board.command("SET_MODE", 1).result == enum_value("Result", "OK")
    board.take(protocol.Event)
    cells = 0
    running = None                       # the long command running and its first ACK
    for number, python in enumerate(python_ticks, start=1):
        if isinstance(python, Start):    # the Python side started a run before this tick
            if running is not None:      # the last run ended well: its final ACK says OK
                final = board.final_ack(running[1])
                assert final is not None and final.result == enum_value("Result", "OK"), \
                    f"{running[0]} ended with {final}"
            ack = board.command(python.command, *python.args)
            assert ack.result == enum_value("Result", "IN_PROGRESS"), f"{python.command}: {ack}"
            running = (python.command, ack)
            board.pump(1)
            events = _events(board.take(protocol.Event))
            assert events == python.events, f"{python.command}: events {events}, Python {python.events}"
            continue
        answer, events = board.tick(number, python.sensors)
        where = describe(number, python)
        assert answer.state == python.state, \
            f"{where}: the firmware is in {STATE_NAMES[answer.state]}"
        assert (answer.mode_left, answer.mode_right) == python.modes, \
            f"{where}: motor modes {answer.mode_left, answer.mode_right}, Python {python.modes}"
        assert abs(answer.pwm_left - python.pwm[0]) <= PWM_TOLERANCE and \
            abs(answer.pwm_right - python.pwm[1]) <= PWM_TOLERANCE, \
            f"{where}: PWM {answer.pwm_left, answer.pwm_right}, Python {python.pwm}"
        assert events == python.events, f"{where}: events {events}, Python {python.events}"
        cells += sum(1 for e in events if e[0] == CELL_ENTERED)
    if running is not None and python_ticks and not isinstance(python_ticks[-1], Start) and \
            python_ticks[-1].state == 0:  # the Python run ended: so did the firmware's, well
        board.pump(2)
        final = board.final_ack(running[1])
        assert final is not None and final.result == enum_value("Result", "OK"), \
            f"{running[0]} ended with {final}"
    return cells


@pytest.fixture(scope="module")
def fw():
    require_tools("g++", "make")
    from tests import firmware_native
    return firmware_native.load()


def test_paper_4x4_search_return_and_speed_run_tick_by_tick(fw):
    maze = load_maze("paper-4x4")
    ticks = record_python_run(maze, max_ticks=40_000)
    python_cells = sum(1 for t in ticks for e in t.events if e[0] == CELL_ENTERED)
    assert python_cells > 10
    assert replay(fw, maze, ticks) == python_cells


def test_paper_4x4_dfs_to_a_target_tick_by_tick(fw):
    maze = load_maze("paper-4x4")
    ticks = record_python_run(maze, max_ticks=40_000, algorithm=1, target=(3, 0))
    python_cells = sum(1 for t in ticks for e in t.events if e[0] == CELL_ENTERED)
    assert replay(fw, maze, ticks) == python_cells > 5


@pytest.mark.parametrize("name", ("kirei", "test-maze-classic", "sec93"))
def test_classic_maze_run_tick_by_tick(fw, name):
    """The classic mazes of the HIL suite, whole (search, explore, return, speed run: about
    5,000-14,000 ticks, a few seconds): under simavr the old firmware left the emulator's moves at
    kirei's move 4, test-maze-classic's 8 and sec93's 12."""
    path = CLASSIC / f"{name}.txt"
    if not path.is_file():
        pytest.skip(f"{path} is missing (the shared maze files sit beside the repository)")
    maze = load_maze(str(path))
    ticks = record_python_run(maze, max_ticks=60_000)
    python_cells = sum(1 for t in ticks for e in t.events if e[0] == CELL_ENTERED)
    assert replay(fw, maze, ticks) == python_cells > 40
