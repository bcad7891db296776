"""A 25-second soak (the 10-minute one is `python -m fuzz soak --minutes 10`, docs/RELIABILITY.md):
1,000 telemetry frames per second from the emulator, recorded, with the robot exploring: no
sequence gap anywhere, every frame the board numbered received, a whole recording, no exception,
memory bounded. Nothing here depends on how loaded the machine is: the rate floor is a quarter
of nominal (a machine that slow is broken, not busy); the counts must match exactly."""
from __future__ import annotations

import pytest

from fuzz.soak import soak_run

pytestmark = [pytest.mark.timeout(120), pytest.mark.slow]


def test_short_soak_at_1000_frames_per_second(tmp_path):
    result = soak_run(25.0, telemetry_rate_hz=1000, sample_s=1.0, warmup_s=10.0, workdir=tmp_path)
    print("\n".join(result.lines()))
    assert not result.exceptions
    assert result.link_lost == 0 and result.recorded_gaps == 0
    # every frame the board numbered since the port opened reached the host, or was still queued
    assert result.host_frames_received == result.board_frames_numbered - result.board_frames_unsent
    assert result.recorded_rx_frames >= result.frames_received
    assert result.telemetry_received > 25 * 1000 // 4        # far below the nominal 25,000
    assert result.damaged_bytes == 0 and result.truncated_bytes == 0
    assert result.rss_growth_bytes < 16 * 1024 * 1024
    assert result.heap_growth_bytes < 4 * 1024 * 1024
