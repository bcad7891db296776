#!/usr/bin/env bash
# The test command of the README: set up (Python packages) and run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
# Install into the current Python; where the system Python is "externally managed" (Debian's
# own python3), into a virtual environment in .venv instead.
PYTHON=python3
if ! python3 -m pip install -q -e ".[test,bench]" 2>.pip-install.log; then
    if grep -q externally-managed .pip-install.log; then
        [ -x .venv/bin/python ] || python3 -m venv .venv
        PYTHON=.venv/bin/python
        $PYTHON -m pip install -q -e ".[test,bench]"
    else
        cat .pip-install.log >&2
        exit 1
    fi
fi
rm -f .pip-install.log
PYTHON_BIN_DIR="$(cd "$(dirname "$(command -v $PYTHON)")" && pwd)"
export PATH="$PYTHON_BIN_DIR:$PATH"     # the `gs` of that environment first
status=0
$PYTHON -m pytest -q -p no:cacheprovider "$@" || status=$?
# The HIL suite again, against the firmware in simavr (it ran against the emulator above):
# protocol HIL and pin-level co-simulation on paper-4x4 and three classic 16x16 mazes (about
# 5 minutes here); not when the caller picked tests of their own.
if [ $# -eq 0 ]; then
    $PYTHON -m pytest -q -p no:cacheprovider --board sim tests/hil || status=$?
fi
exit $status
