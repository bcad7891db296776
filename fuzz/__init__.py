"""Reliability tooling: fuzz targets, fault injection, unplug cycles, the bad-input corpus, the soak.

Each module has one job and a `main()` for its long run; `python -m fuzz PART ...` dispatches
(see fuzz/__main__.py and docs/RELIABILITY.md). The short CI versions are in tests/reliability/.
"""
