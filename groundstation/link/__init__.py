"""The ground station's link to a board: transport, reader thread, link state, client, recording.

`Link` (link.py) is the connection; `BoardClient` (client.py) the API the CLI, the TUI and the HIL
loop use; `Recorder` / `ReplaySource` (recorder.py, replay.py) record and replay sessions.
"""
from groundstation.link.errors import (
    BoardRefused, LinkDown, LinkError, NoHello, ParamError, PortBusy, PortNotFound,
    PortOpenFailed, PortPermissionDenied, RecordingError, RequestTimeout, VersionMismatch,
)
from groundstation.link.link import Link, LinkState, version_problem
from groundstation.link.client import BoardClient
from groundstation.link.params import ParamInfo
from groundstation.link.recorder import Recorder
from groundstation.link.replay import ReplaySource
from groundstation.link.stats import StatsSnapshot

__all__ = [
    "BoardRefused", "LinkDown", "LinkError", "NoHello", "ParamError", "PortBusy", "PortNotFound",
    "PortOpenFailed", "PortPermissionDenied", "RecordingError", "RequestTimeout",
    "VersionMismatch", "Link", "LinkState", "version_problem", "BoardClient", "ParamInfo",
    "Recorder", "ReplaySource", "StatsSnapshot",
]
