"""Headless Chromium driven through the DevTools protocol (CDP), for the TUI-in-a-browser test.

How the page's text is read: textual-serve draws the app with xterm.js on a canvas, so the DOM
holds no text (`--dump-dom` shows empty layers). The terminal's own model does: before the page's
scripts run, `TERMINAL_HOOK` (Page.addScriptToEvaluateOnNewDocument) puts a setter for the
property `terminal` on Object.prototype; textual-serve's page keeps its xterm.js Terminal in
`this.terminal`, so the setter sees it, stores it as an ordinary property and remembers it in
`window.__gsTerminals`. `screen_text()` then reads `terminal.buffer.active` line by line: exactly
the characters the browser shows, without OCR and without a DOM renderer. The screenshot
(Page.captureScreenshot) is the picture of the same moment.

`Browser` starts `chromium --headless` with `--remote-debugging-port=0` and a fresh profile,
reads the port from the profile's DevToolsActivePort file, opens one page and talks to it over
the page's websocket (aiohttp's client). `close()` ends the process group, also after a failure.
"""
from __future__ import annotations

import asyncio
import base64
import itertools
import json
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import aiohttp

CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome")

TERMINAL_HOOK = """
Object.defineProperty(Object.prototype, "terminal", {
  configurable: true,
  set(value) {
    Object.defineProperty(this, "terminal", {value, writable: true, configurable: true,
                                              enumerable: true});
    if (value && value.buffer) { (window.__gsTerminals = window.__gsTerminals || []).push(value); }
  },
});
"""

READ_SCREEN = """
(() => {
  const terminal = (window.__gsTerminals || [])[0];
  if (!terminal) { return null; }
  const buffer = terminal.buffer.active, lines = [];
  for (let y = 0; y < terminal.rows; y++) {
    const line = buffer.getLine(buffer.viewportY + y);
    lines.push(line ? line.translateToString(true) : "");
  }
  return lines.join("\\n");
})()
"""


def find_chromium() -> str | None:
    for name in CHROMIUM_NAMES:
        found = shutil.which(name)
        if found:
            return found
    return None


class BrowserError(Exception):
    pass


class Browser:
    def __init__(self, profile_dir: Path, width: int = 1400, height: int = 1000) -> None:
        self.profile_dir = profile_dir
        self.size = (width, height)
        self.process: subprocess.Popen | None = None
        self._session: aiohttp.ClientSession | None = None
        self._socket = None
        self._ids = itertools.count(1)

    async def start(self, timeout_s: float = 30.0) -> "Browser":
        executable = find_chromium()
        if executable is None:
            raise BrowserError("chromium is not installed")
        self.profile_dir.mkdir(parents=True, exist_ok=True)
        width, height = self.size
        self.process = subprocess.Popen(
            [executable, "--headless", "--no-sandbox", "--disable-gpu",
             "--disable-dev-shm-usage", "--no-first-run", "--no-default-browser-check",
             f"--user-data-dir={self.profile_dir}", "--remote-debugging-port=0",
             f"--window-size={width},{height}", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        port_file = self.profile_dir / "DevToolsActivePort"
        deadline = time.monotonic() + timeout_s
        while not (port_file.exists() and port_file.read_text().strip()):
            if self.process.poll() is not None:
                raise BrowserError(f"chromium exited at once (code {self.process.returncode})")
            if time.monotonic() > deadline:
                raise BrowserError(f"chromium wrote no {port_file} in {timeout_s:g} s")
            await asyncio.sleep(0.1)
        debug_port = int(port_file.read_text().split()[0])
        self._session = aiohttp.ClientSession()
        async with self._session.get(f"http://127.0.0.1:{debug_port}/json/list") as reply:
            pages = [t for t in await reply.json() if t.get("type") == "page"]
        if not pages:
            raise BrowserError("chromium has no page to drive")
        self._socket = await self._session.ws_connect(pages[0]["webSocketDebuggerUrl"],
                                                      max_msg_size=0)
        await self.call("Page.enable")
        await self.call("Runtime.enable")
        await self.call("Page.addScriptToEvaluateOnNewDocument", source=TERMINAL_HOOK)
        return self

    async def call(self, method: str, **params):
        """One CDP request; its result (events that arrive meanwhile are skipped)."""
        message_id = next(self._ids)
        await self._socket.send_str(json.dumps({"id": message_id, "method": method,
                                                "params": params}))
        while True:
            message = await self._socket.receive(timeout=30)
            if message.type != aiohttp.WSMsgType.TEXT:
                raise BrowserError(f"the DevTools socket closed during {method}")
            reply = json.loads(message.data)
            if reply.get("id") == message_id:
                if "error" in reply:
                    raise BrowserError(f"{method}: {reply['error']}")
                return reply.get("result", {})

    async def open(self, url: str) -> None:
        await self.call("Page.navigate", url=url)

    async def evaluate(self, expression: str):
        result = await self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        if "exceptionDetails" in result:
            raise BrowserError(f"the page's script failed: {result['exceptionDetails']}")
        return result["result"].get("value")

    async def screen_text(self) -> str | None:
        """The terminal's visible lines (None until the page's terminal exists)."""
        return await self.evaluate(READ_SCREEN)

    async def wait_for_screen(self, predicate, timeout_s: float, what: str) -> str:
        deadline = time.monotonic() + timeout_s
        text = None
        while time.monotonic() < deadline:
            text = await self.screen_text()
            if text and predicate(text):
                return text
            await asyncio.sleep(0.25)
        raise AssertionError(f"timed out waiting for {what}; the page showed:\n{text}")

    async def press(self, key: str) -> None:
        """Type one printable key into the focused terminal (xterm.js's hidden textarea)."""
        await self.evaluate("document.querySelector('.xterm-helper-textarea').focus()")
        for kind in ("keyDown", "keyUp"):
            await self.call("Input.dispatchKeyEvent", type=kind, key=key, text=key,
                            unmodifiedText=key)

    async def screenshot(self, path: Path) -> Path:
        data = (await self.call("Page.captureScreenshot", format="png"))["data"]
        path.write_bytes(base64.b64decode(data))
        return path

    async def close(self) -> None:
        try:
            if self._socket is not None:
                await self._socket.close()
            if self._session is not None:
                await self._session.close()
        finally:
            end_process_group(self.process)


def end_process_group(process: subprocess.Popen | None, grace_s: float = 5.0) -> None:
    """SIGTERM the process's group (it was started in its own session), then SIGKILL what is
    left after `grace_s`; the process itself is reaped."""
    if process is None:
        return
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(process.pid, sig)
        except ProcessLookupError:
            break
        deadline = time.monotonic() + grace_s
        while time.monotonic() < deadline:
            process.poll()                    # reap it, or a zombie keeps the group alive
            if not _group_alive(process.pid):
                break
            time.sleep(0.1)
        else:
            continue
        break
    try:
        process.wait(timeout=grace_s)
    except subprocess.TimeoutExpired:
        pass


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
        return True
    except ProcessLookupError:
        return False
