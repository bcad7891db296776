"""The Textual TUI: dashboard, maze view, plots, parameter editor, calibration, replay."""
