"""`gs hil PORT --maze NAME|FILE`: hardware in the loop: the host's physics, the board's controller.

The host runs the emulator's robot physics and sensor model in the chosen maze and closes the
loop with the board on PORT through the HIL messages (one HIL_SENSOR / HIL_ACTUATOR exchange per
control tick, lock-stepped). It explores (flood fill or DFS, to the maze's goal or --target),
returns, runs the speed run, and prints the outcome: goal and start reached, the speed run
against the true shortest path, the moves against the cell-level simulator's, collisions,
simulated seconds per wall second and the board's DIAGNOSTICS. PORT is anything the link opens:
`gs sim`'s or `gs emulate --headless`'s pty, /dev/ttyUSB0, emu://MAZE.

`gs hil --pins [ELF] --maze NAME` is the pin-level co-simulation instead: the firmware ELF
(default: the one `make -C arduino` builds) runs in simavr lock-stepped to the physics, which
drives its ADC and encoder pins and reads its PWM and direction pins. docs/HIL.md has the details.
Without --headless the TUI shows the run with the true maze beneath. Exit code 0 = success.
"""
from __future__ import annotations

import json
import sys
import threading

from groundstation.cli import UserError


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "hil", help="hardware in the loop: run a maze with the host's physics and a board's "
                    "controller (HIL messages or simavr pins)",
        description=__doc__.splitlines()[0])
    parser.add_argument("port", nargs="?", help="the board: serial port, pty or URL "
                                                "(not with --pins)")
    parser.add_argument("--maze", required=True, metavar="NAME|FILE",
                        help="built-in or corpus maze name, mazefiles:classic/NAME or a maze file "
                             "(the true maze of the physics)")
    parser.add_argument("--algorithm", choices=("floodfill", "dfs"), default="floodfill")
    parser.add_argument("--target", metavar="X,Y", help="explore to this cell instead of the "
                                                        "maze's goal area")
    parser.add_argument("--pins", nargs="?", const="", default=None, metavar="ELF",
                        help="pin-level co-simulation of the firmware ELF under simavr "
                             "(default ELF: arduino/build/micromouse.elf)")
    parser.add_argument("--step-ms", type=int, default=1, metavar="MS",
                        help="--pins: simulated milliseconds per lock-step (default 1)")
    parser.add_argument("--seed", type=int, default=0, help="sensor noise seed of the physics")
    parser.add_argument("--no-speed-run", action="store_true", help="stop after the exploration")
    parser.add_argument("--hil-timeout-ms", type=int, default=2000, metavar="MS",
                        help="the board's HIL failsafe during the run (default 2000; restored "
                             "afterwards)")
    parser.add_argument("--wall-timeout", type=float, default=1800.0, metavar="S",
                        help="give up a phase after this many wall-clock seconds")
    parser.add_argument("--headless", action="store_true", help="no TUI: print progress lines")
    parser.add_argument("--json", action="store_true",
                        help="print the outcome as one JSON object (progress goes to stderr)")
    parser.set_defaults(func=run)


def parse_target(text: str | None, maze) -> tuple[int, int] | None:
    from emulator.maze.cells import parse_cell

    if text is None:
        return None
    try:
        return parse_cell(text, maze.width, maze.height)
    except ValueError as error:
        raise UserError(f"--target: {error} {maze.name}".rstrip()) from None


def _load_maze(name: str):
    from emulator.maze import MazeError, load_maze
    try:
        return load_maze(name)
    except MazeError as error:
        raise UserError(str(error)) from None


def _options(args, maze):
    from groundstation.hil import HilOptions

    if not 20 <= args.hil_timeout_ms <= 5000:
        raise UserError(f"--hil-timeout-ms {args.hil_timeout_ms}: the board accepts 20..5000")
    if args.step_ms < 1:
        raise UserError(f"--step-ms {args.step_ms}: must be at least 1")
    return HilOptions(algorithm=args.algorithm, target=parse_target(args.target, maze),
                      hil_timeout_ms=args.hil_timeout_ms, wall_timeout_s=args.wall_timeout,
                      speed_run=not args.no_speed_run)


def run(args) -> int:
    maze = _load_maze(args.maze)
    options = _options(args, maze)
    if args.pins is not None and args.port:
        raise UserError("give either PORT (protocol HIL) or --pins [ELF] (co-simulation), not both")
    if args.pins is None and not args.port:
        raise UserError("which board? give PORT (e.g. /dev/ttyUSB0, gs sim's pty) or --pins [ELF]")
    headless = args.headless or args.json or not sys.stdout.isatty()
    progress_stream = sys.stderr if args.json else sys.stdout

    def say(line: str) -> None:
        if headless:
            print(line, file=progress_stream, flush=True)

    if args.pins is not None:
        outcome = _run_pins(args, maze, options, say, headless)
    else:
        outcome = _run_protocol(args, maze, options, say, headless)
    if args.json:
        print(json.dumps(outcome.to_record()), flush=True)
    else:
        for line in outcome.lines():
            print(line, flush=True)
    return 0 if outcome.success else 1


def _run_protocol(args, maze, options, say, headless):
    from groundstation.hil import run_protocol
    from groundstation.link import BoardClient, Link, LinkError

    link = Link(args.port)
    try:
        link.open()
    except LinkError as error:
        raise UserError(str(error)) from None
    client = BoardClient(link)
    try:
        say(f"connected to {args.port}: {_describe_hello(link.hello)}")
        return _with_view(client, maze, headless,
                          lambda: run_protocol(client, maze, options, say, seed=args.seed))
    finally:
        client.close()
        link.close()


def _run_pins(args, maze, options, say, headless):
    from groundstation.hil import PinCosim
    from groundstation.link import LinkError
    from groundstation.sim import DEFAULT_FIRMWARE_ELF, SimBuildFailed, SimError, SimToolsMissing

    elf = args.pins or str(DEFAULT_FIRMWARE_ELF)
    try:
        cosim = PinCosim(elf, maze, seed=args.seed, step_ms=args.step_ms).start()
    except SimToolsMissing as error:
        raise UserError(str(error)) from None
    except (SimBuildFailed, SimError, LinkError) as error:
        raise UserError(f"{elf}: {error}".replace("\n", " | ")) from None
    try:
        say(f"co-simulating {elf} in simavr: {_describe_hello(cosim.client.hello)}")
        return _with_view(cosim.client, maze, headless, lambda: cosim.run(options, say))
    finally:
        cosim.close()


def _describe_hello(hello) -> str:
    from protocol.schema import ENUM_BY_NAME
    kind = ENUM_BY_NAME["BoardKind"].name_of(hello.board_kind)
    return (f"{kind.lower()} firmware {hello.firmware_major}.{hello.firmware_minor}."
            f"{hello.firmware_patch}, boot {hello.boot_count}")


def _with_view(client, maze, headless: bool, work):
    """Run `work()` here (headless) or in a thread while the TUI shows the board and the true
    maze; quitting the TUI stops the robot and ends the run."""
    if headless:
        return work()
    from groundstation.tui import run_tui
    from groundstation.tui.source import ClientSource

    result: dict = {}

    def target():
        try:
            result["outcome"] = work()
        except BaseException as error:  # handed to the main thread
            result["error"] = error

    worker = threading.Thread(target=target, name="hil-run", daemon=True)
    worker.start()
    run_tui(ClientSource(client, true_maze=maze), true_maze=maze)
    if worker.is_alive():
        try:
            client.stop()
        except Exception:
            pass
        worker.join(60.0)
    if "error" in result:
        raise result["error"]
    if "outcome" not in result:
        raise UserError("the TUI was closed before the run ended")
    return result["outcome"]
