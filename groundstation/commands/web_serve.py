"""The TUI in a browser: `gs connect PORT --web` and `gs emulate --web` serve it with textual-serve.

textual-serve is a small web server (aiohttp) that starts one process of the app per browser
tab and relays the terminal stream over a websocket to xterm.js in the page. So the command
served here is an ordinary `gs connect ...` (the same app, the same code as in a terminal): it
sees the web driver that textual-serve names in TEXTUAL_DRIVER, which is how `gs connect` knows
to open the TUI although its stdout is a pipe (`running_under_web_driver`).

Bound to 127.0.0.1 unless `--host` says otherwise: the page can drive the robot, so it is not
offered to the network by default.
"""
from __future__ import annotations

import os
import shlex
import sys

from groundstation.cli import UserError

DEFAULT_HOST = "127.0.0.1"
DEFAULT_HTTP_PORT = 8000
WEB_DRIVER_VARIABLE = "TEXTUAL_DRIVER"


def add_web_arguments(parser) -> None:
    parser.add_argument("--web", action="store_true",
                        help="serve the TUI to a browser (textual-serve) instead of this terminal")
    parser.add_argument("--host", default=DEFAULT_HOST,
                        help=f"with --web: the address to listen on (default {DEFAULT_HOST}, "
                             "this machine only; 0.0.0.0 offers it to the network)")
    parser.add_argument("--port", dest="http_port", type=int, default=DEFAULT_HTTP_PORT,
                        metavar="N", help=f"with --web: the HTTP port (default "
                                          f"{DEFAULT_HTTP_PORT})")


def running_under_web_driver() -> bool:
    """True in the process textual-serve started for a browser tab (its stdio are pipes)."""
    return bool(os.environ.get(WEB_DRIVER_VARIABLE))


def gs_command(*arguments: str) -> str:
    """A shell command line running `gs ARGUMENTS` with this Python (textual-serve runs it
    through the shell)."""
    program = [sys.executable, "-m", "groundstation.cli", *arguments]
    return shlex.join(program)


WILDCARD_HOSTS = ("", "0.0.0.0", "::")
TEST_NET_ADDRESS = ("192.0.2.1", 9)    # RFC 5737: never routed; a UDP connect sends nothing


def advertised_host(host: str) -> str:
    """The address a browser should use: the host itself, or for a wildcard bind this machine's
    outward address (the page's websocket URL is built from it, so it must not be 0.0.0.0)."""
    import socket

    if host not in WILDCARD_HOSTS:
        return host
    try:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
            probe.connect(TEST_NET_ADDRESS)
            return probe.getsockname()[0]
    except OSError:
        return socket.gethostname()


def page_url(host: str, http_port: int) -> str:
    shown = advertised_host(host)
    if ":" in shown:                          # an IPv6 address
        shown = f"[{shown}]"
    return f"http://{shown}:{http_port}/"


def check_http_port(http_port: int) -> None:
    if not 0 < http_port < 65536:
        raise UserError(f"--port {http_port}: an HTTP port is 1..65535")


def serve(command: str, host: str, http_port: int, title: str, notes: tuple[str, ...] = ()) -> int:
    """Serve `command` (a shell command line running the TUI) until Ctrl-C or SIGTERM."""
    import socket

    from textual_serve.server import Server

    check_http_port(http_port)
    try:       # say "in use" plainly instead of aiohttp's traceback
        probe = socket.create_server((host, http_port))
        probe.close()
    except OSError as error:
        raise UserError(f"cannot listen on {host}:{http_port}: {error.strerror or error} "
                        f"(another server there? choose one with --port N)") from None
    url = page_url(host, http_port)
    print(f"serving the TUI at {url} (open it in a browser; Ctrl-C stops)", flush=True)
    if host in WILDCARD_HOSTS:
        print(f"listening on every interface ({host or '0.0.0.0'}): anyone who can reach port "
              f"{http_port} can drive the robot", flush=True)
    for note in notes:
        print(note, flush=True)
    Server(command, host=host, port=http_port, title=title, public_url=url.rstrip("/")).serve()
    return 0
