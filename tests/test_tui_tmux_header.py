"""The header in a real terminal (tmux): `gs emulate` keeps its pty visible, `gs connect --record`
marks the recording, end to end through the commands that set them."""
from __future__ import annotations

import shutil
import subprocess
import uuid

import pytest

from conftest import IN_CI
from test_tui_tmux import tmux, wait_for_screen

pytestmark = [pytest.mark.timeout(90), pytest.mark.tmux]


@pytest.fixture
def terminal():
    if shutil.which("tmux") is None:
        if IN_CI:
            pytest.fail("tmux is not installed (apt-get install tmux)")
        pytest.skip("tmux is not installed (apt-get install tmux)")
    sessions = []

    def start(command: str) -> str:
        session = f"gs-header-{uuid.uuid4().hex[:8]}"
        tmux("new-session", "-d", "-s", session, "-x", "140", "-y", "40", command + "; sleep 30")
        sessions.append(session)
        return session

    try:
        yield start
    finally:
        for session in sessions:
            subprocess.run(["tmux", "kill-session", "-t", session], capture_output=True)


def test_emulate_keeps_its_pty_in_the_header(terminal, tmp_path):
    session = terminal(f"gs emulate --maze paper-4x4 --eeprom {tmp_path / 'eeprom.json'}")
    screen = wait_for_screen(session, lambda s: "emulator on /dev/pts/" in s and "IDLE" in s, 40)
    assert "emulator on /dev/pts/" in screen.splitlines()[0], screen
    tmux("send-keys", "-t", session, "q")


def test_connect_with_record_shows_rec_and_the_port(terminal, tmp_path):
    recording = tmp_path / "session.rec"
    session = terminal(f"gs connect 'emu://paper-4x4?seed=1' --record {recording}")
    screen = wait_for_screen(session, lambda s: "● REC" in s and "IDLE" in s, 40)
    assert "● REC session.rec · emu://paper-4x4?seed=1" in screen, screen
    tmux("send-keys", "-t", session, "q")
    wait_for_screen(session, lambda s: "● REC" not in s, 20)
    assert recording.stat().st_size > 0
