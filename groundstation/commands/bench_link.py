"""`gs bench link [--json] [--pings N] [--seconds S]`: the link's round trip and receive cost.

Starts `gs emulate --headless` in its own process and connects to its pty, as a user would.

1. PING round trip: N pings (default 1000) through `BoardClient.ping()`, one at a time; prints
   the median and p99. Peer, in the same run: a bare echo over a pty (a child process that
   writes back every byte it reads) driven by plain pyserial write + read of the same 10-byte
   frame, the floor that a pty and a Python process allow.
2. Receive cost: the emulator streams TELEMETRY at 1000 frames/s; for S seconds (default 5) the
   link decodes, counts and dispatches every frame to a subscriber. Prints this process's CPU
   (process time / wall time, all threads) in % of one core and the frame rate achieved. Peer:
   the same stream read by a bare pyserial loop that only counts bytes (no decoding).

`--json` prints one line with every figure.
"""
from __future__ import annotations

import json
import os
import pty
import statistics
import subprocess
import sys
import threading
import time
import tty

import serial

from groundstation.cli import UserError

EMULATOR_START_TIMEOUT_S = 30.0
TELEMETRY_RATE_HZ = 1000


def register_target(targets) -> None:
    parser = targets.add_parser("link", help="PING round trip and receive CPU over the emulator's pty")
    parser.add_argument("--json", action="store_true", help="print one JSON line")
    parser.add_argument("--pings", type=int, default=1000, help="pings (default 1000)")
    parser.add_argument("--seconds", type=float, default=5.0,
                        help="seconds of receiving at 1000 frames/s (default 5)")
    parser.set_defaults(func=run)


def _percentile(sorted_values: list[float], fraction: float) -> float:
    index = min(len(sorted_values) - 1, max(0, round(fraction * (len(sorted_values) - 1))))
    return sorted_values[index]


class _Emulator:
    """`gs emulate --headless` in a child process; `.pty` is its port."""

    def __init__(self, eeprom_path: str) -> None:
        self.process = subprocess.Popen(
            [sys.executable, "-m", "groundstation.cli", "emulate", "--headless", "--maze",
             "paper-4x4", "--eeprom", eeprom_path],
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        line = self.process.stdout.readline().split()
        if len(line) != 2 or line[0] != "PTY":
            self.stop()
            raise UserError(f"gs emulate did not announce its pty (got {line!r})")
        self.pty = line[1]

    def stop(self) -> None:
        self.process.terminate()
        try:
            self.process.wait(10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait(5)


def bench_ping(port: str, pings: int) -> list[float]:
    from groundstation.link import BoardClient, Link

    with Link(port) as link:
        client = BoardClient(link)
        for _ in range(20):                  # warm up
            client.ping()
        rtts = [client.ping() for _ in range(pings)]
        client.close()
    return sorted(rtts)


def _echo_child(master: int) -> None:
    while True:
        try:
            data = os.read(master, 4096)
        except OSError:
            os._exit(0)
        if not data:
            os._exit(0)
        os.write(master, data)


def bench_raw_echo(pings: int) -> list[float]:
    """pyserial write + read of a PING-sized frame through a pty echoed by a child process."""
    from protocol import Ping, encode

    master, slave = pty.openpty()
    tty.setraw(slave)
    child = os.fork()
    if child == 0:                            # the echo process
        os.close(slave)
        _echo_child(master)
    os.close(master)
    frame = encode(Ping(nonce=1), 0)
    try:
        port = serial.Serial(os.ttyname(slave), timeout=1.0)
        rtts = []
        for i in range(pings + 20):
            start = time.perf_counter()
            port.write(frame)
            got = port.read(len(frame))
            if len(got) != len(frame):
                raise UserError("the echo child stopped answering")
            if i >= 20:
                rtts.append(time.perf_counter() - start)
        port.close()
    finally:
        os.close(slave)
        os.kill(child, 15)
        os.waitpid(child, 0)
    return sorted(rtts)


def bench_receive(port: str, seconds: float) -> dict:
    """CPU of this process while the link receives TELEMETRY at 1000 frames/s."""
    from groundstation.link import BoardClient, Link
    from protocol import Telemetry

    with Link(port) as link:
        client = BoardClient(link)
        counted = [0]

        def count(_message):
            counted[0] += 1
        client.subscribe(Telemetry, count)
        client.set_telemetry_rate(TELEMETRY_RATE_HZ)
        time.sleep(1.0)                       # let the stream settle
        frames_before, cpu_before, wall_before = counted[0], time.process_time(), time.monotonic()
        time.sleep(seconds)
        frames, cpu, wall = (counted[0] - frames_before, time.process_time() - cpu_before,
                             time.monotonic() - wall_before)
        snapshot = link.stats.snapshot()
        client.set_telemetry_rate(0)
        client.close()
    return {"cpu_pct": 100.0 * cpu / wall, "frames_per_s": frames / wall,
            "lost": snapshot.lost, "crc_errors": snapshot.crc_errors}


def bench_receive_raw(port: str, seconds: float) -> dict:
    """The peer: the same stream read by a bare pyserial loop (read(1) + read(in_waiting))."""
    from groundstation.link import BoardClient, Link

    with Link(port) as link:                  # only to switch the stream on, then let go
        BoardClient(link).set_telemetry_rate(TELEMETRY_RATE_HZ)
    reader = serial.Serial(port, timeout=0.1)
    stop = threading.Event()
    count = [0]

    def beat():                               # keep the emulator's link alive, as the link does
        from protocol import Heartbeat, encode
        seq = 0
        while not stop.wait(0.5):
            reader.write(encode(Heartbeat(), seq))
            seq = (seq + 1) & 0xFF
    beater = threading.Thread(target=beat, daemon=True)
    beater.start()
    try:
        end_settle = time.monotonic() + 1.0
        while time.monotonic() < end_settle:
            reader.read(max(1, reader.in_waiting))
        cpu_before, wall_before = time.process_time(), time.monotonic()
        end = wall_before + seconds
        while time.monotonic() < end:
            data = reader.read(1)
            if data:
                waiting = reader.in_waiting
                if waiting:
                    data += reader.read(waiting)
                count[0] += data.count(0)
        cpu, wall = time.process_time() - cpu_before, time.monotonic() - wall_before
    finally:
        stop.set()
        beater.join(2)
        reader.close()
    with Link(port) as link:
        BoardClient(link).set_telemetry_rate(0)
    return {"cpu_pct": 100.0 * cpu / wall, "frames_per_s": count[0] / 2 / wall}


def run(args) -> int:
    if args.pings < 10 or args.seconds <= 0:
        raise UserError("--pings must be at least 10 and --seconds positive")
    import tempfile

    with tempfile.TemporaryDirectory() as scratch:
        emulator = _Emulator(os.path.join(scratch, "eeprom.json"))
        try:
            ours = bench_ping(emulator.pty, args.pings)
            receive = bench_receive(emulator.pty, args.seconds)
            receive_raw = bench_receive_raw(emulator.pty, args.seconds)
        finally:
            emulator.stop()
    raw = bench_raw_echo(args.pings)
    figures = {
        "pings": args.pings,
        "ping_median_ms": statistics.median(ours) * 1000,
        "ping_p99_ms": _percentile(ours, 0.99) * 1000,
        "raw_echo_median_ms": statistics.median(raw) * 1000,
        "raw_echo_p99_ms": _percentile(raw, 0.99) * 1000,
        "receive_cpu_pct": receive["cpu_pct"],
        "receive_frames_per_s": receive["frames_per_s"],
        "receive_lost": receive["lost"],
        "raw_read_cpu_pct": receive_raw["cpu_pct"],
        "raw_read_frames_per_s": receive_raw["frames_per_s"],
    }
    figures["ping_ratio_to_raw_echo"] = figures["ping_median_ms"] / figures["raw_echo_median_ms"]
    figures["cpu_ratio_to_raw_read"] = (figures["receive_cpu_pct"] /
                                        max(figures["raw_read_cpu_pct"], 1e-9))
    if args.json:
        print(json.dumps({k: round(v, 4) if isinstance(v, float) else v
                          for k, v in figures.items()}))
        return 0
    f = figures
    print(f"PING round trip over the pty to gs emulate, {f['pings']} pings:")
    print(f"  gs link (BoardClient.ping)   median {f['ping_median_ms']:.3f} ms   "
          f"p99 {f['ping_p99_ms']:.3f} ms")
    print(f"  peer: bare pyserial echo     median {f['raw_echo_median_ms']:.3f} ms   "
          f"p99 {f['raw_echo_p99_ms']:.3f} ms   (ours / peer = {f['ping_ratio_to_raw_echo']:.2f})")
    print(f"Receiving TELEMETRY at {TELEMETRY_RATE_HZ}/s for {args.seconds:g} s:")
    print(f"  gs link (decode + dispatch)  {f['receive_cpu_pct']:.1f}% of a core at "
          f"{f['receive_frames_per_s']:.0f} frames/s, lost {f['receive_lost']}")
    print(f"  peer: bare pyserial read     {f['raw_read_cpu_pct']:.1f}% of a core at "
          f"{f['raw_read_frames_per_s']:.0f} frames/s   (ours / peer = "
          f"{f['cpu_ratio_to_raw_read']:.2f})")
    return 0
