"""Panes and dialogs of the TUI beyond the run view: parameters, calibration, target choice."""
