"""The firmware's own encoder code under simavr counts every quadrature edge the co-simulation
gives it (the real ELF, lock-step, NORMAL mode), also while it writes PORTD for the motor
direction pins at every control tick with the pull-ups on its encoder inputs (D2-D5) switched
on. simavr raises every input pin whose PORT bit is set with 1 at each write to the port unless
the harness declares the driven level (sim/harness/cosim.c): without that the firmware saw a
false edge now and then and lost about 10 % of the counts, so in pin-level co-simulation it
drove further than it believed and hit the walls."""
from __future__ import annotations

import threading
import time

import pytest

from groundstation.commands import firmware
from groundstation.link import BoardClient, Link
from protocol import Telemetry
from tests.conftest import require_tools
from tests.sim_support import require_sim_tools

pytestmark = pytest.mark.timeout(120)


class Stepper:
    """Steps the lock-stepped MCU 1 ms at a time in a thread, with `rate` counts per ms forward
    on both wheels while `feeding`."""

    def __init__(self, sim) -> None:
        self.sim = sim
        self.rate = 0
        self.lock = threading.Lock()
        self.stopped = False
        self.error: BaseException | None = None
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self) -> None:
        try:
            while not self.stopped:
                with self.lock:
                    if self.rate:
                        self.sim.encoder_edges("left", self.rate)
                        self.sim.encoder_edges("right", -self.rate)
                    self.sim.step_ms(1)
        except BaseException as error:   # reported by the test
            self.error = error

    def feed(self, rate: int) -> None:
        with self.lock:
            self.rate = rate

    def stop(self) -> None:
        self.stopped = True
        self.thread.join(10)


def firmware_counts(telemetry, after_ms: float, sim_stepper: Stepper) -> tuple[int, int]:
    """The encoder counts of a TELEMETRY frame sent at least `after_ms` of wall time from now."""
    time.sleep(after_ms / 1000)
    telemetry.drain()
    frame = telemetry.get(timeout=10)
    assert sim_stepper.error is None, sim_stepper.error
    return frame.encoder_left, frame.encoder_right


@pytest.mark.parametrize("rate", (1, 3))
def test_every_encoder_edge_is_counted_while_the_motor_pins_are_written(rate):
    require_tools("avr-gcc", "avr-g++", "make", "gcc")
    require_sim_tools()
    from groundstation.sim import SimAvr
    elf = firmware.build(quiet=True)
    sim = SimAvr(elf, lockstep=True)
    link = stepper = client = None
    try:
        sim.start()
        link = Link(sim.pty_path)
        link.open(wait=False)
        stepper = Stepper(sim)
        link.wait_connected(20)
        client = BoardClient(link)
        telemetry = client.subscribe_queue(Telemetry)
        stepper.feed(rate)               # the first edges settle the pins' start levels
        time.sleep(0.2)
        stepper.feed(0)
        before = firmware_counts(telemetry, 200, stepper)
        generated_before = dict(sim.encoder_counts)
        stepper.feed(rate)
        # at least 1,000 edges, however fast simavr runs on this machine's load (2 s at 2-3x real
        # time when idle; a loaded machine needs longer): wait for the count, not for a time
        deadline = time.monotonic() + 60.0
        while sim.encoder_counts["left"] - generated_before["left"] <= 1000 \
                and time.monotonic() < deadline:
            time.sleep(0.1)
        stepper.feed(0)
        after = firmware_counts(telemetry, 200, stepper)
        generated = {side: sim.encoder_counts[side] - generated_before[side]
                     for side in ("left", "right")}
        assert generated["left"] > 1000
        assert (after[0] - before[0], after[1] - before[1]) == \
            (generated["left"], generated["right"])
    finally:
        if stepper is not None:
            stepper.stop()
        if client is not None:
            client.close()
        if link is not None:
            link.close()
        sim.stop()
