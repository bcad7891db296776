"""Helpers of the campaign tests: `gs` as a process in its own process group (ended however the
test ends), and rows compared without the columns that say what ran them."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

from hil.boards import _end_process as end  # noqa: F401  (SIGTERM, then SIGKILL)

GS = [sys.executable, "-c", "import sys; from groundstation.cli import main; sys.exit(main())"]
REPO = Path(__file__).resolve().parents[1]


def start(args: list[str], log: Path, **kwargs) -> subprocess.Popen:
    with open(log, "w") as handle:          # the child keeps its own copy of the descriptor
        return subprocess.Popen(args, stdout=handle, stderr=subprocess.STDOUT, cwd=REPO,
                                start_new_session=True, **kwargs)


def kill(process: subprocess.Popen) -> None:
    """SIGKILL to the process group (as a crash or `kill -9` would end it), then reaped."""
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    end(process)


def data_lines(path: Path) -> int:
    if not path.exists():
        return 0
    return max(0, path.read_text().count("\n") - 1)


def comparable(rows: list[dict]) -> list[dict]:
    from groundstation.campaign.results import EXECUTOR_COLUMNS
    return sorted(({k: v for k, v in row.items() if k not in EXECUTOR_COLUMNS} for row in rows),
                  key=lambda row: row["cell_id"])
