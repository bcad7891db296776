"""`gs sim [ELF] [--realtime] [--eeprom FILE]`: runs the firmware in simavr behind a pty.

The first line of output is `PTY /dev/pts/N`, the simulated Nano's serial port: point
`gs connect`, the TUI or pyserial at it. Opening the pty resets the simulated MCU, as opening a
real Nano's port pulses DTR (`--no-reset-on-open` turns that off). It runs until interrupted
(Ctrl-C, SIGTERM), then prints the measurements: simulated time and simulated seconds per wall
second, the stack high-water mark, and the cycle counts of the regions the firmware marks on the
debug pin (docs/SIM.md). The default ELF is the one `make -C arduino` builds.
"""
from __future__ import annotations

import json
from pathlib import Path

from groundstation.cli import UserError

REGION_NAMES = {1: "control tick (region 1)", 2: "flood fill (region 2)",
                3: "planning on entering a cell (region 3)"}


def register(subparsers) -> None:
    parser = subparsers.add_parser("sim", help="run the firmware ELF in simavr behind a pty",
                                   description=__doc__.splitlines()[0])
    parser.add_argument("elf", nargs="?", help="firmware ELF (default: arduino/build/micromouse.elf)")
    parser.add_argument("--realtime", action="store_true",
                        help="no faster than the wall clock (default: full speed)")
    parser.add_argument("--eeprom", metavar="FILE",
                        help="EEPROM contents: loaded at start, saved when they change and at exit")
    parser.add_argument("--no-reset-on-open", action="store_true",
                        help="do not reset the MCU when a client opens the pty")
    parser.add_argument("--stats-json", metavar="FILE",
                        help="also write the final measurements to FILE as JSON")
    parser.set_defaults(func=run)


def run(args) -> int:
    from groundstation.sim import (DEFAULT_FIRMWARE_ELF, SimAvr, SimBuildFailed, SimError,
                                   SimToolsMissing)
    from groundstation.sim.harness import interrupt_on_sigterm

    if args.elf is None:
        elf = DEFAULT_FIRMWARE_ELF
        if not elf.is_file():
            raise UserError(f"{elf} does not exist: build the firmware first with `make -C arduino`")
    else:
        elf = Path(args.elf)
        if not elf.is_file():
            raise UserError(f"{elf}: no such firmware ELF")
    sim = SimAvr(elf, realtime=args.realtime, eeprom_path=args.eeprom,
                 reset_on_open=not args.no_reset_on_open)
    try:
        sim.start()
    except SimToolsMissing as error:
        raise UserError(str(error)) from None
    except (SimBuildFailed, SimError) as error:
        raise UserError(str(error).replace("\n", " | ")) from None
    print(f"PTY {sim.pty_path}", flush=True)
    interrupt_on_sigterm()
    exit_code = 0
    try:
        code = sim.wait()
        print(f"the simulator stopped by itself (exit code {code}): the MCU crashed or halted",
              flush=True)
        exit_code = 1
    except KeyboardInterrupt:
        pass
    finally:
        stats = sim.stop()
    if stats is None:
        print("no measurements: the harness did not write its statistics", flush=True)
        return 1
    for line in stats.summary_lines(REGION_NAMES):
        print(line)
    if args.stats_json:
        Path(args.stats_json).write_text(json.dumps(stats.raw, indent=2) + "\n")
    return exit_code
