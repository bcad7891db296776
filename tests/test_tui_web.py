"""The TUI in a browser, end to end: `gs emulate --web` (a real process: the emulator, textual-serve
and, per tab, `gs connect PTY`) loaded in headless Chromium, read through the DevTools protocol
(tests/headless_browser.py says how the terminal's text is read). The screenshot is kept in the
folder the test prints (GS_TEST_ARTEFACTS, default $TMPDIR/gs-test-artefacts/tui-web)."""
from __future__ import annotations

import os
import re
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from conftest import IN_CI
from headless_browser import Browser, end_process_group, find_chromium

pytestmark = pytest.mark.timeout(120)

SERVING_LINE = re.compile(r"serving the TUI at (http://\S+)")
LOOP_TIME = re.compile(r"loop\s+\d+ us\s+t (\d+\.\d+) s")


def artefact_dir() -> Path:
    folder = Path(os.environ.get("GS_TEST_ARTEFACTS",
                                 Path(tempfile.gettempdir()) / "gs-test-artefacts")) / "tui-web"
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def free_tcp_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def require_chromium() -> None:
    if find_chromium() is None:
        message = "chromium is not installed (apt-get install chromium)"
        if IN_CI:
            pytest.fail(message)
        pytest.skip(message)


@pytest.fixture
def served_emulator(tmp_path):
    """`gs emulate --web` on a free port; yields (process, url); ends its whole group."""
    command = [sys.executable, "-m", "groundstation.cli", "emulate", "--maze", "paper-4x4",
               "--eeprom", str(tmp_path / "eeprom.json"), "--web",
               "--port", str(free_tcp_port())]
    log_path = tmp_path / "gs-emulate-web.log"
    with open(log_path, "wb") as log:
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT,
                                   start_new_session=True, cwd=tmp_path)
    try:
        deadline = time.monotonic() + 30
        url = None
        while url is None:
            found = SERVING_LINE.search(log_path.read_text(errors="replace"))
            if found:
                url = found.group(1)
            elif process.poll() is not None or time.monotonic() > deadline:
                raise AssertionError(f"gs emulate --web did not serve:\n{log_path.read_text()}")
            else:
                time.sleep(0.1)
        yield process, url, log_path
    finally:
        end_process_group(process)


async def test_the_dashboard_shows_live_telemetry_in_a_browser(served_emulator, tmp_path):
    require_chromium()
    process, url, log_path = served_emulator
    assert url.startswith("http://127.0.0.1:"), url         # bound to this machine by default
    folder = artefact_dir()
    print(f"screenshot folder: {folder}")
    browser = await Browser(tmp_path / "chromium-profile").start()
    try:
        await browser.open(url)
        screen = await browser.wait_for_screen(
            lambda s: "(0, 0) facing N" in s and LOOP_TIME.search(s) and "CONNECTED" in s, 60,
            "the dashboard with telemetry")
        first_t = float(LOOP_TIME.search(screen).group(1))
        assert "IDLE" in screen and "emulator on /dev/pts/" in screen, screen
        # live: the board's clock on the page moves on
        screen = await browser.wait_for_screen(
            lambda s: LOOP_TIME.search(s) and float(LOOP_TIME.search(s).group(1)) > first_t + 1.0,
            20, "the telemetry time to advance")
        # and the keys reach the app: e starts the exploration
        await browser.press("e")
        screen = await browser.wait_for_screen(lambda s: "phase SEARCH" in s, 20,
                                               "the exploration to start after pressing e")
        shot = await browser.screenshot(folder / "dashboard.png")
        assert shot.stat().st_size > 10_000
        print(f"screenshot: {shot}")
    finally:
        await browser.close()
    assert process.poll() is None, log_path.read_text()      # it serves until it is stopped


def test_web_refuses_a_busy_http_port(tmp_path):
    with socket.socket() as holder:
        holder.bind(("127.0.0.1", 0))
        holder.listen()
        busy = holder.getsockname()[1]
        done = subprocess.run([sys.executable, "-m", "groundstation.cli", "connect",
                               "emu://paper-4x4", "--web", "--port", str(busy)],
                              capture_output=True, text=True, timeout=60)
    assert done.returncode == 2, done
    assert f"cannot listen on 127.0.0.1:{busy}" in done.stderr and "--port" in done.stderr
    assert "Traceback" not in done.stderr


def test_a_wildcard_bind_advertises_an_address_a_browser_can_reach():
    from groundstation.commands.web_serve import page_url
    assert page_url("127.0.0.1", 8001) == "http://127.0.0.1:8001/"
    assert page_url("::1", 8002) == "http://[::1]:8002/"
    everywhere = page_url("0.0.0.0", 8003)       # the page's websocket URL is built from it
    assert everywhere.endswith(":8003/") and "0.0.0.0" not in everywhere
    assert everywhere != "http://:8003/"
