#!/usr/bin/env bash
# The test command of the README: set up (Python packages) and run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install -q -e ".[test,bench]"
python3 -m pytest -q -p no:cacheprovider "$@"
