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
# The HIL suite again, against the firmware in simavr (it ran against the emulator above);
# not when the caller picked tests of their own. The firmware's maze runs do not pass yet
# (issue 8: its controller is not yet the mirror of the Python one, see
# arduino/wip/controller-mirror.md), so CI runs the link and safety tests there; the
# whole suite is `python3 -m pytest tests/hil --board sim`.
if [ $# -eq 0 ]; then
    $PYTHON -m pytest -q -p no:cacheprovider --board sim tests/hil/test_board_link.py \
        tests/hil/test_safety.py \
        "tests/hil/test_maze_runs.py::test_gs_hil_refuses_bad_arguments_in_one_line" || status=$?
fi
exit $status
