"""A 25-second soak (the 10-minute one is `python -m fuzz soak --minutes 10`, docs/RELIABILITY.md):
1,000 telemetry frames per second from the emulator, recorded, with the robot exploring: no
sequence gap anywhere, a whole recording, no exception, memory bounded."""
from __future__ import annotations

import pytest

from fuzz.soak import soak_run

pytestmark = pytest.mark.timeout(120)


def test_short_soak_at_1000_frames_per_second(tmp_path):
    result = soak_run(25.0, telemetry_rate_hz=1000, sample_s=1.0, warmup_s=10.0, workdir=tmp_path)
    print("\n".join(result.lines()))
    assert not result.exceptions
    assert result.telemetry_received > 20_000           # ~1,000 per second reached the host
    assert result.link_lost == 0 and result.recorded_gaps == 0
    assert result.recorded_rx_frames >= result.frames_received
    assert result.damaged_bytes == 0 and result.truncated_bytes == 0
    assert result.rss_growth_bytes < 16 * 1024 * 1024
    assert result.heap_growth_bytes < 4 * 1024 * 1024
