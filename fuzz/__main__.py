"""`python -m fuzz PART [options]`: the long runs of the reliability parts (docs/RELIABILITY.md).

    python -m fuzz decoder   [--seconds 600]          atheris on the C and Python decoders
    python -m fuzz firmware  [--seconds 600]          libFuzzer on the firmware (make -C fuzz)
    python -m fuzz faults    [--seconds 600] [--channel-frames 5000000]
    python -m fuzz unplug    [--cycles 100] [--down-s 0.2]
    python -m fuzz bad-input [--board emulator|simavr] [--elf PATH]
    python -m fuzz soak      [--minutes 10] [--rate 1000]

Each prints its figures; `--json FILE` also writes them as JSON. Run from the repository root.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

FUZZ_DIR = Path(__file__).resolve().parent


def _write_json(path: str | None, data) -> None:
    if path:
        Path(path).write_text(json.dumps(data, indent=1, default=str) + "\n")


def _decoder(args) -> int:
    from fuzz.seeds import write_corpus

    corpus = FUZZ_DIR / "build" / "corpus" / "atheris_decoder"
    write_corpus(corpus, prefix=b"\x07")
    return subprocess.call([sys.executable, "-m", "fuzz.atheris_decoder",
                            f"-max_total_time={args.seconds}", "-print_final_stats=1",
                            str(corpus)])


def _firmware(args) -> int:
    command = ["make", "-C", str(FUZZ_DIR), "long", f"LONG_S={args.seconds}"]
    if args.arduino:
        command.append(f"ARDUINO={Path(args.arduino).resolve()}")
    return subprocess.call(command)


def _faults(args) -> int:
    from fuzz import fault_injection as fi

    channel = fi.channel_run(args.channel_frames, args.byte_error_rate, args.loss_pct)
    print("\n".join(channel.lines()), flush=True)
    emulator = fi.emulator_run(args.seconds, args.faults, args.rate)
    print("\n".join(emulator.lines()))
    _write_json(args.json, {"channel": fi.as_dict(channel), "emulator": fi.as_dict(emulator)})
    return 0 if not emulator.problems else 1


def _unplug(args) -> int:
    from fuzz.unplug_cycles import as_dict, unplug_run

    result = unplug_run(args.cycles, args.down_s, args.rate)
    print("\n".join(result.lines()))
    _write_json(args.json, as_dict(result))
    bad = result.problems or result.exceptions or result.reconnects != args.cycles or \
        result.damaged_bytes or result.empty_stretches
    return 1 if bad else 0


def _bad_input(args) -> int:
    import tempfile
    from dataclasses import asdict

    from fuzz import bad_input

    if args.board == "emulator":
        with tempfile.TemporaryDirectory() as folder:
            emulator, port = bad_input.open_emulator_port(folder)
            try:
                report = bad_input.CorpusReport("emulator", bad_input.run_wire_corpus(port))
            finally:
                port.close()
                emulator.stop()
        stats = None
    else:
        elf = Path(args.elf) if args.elf else None
        if elf is None:
            elf, problem = bad_input.build_firmware_elf(FUZZ_DIR.parent / "arduino",
                                                        FUZZ_DIR / "build" / "avr")
            if elf is None:
                print(f"the firmware does not build: {problem}", file=sys.stderr)
                return 2
        report, stats = bad_input.run_on_simavr(elf)
    print("\n".join(report.lines()))
    if stats is not None:
        print(f"simavr: {stats.state} after {stats.simulated_s:.1f} s simulated (pc "
              f"{stats.raw.get('pc')}), stack never used {stats.stack_unused_bytes} B")
    _write_json(args.json, {"board": report.board,
                            "outcomes": [asdict(o) for o in report.outcomes],
                            "sim_state": getattr(stats, "state", None)})
    return 1 if report.failures or getattr(stats, "state", "") == "crashed" else 0


def _soak(args) -> int:
    from fuzz.soak import as_dict, soak_run

    result = soak_run(args.minutes * 60.0, args.rate, sample_s=args.sample_s)
    print("\n".join(result.lines()))
    _write_json(args.json, as_dict(result))
    return 1 if result.exceptions or result.recorded_gaps or result.link_lost else 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m fuzz", description=__doc__.splitlines()[0])
    parts = parser.add_subparsers(dest="part", required=True)
    part = parts.add_parser("decoder", help="atheris on the streaming decoder")
    part.add_argument("--seconds", type=int, default=600)
    part.set_defaults(run=_decoder)
    part = parts.add_parser("firmware", help="libFuzzer on the firmware's decoder and handler")
    part.add_argument("--seconds", type=int, default=600)
    part.add_argument("--arduino", help="another copy of arduino/ to fuzz")
    part.set_defaults(run=_firmware)
    part = parts.add_parser("faults", help="the byte-corrupting channel and the emulator's faults")
    part.add_argument("--seconds", type=float, default=600.0)
    part.add_argument("--channel-frames", type=int, default=5_000_000)
    part.add_argument("--byte-error-rate", type=float, default=1e-3)
    part.add_argument("--loss-pct", type=float, default=5.0)
    part.add_argument("--faults", default="drop:5,drop-rx:5,corrupt:0.001,corrupt-rx:0.001")
    part.add_argument("--rate", type=int, default=1000)
    part.set_defaults(run=_faults)
    part = parts.add_parser("unplug", help="unplug/replug cycles during a recording")
    part.add_argument("--cycles", type=int, default=100)
    part.add_argument("--down-s", type=float, default=0.2)
    part.add_argument("--rate", type=int, default=200)
    part.set_defaults(run=_unplug)
    part = parts.add_parser("bad-input", help="the bad-input corpus against a board")
    part.add_argument("--board", choices=("emulator", "simavr"), default="emulator")
    part.add_argument("--elf", help="firmware ELF for --board simavr (default: build arduino/)")
    part.set_defaults(run=_bad_input)
    part = parts.add_parser("soak", help="minutes at 1,000 telemetry frames/s, recorded")
    part.add_argument("--minutes", type=float, default=10.0)
    part.add_argument("--rate", type=int, default=1000)
    part.add_argument("--sample-s", type=float, default=5.0)
    part.set_defaults(run=_soak)
    for sub in parts.choices.values():
        sub.add_argument("--json", help="also write the figures to this file")
    args = parser.parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())
