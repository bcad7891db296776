"""`gs bench hil [--mazes M,...] [--modes protocol,pins] [--elf ELF] [--json]`: the firmware
under simavr in the HIL loop, against the emulator's own board, maze by maze.

For each maze (default paper-4x4 and the quick corpus mazes corpus-01..03, groundstation/hil/
mazes.py; any name load_maze takes, `mazefiles:classic/NAME` too) it runs a whole HIL maze run
(exploration until the path is proven, return, speed run) with the code `gs hil` uses
(groundstation/hil):

- firmware, `protocol`: the ELF free-running in the simavr harness behind its pty (as `gs sim`),
  closed through HIL_SENSOR / HIL_ACTUATOR (`run_protocol`);
- firmware, `pins`: the ELF lock-stepped in the harness, the physics on its pins (`PinCosim`);
- the peer, once per maze: the emulator's own board in this process (`emu://MAZE?speed=fast`),
  protocol HIL.

One row per run: success (goal, return, speed run = the shortest path), simulated s, wall s,
simulated s per wall s; for the firmware its DIAGNOSTICS (flood_cycles, tick_cycles_max,
stack_free_bytes) and in pin mode the harness's debug-pin regions (1 = control tick, 2 = flood
fill) and stack paint. Then the ratios firmware / emulator of simulated s per wall s. The default
ELF is built first (`make -C arduino`, as `gs firmware build`). `--json` prints one JSON object.
Exit code 0 when every run succeeded, 1 when one did not. Every process started is ended, also
on an error or Ctrl-C.
"""
from __future__ import annotations

import json
import signal
import sys
import threading
import time
import urllib.parse
from pathlib import Path

from groundstation.cli import UserError

MODES = ("protocol", "pins")
FIRMWARE_BOARD = "firmware (simavr)"
EMULATOR_BOARD = "emulator (emu://)"


def register_target(targets) -> None:
    from groundstation.hil.mazes import HIL_MAZES

    parser = targets.add_parser("hil", help="firmware under simavr in the HIL loop (protocol and "
                                            "pin level) against the emulator's own board",
                                 description=__doc__.splitlines()[0].replace("`", ""))
    parser.add_argument("--mazes", default=",".join(HIL_MAZES), metavar="M,...",
                        help=f"comma-separated mazes (default {', '.join(HIL_MAZES)}): "
                             f"built-in or corpus names, mazefiles:classic/NAME (after gs maze "
                             f"fetch) or files")
    parser.add_argument("--modes", default=",".join(MODES), metavar="MODE,...",
                        help="comma-separated firmware modes: protocol (HIL messages), pins "
                             "(pin-level co-simulation) (default: both)")
    parser.add_argument("--elf", metavar="ELF",
                        help="firmware ELF (default: build arduino/build/micromouse.elf with "
                             "make -C arduino)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(func=run)


def _split(text: str, what: str) -> list[str]:
    items = [item.strip() for item in text.split(",") if item.strip()]
    if not items:
        raise UserError(f"--{what} {text!r}: give at least one")
    return items


def parse_modes(text: str) -> list[str]:
    modes = _split(text, "modes")
    for mode in modes:
        if mode not in MODES:
            raise UserError(f"--modes: unknown mode {mode!r} (known: {', '.join(MODES)})")
    return list(dict.fromkeys(modes))


def load_mazes(text: str) -> list[tuple[str, object]]:
    """(name, Maze) per name in --mazes (any name load_maze takes); UserError naming a bad one."""
    from emulator.maze import MazeError, load_maze

    mazes = []
    for name in dict.fromkeys(_split(text, "mazes")):
        try:
            mazes.append((name, load_maze(name)))
        except (MazeError, OSError) as error:
            raise UserError(f"--mazes {name}: {error}") from None
    return mazes


def firmware_elf(elf: str | None) -> Path:
    """The ELF to run: --elf as given, or the sketch built now; the harness built first, so that
    a missing simavr says so in one line."""
    from groundstation.commands import firmware
    from groundstation.sim import SimBuildFailed, SimToolsMissing, ensure_harness

    try:
        ensure_harness()
    except SimToolsMissing as error:
        raise UserError(str(error)) from None
    except SimBuildFailed as error:
        raise UserError(str(error).replace("\n", " | ")) from None
    if elf is None:
        return firmware.build(quiet=True)
    path = Path(elf)
    if not path.is_file():
        raise UserError(f"--elf {elf}: no such firmware ELF")
    return path


# ---------------------------------------------------------------------------- the runs

def _protocol_over(port: str, maze, options):
    """Protocol HIL with the board on `port` (a pty or an emu:// URL), as `gs hil PORT`."""
    from groundstation.hil import run_protocol
    from groundstation.link import BoardClient, Link

    link = Link(port)
    link.open()
    try:
        client = BoardClient(link)
        try:
            return run_protocol(client, maze, options)
        finally:
            client.close()
    finally:
        link.close()


def run_emulator(maze_path: str, maze, options):
    """The peer: the emulator's own board in this process, as fast as it goes."""
    url = f"emu://{urllib.parse.quote(maze_path)}?speed=fast"
    return _protocol_over(url, maze, options)


def run_firmware_protocol(elf: Path, maze, options):
    """The ELF free-running in the harness behind its pty (reset when the port opens, as `gs sim`
    and a Nano), driven through the HIL messages."""
    from groundstation.sim import SimAvr

    sim = SimAvr(elf, reset_on_open=True)
    try:
        sim.start()
        return _protocol_over(sim.pty_path, maze, options)
    finally:
        sim.stop()


def run_firmware_pins(elf: Path, maze, options):
    """The ELF lock-stepped in the harness, the physics on its pins (`gs hil --pins`)."""
    from groundstation.hil import PinCosim

    with PinCosim(elf, maze) as cosim:
        return cosim.run(options)


# ---------------------------------------------------------------------------- rows and ratios

def _region(simulator: dict, region_id: int) -> dict:
    regions = simulator.get("regions") or {}
    return regions.get(region_id) or regions.get(str(region_id)) or {}


def outcome_row(name: str, mode: str, board: str, outcome) -> dict:
    """One row of the table: the run's result, its speed and, for the firmware, its cycles."""
    row = {"maze": name, "mode": mode, "board": board, "board_kind": outcome.board,
           "success": outcome.success, "reached_goal": outcome.reached_goal,
           "returned": outcome.returned, "speed_run_is_shortest": outcome.speed_run_is_shortest,
           "speed_run_cells": outcome.speed_run_cells, "shortest_cells": outcome.shortest_cells,
           "exploration_cells": len(outcome.exploration_moves),
           "sim_s": round(outcome.sim_s, 3), "wall_s": round(outcome.wall_s, 3),
           "sim_s_per_wall_s": round(outcome.sim_s_per_wall_s, 3),
           "failures": list(outcome.failures)}
    if board == FIRMWARE_BOARD:
        diagnostics = outcome.diagnostics or {}
        for key in ("flood_cycles", "tick_cycles_max", "stack_free_bytes"):
            row[key] = diagnostics.get(key)
    if mode == "pins" and outcome.simulator:
        simulator = outcome.simulator
        tick, flood = _region(simulator, 1), _region(simulator, 2)
        row.update(region1_count=tick.get("count"), region1_mean_cycles=tick.get("mean_cycles"),
                   region1_max_cycles=tick.get("max_cycles"), region2_count=flood.get("count"),
                   region2_max_cycles=flood.get("max_cycles"),
                   stack_unused_bytes=simulator.get("stack_unused_bytes"),
                   harness_sim_s_per_wall_s=simulator.get("sim_s_per_wall_s"))
    return row


def ratios(rows: list[dict]) -> list[dict]:
    """Per maze and firmware mode: the firmware's simulated s per wall s over the emulator's,
    both taken from the rows."""
    peer = {row["maze"]: row for row in rows if row["board"] == EMULATOR_BOARD}
    out = []
    for row in rows:
        emulator = peer.get(row["maze"])
        if row["board"] != FIRMWARE_BOARD or emulator is None:
            continue
        base = emulator["sim_s_per_wall_s"]
        out.append({"maze": row["maze"], "mode": row["mode"],
                    "firmware_sim_s_per_wall_s": row["sim_s_per_wall_s"],
                    "emulator_sim_s_per_wall_s": base,
                    "ratio": float(f"{row['sim_s_per_wall_s'] / base:.4g}") if base > 0 else None})  # 4 significant digits: the faster emulator makes it ~0.03
    return out


# ---------------------------------------------------------------------------- the command

def run(args) -> int:
    from groundstation.hil import HilOptions

    modes = parse_modes(args.modes)
    mazes = load_mazes(args.mazes)
    elf = firmware_elf(args.elf)
    options = HilOptions()
    runners = {"protocol": run_firmware_protocol, "pins": run_firmware_pins}
    rows: list[dict] = []
    started = time.monotonic()
    previous_sigterm = _interrupt_on_sigterm()
    try:
        for name, maze in mazes:
            _note(f"{name}: emulator (emu://), protocol HIL")
            rows.append(outcome_row(name, "protocol", EMULATOR_BOARD,
                                    _emulator_run(name, maze, options)))
            _note_row(rows[-1])
            for mode in modes:
                _note(f"{name}: firmware under simavr, {mode}")
                rows.append(outcome_row(name, mode, FIRMWARE_BOARD,
                                        _firmware_run(runners[mode], elf, maze, options)))
                _note_row(rows[-1])
    except KeyboardInterrupt:
        _note(f"interrupted after {len(rows)} runs; every simulator started has been ended")
        raise
    finally:
        if previous_sigterm is not None:
            signal.signal(signal.SIGTERM, previous_sigterm)
    result = {"elf": str(elf), "modes": modes, "mazes": [name for name, _ in mazes],
              "total_wall_s": round(time.monotonic() - started, 1), "rows": rows,
              "ratios": ratios(rows), "success": all(row["success"] for row in rows)}
    if args.json:
        print(json.dumps(result), flush=True)
    else:
        for line in report_lines(result):
            print(line, flush=True)
    return 0 if result["success"] else 1


def _interrupt_on_sigterm():
    """SIGTERM raises KeyboardInterrupt (as Ctrl-C), so the runs end their simulators; returns
    the handler to put back (None off the main thread, where signals cannot be handled)."""
    if threading.current_thread() is not threading.main_thread():
        return None

    def handler(number, frame):  # noqa: ARG001
        raise KeyboardInterrupt
    return signal.signal(signal.SIGTERM, handler)


def _emulator_run(path: str, maze, options):
    from groundstation.link import LinkError

    try:
        return run_emulator(path, maze, options)
    except LinkError as error:
        raise UserError(f"the emulator for {path}: {error}") from None


def _firmware_run(runner, elf: Path, maze, options):
    from groundstation.link import LinkError
    from groundstation.sim import SimBuildFailed, SimError, SimToolsMissing

    try:
        return runner(elf, maze, options)
    except SimToolsMissing as error:
        raise UserError(str(error)) from None
    except (SimBuildFailed, SimError, LinkError) as error:
        raise UserError(f"{elf}: {error}".replace("\n", " | ")) from None


def _note(line: str) -> None:
    print(f"bench hil: {line}", file=sys.stderr, flush=True)


def _note_row(row: dict) -> None:
    _note(f"  {'ok' if row['success'] else 'FAILED'}: {row['sim_s']:.1f} s simulated in "
          f"{row['wall_s']:.1f} s wall")


def _yes(value) -> str:
    return "yes" if value else "NO"


def _figure(value, spec: str = ",") -> str:
    return "-" if value is None else format(value, spec)


COLUMNS = (  # heading, width, row -> text
    ("maze", 17, lambda r: r["maze"]),
    ("mode", 8, lambda r: r["mode"]),
    ("board", 17, lambda r: r["board"]),
    ("ok", 3, lambda r: _yes(r["success"])),
    ("goal", 4, lambda r: _yes(r["reached_goal"])),
    ("back", 4, lambda r: _yes(r["returned"])),
    ("short", 5, lambda r: _yes(r["speed_run_is_shortest"])),
    ("sim s", 7, lambda r: f"{r['sim_s']:.1f}"),
    ("wall s", 7, lambda r: f"{r['wall_s']:.1f}"),
    ("sim/wall", 8, lambda r: f"{r['sim_s_per_wall_s']:.2f}"),
    ("flood cyc", 9, lambda r: _figure(r.get("flood_cycles"))),
    ("tick max", 8, lambda r: _figure(r.get("tick_cycles_max"))),
    ("stk free", 8, lambda r: _figure(r.get("stack_free_bytes"))),
    ("r1 n", 6, lambda r: _figure(r.get("region1_count"))),
    ("r1 mean", 8, lambda r: _figure(r.get("region1_mean_cycles"), ",.0f")),
    ("r1 max", 7, lambda r: _figure(r.get("region1_max_cycles"))),
    ("r2 n", 4, lambda r: _figure(r.get("region2_count"))),
    ("r2 max", 7, lambda r: _figure(r.get("region2_max_cycles"))),
    ("stk unused", 10, lambda r: _figure(r.get("stack_unused_bytes"))),
)


def report_lines(result: dict) -> list[str]:
    """The table, the ratios and the failures, for people."""
    lines = [f"firmware {result['elf']} under simavr ({', '.join(result['modes'])}) against the "
             f"emulator's own board (emu://, in process, protocol HIL); "
             f"{result['total_wall_s']:.0f} s in all",
             "ok = goal, back at the start and the speed run = the shortest path; cycles from "
             "the firmware's DIAGNOSTICS; r1/r2 = the harness's debug-pin regions 1 (control "
             "tick) and 2 (flood fill), stk unused = its stack paint (pin level only)",
             "  ".join(f"{heading:<{width}}" for heading, width, _ in COLUMNS).rstrip()]
    for row in result["rows"]:
        lines.append("  ".join(f"{cell(row):<{width}}" for _, width, cell in COLUMNS).rstrip())
    lines.append("simulated s per wall s, firmware under simavr / emulator:")
    for ratio in result["ratios"]:
        value = "-" if ratio["ratio"] is None else f"{ratio['ratio']:.3f}"
        lines.append(f"  {ratio['maze']:<17} {ratio['mode']:<8} {value} "
                     f"({ratio['firmware_sim_s_per_wall_s']:.2f} / "
                     f"{ratio['emulator_sim_s_per_wall_s']:.2f})")
    for row in result["rows"]:
        for failure in row["failures"]:
            lines.append(f"FAILED {row['maze']} {row['mode']} {row['board']}: {failure}")
    return lines
