"""End to end: `gs emulate --maze paper-4x4` in a real terminal (tmux), read back with capture-pane."""
from __future__ import annotations

import shutil
import subprocess
import time
import uuid

import pytest

pytestmark = [pytest.mark.timeout(90), pytest.mark.tmux]


def tmux(*args: str) -> str:
    return subprocess.run(["tmux", *args], check=True, capture_output=True, text=True).stdout


def wait_for_screen(session: str, predicate, timeout_s: float) -> str:
    deadline = time.monotonic() + timeout_s
    screen = ""
    while time.monotonic() < deadline:
        screen = tmux("capture-pane", "-p", "-t", session)
        if predicate(screen):
            return screen
        time.sleep(0.3)
    raise AssertionError(f"screen never matched; last screen:\n{screen}")


@pytest.fixture
def tmux_session(tmp_path):
    if shutil.which("tmux") is None:
        pytest.skip("tmux is not installed (apt-get install tmux)")
    session = f"gs-e2e-{uuid.uuid4().hex[:8]}"
    eeprom = tmp_path / "eeprom.json"
    command = f"gs emulate --maze paper-4x4 --speed 2 --eeprom {eeprom}; sleep 30"
    tmux("new-session", "-d", "-s", session, "-x", "100", "-y", "40", command)
    try:
        yield session
    finally:
        subprocess.run(["tmux", "kill-session", "-t", session], capture_output=True)


def test_emulate_shows_the_maze_and_the_state_machine(tmux_session):
    # the state machine, and the first telemetry: the robot in (0, 0) facing north
    screen = wait_for_screen(tmux_session, lambda s: "▶ IDLE" in s and "SENSE_UPDATE" in s
                             and "(0, 0) facing N" in s, 40)
    maze_rows = [line for line in screen.splitlines() if line.count("·") >= 5]
    assert len(maze_rows) >= 5, screen          # 4x4: five rows of posts
    assert "▲" in screen
    tmux("send-keys", "-t", tmux_session, "e")
    # the run has started: the phase leaves NONE (at twice real time it is still searching)
    screen = wait_for_screen(tmux_session, lambda s: "phase NONE" not in s, 20)
    assert "phase SEARCH" in screen, screen
    tmux("send-keys", "-t", tmux_session, "space")
    tmux("send-keys", "-t", tmux_session, "q")
    wait_for_screen(tmux_session, lambda s: "IDLE" not in s or "[exited]" in s, 20)
