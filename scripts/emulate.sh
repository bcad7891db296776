#!/usr/bin/env bash
# The main job on a fresh machine: install the package, then run the emulator with the TUI on
# the built-in paper-4x4 maze. Extra arguments go to `gs emulate` (e.g. --maze generated-16x16-1).
# Uses the current Python environment when pip may install into it; otherwise (Debian's
# "externally managed" system Python) a virtual environment in .venv.
set -euo pipefail
cd "$(dirname "$0")/.."
if python3 -m pip install -q -e . 2>/dev/null; then
    exec gs emulate --maze paper-4x4 "$@"
fi
if [ ! -x .venv/bin/gs ]; then
    python3 -m venv .venv || {
        echo "python3 -m venv failed: install the venv module (Debian: apt-get install python3-venv)" >&2
        exit 1
    }
    .venv/bin/pip install -q -e .
fi
exec .venv/bin/gs emulate --maze paper-4x4 "$@"
