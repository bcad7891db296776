#!/usr/bin/env bash
# The test command of the README: set up (Python packages) and run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install -q -e ".[test,bench]"
status=0
python3 -m pytest -q -p no:cacheprovider "$@" || status=$?
# The HIL suite again, against the firmware in simavr (it ran against the emulator above);
# not when the caller picked tests of their own
if [ $# -eq 0 ]; then
    python3 -m pytest -q -p no:cacheprovider tests/hil --board sim || status=$?
fi
exit $status
